// Report, charts and run comparison of `btftile bench all` (bench_report.h).
#include "apps/btftile/bench_report.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <sys/wait.h>

namespace btf::app {
namespace {

std::string commandOutput(const std::string& command) {
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::array<char, 256> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
    ::pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool finiteNumber(const nlohmann::json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

std::string cellText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump();
}

// The table as a Markdown table ("" when it has no rows).
std::string markdownTable(const Table& table) {
  const nlohmann::json rows = table.toJson();
  if (rows.empty()) return "";
  const std::vector<std::string>& columns = table.columns();
  std::string md = "|";
  for (const auto& c : columns) md += fmt::format(" {} |", c);
  md += "\n|";
  for (std::size_t i = 0; i < columns.size(); ++i) md += " --- |";
  md += "\n";
  for (const auto& row : rows) {
    md += "|";
    for (const auto& c : columns) md += fmt::format(" {} |", cellText(row[c]));
    md += "\n";
  }
  return md + "\n";
}

}  // namespace

nlohmann::json MachineInfo::toJson() const {
  return {{"cpu", cpu}, {"cores", cores}, {"memory_bytes", memoryBytes}, {"vulkan_device", vulkanDevice},
          {"git_revision", gitRevision}, {"date", date}};
}

MachineInfo describeMachine(const std::string& vulkanDevice) {
  MachineInfo m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      m.cpu = line.substr(line.find(':') + 2);
      break;
    }
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemTotal:", 0) == 0) m.memoryBytes = std::stoull(line.substr(9)) * 1024;
  m.vulkanDevice = vulkanDevice;
  m.gitRevision = commandOutput(fmt::format("git -C {} describe --always --dirty 2>/dev/null", quoted(BTFTILE_SOURCE_DIR)));
  if (m.gitRevision.empty()) m.gitRevision = "unknown";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  m.date = fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                       utc.tm_hour, utc.tm_min, utc.tm_sec);
  return m;
}

std::vector<std::size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x[a] < x[b] || (x[a] == x[b] && (y[a] < y[b] || (y[a] == y[b] && a < b)));
  });
  std::vector<std::size_t> front;
  double best = INFINITY;
  for (std::size_t i : order)
    if (y[i] < best) {
      front.push_back(i);
      best = y[i];
    }
  return front;
}

void plotChart(const std::filesystem::path& dir, const nlohmann::json& rows, const ChartSpec& spec) {
  std::map<std::string, std::vector<const nlohmann::json*>> series;  // ordered by name: stable colours
  std::vector<double> xs, ys;
  std::vector<const nlohmann::json*> all;
  std::vector<std::string> seriesOf;  // per point of `all`
  for (const auto& row : rows) {
    if (spec.keep && !spec.keep(row)) continue;
    if (!row.contains(spec.xColumn) || !row.contains(spec.yColumn)) continue;
    const auto &x = row[spec.xColumn], &y = row[spec.yColumn];
    if (!finiteNumber(x) || !finiteNumber(y)) continue;
    if ((spec.logX && x.get<double>() <= 0) || (spec.logY && y.get<double>() <= 0)) continue;
    seriesOf.push_back(spec.seriesColumn.empty() ? std::string("all") : cellText(row[spec.seriesColumn]));
    series[seriesOf.back()].push_back(&row);
    xs.push_back(x.get<double>());
    ys.push_back(y.get<double>());
    all.push_back(&row);
  }
  if (all.empty()) fail("chart {}: no plottable rows ({} vs {})", spec.file, spec.yColumn, spec.xColumn);

  std::string script;
  // Paths relative to the report folder, so the script re-plots wherever the
  // folder is copied to.
  script += fmt::format("# {}: re-plot with `gnuplot {}.gnuplot` in this folder\n", spec.title, spec.file);
  script += fmt::format("set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'\nset output {}\n",
                        quoted(spec.file + ".png"));
  script += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset grid\nset key outside right top\n",
                        quoted(spec.title), quoted(spec.xLabel), quoted(spec.yLabel));
  if (spec.logX) script += "set logscale x\n";
  if (spec.logY) script += "set logscale y\n";
  std::vector<std::string> plots;
  int block = 0;
  if (spec.sortByX)
    for (auto& [name, points] : series)
      std::stable_sort(points.begin(), points.end(), [&](const nlohmann::json* a, const nlohmann::json* b) {
        return (*a)[spec.xColumn].get<double>() < (*b)[spec.xColumn].get<double>();
      });
  for (const auto& [name, points] : series) {
    script += fmt::format("$S{} << EOD\n", block);
    // Rows in table order, i.e. along the swept knob.
    for (const auto* row : points)
      script += fmt::format("{} {} {}\n", (*row)[spec.xColumn].get<double>(), (*row)[spec.yColumn].get<double>(),
                            quoted(spec.labelColumn.empty() ? "" : cellText((*row)[spec.labelColumn])));
    script += "EOD\n";
    const std::string title = spec.seriesColumn.empty() ? "runs" : spec.seriesColumn + " = " + name;
    // Explicit colours: label plots would otherwise advance the colour cycle.
    plots.push_back(
        fmt::format("$S{} using 1:2 with linespoints lc {} pt 7 ps 1.2 title {}", block, block + 1, quoted(title)));
    if (!spec.labelColumn.empty())
      plots.push_back(fmt::format("$S{} using 1:2:3 with labels offset 0.8,0.6 font ',9' notitle", block));
    if (spec.paretoPerSeries) {
      std::vector<double> sx, sy;
      for (std::size_t i = 0; i < all.size(); ++i)
        if (seriesOf[i] == name) {
          sx.push_back(xs[i]);
          sy.push_back(ys[i]);
        }
      script += fmt::format("$P{} << EOD\n", block);
      for (std::size_t i : paretoFront(sx, sy)) script += fmt::format("{} {}\n", sx[i], sy[i]);
      script += "EOD\n";
      // Grey dashed steps through each series' non-dominated points, which are
      // boxed (a one-point front has no line).
      plots.push_back(fmt::format("$P{} using 1:2 with steps lw 2 lc rgb '#555555' dt 2 notitle", block));
      plots.push_back(fmt::format("$P{} using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' {}", block,
                                  block + 1 == static_cast<int>(series.size()) ? "title 'Pareto front (per series)'"
                                                                               : "notitle"));
    }
    ++block;
  }
  if (!spec.paretoPerSeries) {
    script += "$PARETO << EOD\n";
    for (std::size_t i : paretoFront(xs, ys)) script += fmt::format("{} {}\n", xs[i], ys[i]);
    script += "EOD\n";
    plots.push_back("$PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front'");
  }
  std::string defaults;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (spec.isDefault && spec.isDefault(*all[i])) defaults += fmt::format("{} {}\n", xs[i], ys[i]);
  if (!defaults.empty()) {
    script += "$DEFAULT << EOD\n" + defaults + "EOD\n";
    plots.push_back("$DEFAULT using 1:2 with points pt 6 ps 3.5 lw 2 lc rgb 'black' title 'default'");
  }
  script += "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) script += (i ? ", \\\n     " : "") + plots[i];
  script += "\n";

  const auto scriptPath = dir / (spec.file + ".gnuplot");
  writeFileAtomically(scriptPath, script);
  // gnuplot writes the PNG itself; render into a temp name and rename so a
  // failed plot never leaves a broken image under the final name.
  const auto temp = tempPathFor(dir / (spec.file + ".png"));
  std::string tempScript = script;
  const std::string finalName = "set output " + quoted(spec.file + ".png");
  tempScript.replace(tempScript.find(finalName), finalName.size(), "set output " + quoted(temp.filename().string()));
  const auto tempScriptPath = tempPathFor(scriptPath);
  writeFileAtomically(tempScriptPath, tempScript);
  const std::string log = commandOutput(fmt::format("cd {} && gnuplot {} 2>&1", quoted(dir.string()),
                                                    quoted(tempScriptPath.filename().string())));
  std::filesystem::remove(tempScriptPath);
  if (!std::filesystem::exists(temp) || std::filesystem::file_size(temp) == 0) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    fail("chart {}: gnuplot failed (is gnuplot installed? scripts/bootstrap.sh installs it): {}", spec.file, log);
  }
  commitTempFile(temp, dir / (spec.file + ".png"));
}

void writeBenchReport(const std::filesystem::path& dir, const MachineInfo& machine,
                      const std::vector<StageReport>& stages) {
  std::filesystem::create_directories(dir);
  nlohmann::json run = {{"machine", machine.toJson()}, {"stages", nlohmann::json::array()}};
  std::string md = "# btftile benchmark report\n\n";
  md += fmt::format("- machine: {} ({} hardware threads, {:.1f} GiB)\n- Vulkan device: {}\n- revision: {}\n- date: {}\n\n",
                    machine.cpu, machine.cores, static_cast<double>(machine.memoryBytes) / (1ull << 30),
                    machine.vulkanDevice.empty() ? "none" : machine.vulkanDevice, machine.gitRevision, machine.date);
  md += "Every number below comes from the tables of this run (CSV and JSON beside this file). "
        "Charts show accuracy against time with each knob swept while the others stay fixed; the dashed grey "
        "line is the Pareto front (nothing is both faster and more accurate) — one per series, its points boxed, "
        "where series are different inputs (meshes, presets) — and the circle the default setting. Times are wall "
        "clock on the machine above, which may have been shared with other work.\n\n";
  for (const StageReport& stage : stages) {
    if (!stage.unavailable.empty()) {
      run["stages"].push_back({{"stage", stage.stage}, {"available", false}, {"why", stage.unavailable}});
      md += fmt::format("## {0}\n\n{0} stage: not available ({1}).\n\n", stage.stage, stage.unavailable);
      for (const ReportTable& extra : stage.tables)
        md += fmt::format("### {}\n\nNot measured in this run: the {} stage did not run.\n\n", extra.title,
                          stage.stage);
      continue;
    }
    stage.table.write(dir / stage.stage);
    nlohmann::json tables = nlohmann::json::array();
    for (const ReportTable& extra : stage.tables) tables.push_back(extra.name);
    run["stages"].push_back(
        {{"stage", stage.stage}, {"seconds", stage.seconds}, {"rows", stage.table.rows()}, {"tables", tables}});
    md += fmt::format("## {}\n\n{}\n\nRun time {:.1f} s. Data: [{}.csv]({}.csv), [{}.json]({}.json).\n\n", stage.stage,
                      stage.about, stage.seconds, stage.stage, stage.stage, stage.stage, stage.stage);
    const nlohmann::json rows = stage.table.toJson();
    for (const ChartSpec& chart : stage.charts) {
      plotChart(dir, rows, chart);
      md += fmt::format("![{}]({}.png)\n\n", chart.title, chart.file);
    }
    md += markdownTable(stage.table);
    for (const ReportTable& extra : stage.tables) {
      extra.table.write(dir / extra.name);
      md += fmt::format("### {}\n\n{}\n\nData: [{}.csv]({}.csv), [{}.json]({}.json).\n\n", extra.title, extra.about,
                        extra.name, extra.name, extra.name, extra.name);
      md += markdownTable(extra.table);
    }
  }
  writeFileAtomically(dir / "run.json", run.dump(2) + "\n");
  writeFileAtomically(dir / "report.md", md);
}

std::string compareBenchRuns(const std::filesystem::path& newDir, const std::filesystem::path& oldDir) {
  auto load = [](const std::filesystem::path& dir) {
    const nlohmann::json run = nlohmann::json::parse(readText(dir / "run.json"), nullptr, false);
    if (run.is_discarded() || !run.contains("stages"))
      fail("{}: no run.json (not a `btftile bench all` folder?)", dir.string());
    return run;
  };
  const nlohmann::json newRun = load(newDir), oldRun = load(oldDir);
  std::string out = fmt::format("comparing {} ({}) with {} ({}): ratios new / old\n", newDir.string(),
                                newRun["machine"].value("git_revision", "?"), oldDir.string(),
                                oldRun["machine"].value("git_revision", "?"));
  std::vector<std::string> names;  // stage tables, each followed by its further tables
  for (const auto& stage : newRun["stages"]) {
    if (!stage.value("available", true)) {
      out += fmt::format("\n{}: not available in the new run\n", stage["stage"].get<std::string>());
      continue;
    }
    names.push_back(stage["stage"].get<std::string>());
    for (const auto& extra : stage.value("tables", nlohmann::json::array())) names.push_back(extra.get<std::string>());
  }
  for (const std::string& name : names) {
    const auto oldRows = nlohmann::json::parse(readText(oldDir / (name + ".json")), nullptr, false);
    const auto newRows = nlohmann::json::parse(readText(newDir / (name + ".json")), nullptr, false);
    if (oldRows.is_discarded() || newRows.is_discarded() || !oldRows.is_array()) {
      out += fmt::format("\n{}: not in the old run\n", name);
      continue;
    }
    auto key = [](const nlohmann::json& row) {
      std::string k;
      for (auto it = row.begin(); it != row.end(); ++it)
        if (it->is_string() || it->is_number_integer()) k += fmt::format("{}={} ", it.key(), cellText(*it));
      return k;
    };
    std::map<std::string, const nlohmann::json*> old;
    for (const auto& row : oldRows) old[key(row)] = &row;
    std::vector<std::string> columns{"row"};
    if (!newRows.empty())
      for (auto it = newRows[0].begin(); it != newRows[0].end(); ++it)
        if (it->is_number_float()) columns.push_back(it.key());
    Table table(columns);
    int matched = 0;
    for (const auto& row : newRows) {
      const auto found = old.find(key(row));
      if (found == old.end()) continue;
      std::vector<Table::Cell> cells{key(row)};
      for (std::size_t c = 1; c < columns.size(); ++c) {
        const auto& a = row[columns[c]];
        const auto& b = (*found->second).value(columns[c], nlohmann::json());
        cells.push_back(finiteNumber(a) && finiteNumber(b) && b.get<double>() != 0 ? a.get<double>() / b.get<double>()
                                                                                   : NAN);
      }
      table.addRow(cells);
      ++matched;
    }
    out += fmt::format("\n{} ({} of {} rows matched)\n{}", name, matched, newRows.size(), table.toText());
  }
  return out;
}

}  // namespace btf::app
