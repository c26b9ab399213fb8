// Report, charts and run comparison of `btftile bench all` (bench_report.h).
#include "apps/btftile/bench_report.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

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
#include <utility>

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

// The series a row belongs to: the cells of the comma-separated columns,
// joined with ", " ("all" for no column).
std::string seriesName(const nlohmann::json& row, const std::string& columns) {
  if (columns.empty()) return "all";
  std::string name;
  std::size_t begin = 0;
  while (begin <= columns.size()) {
    const std::size_t end = std::min(columns.find(',', begin), columns.size());
    const std::string column = columns.substr(begin, end - begin);
    name += (name.empty() ? "" : ", ") + (row.contains(column) ? cellText(row[column]) : std::string("?"));
    begin = end + 1;
  }
  return name;
}

// Extra tics between the decades of a log axis over [lo, hi] (gnuplot labels
// only the decades, which leaves an axis of a decade or less nearly
// unlabelled): the finest of 2 and 5, 2 3 5 7, every digit, or mantissa
// steps of 0.5, 0.2, 0.1 that gives at most 8 tics (at least 2 and 5).
std::string logTics(const char* axis, double lo, double hi) {
  auto ticsFor = [lo, hi](const std::vector<double>& multiples) {
    std::vector<double> tics;
    for (int e = static_cast<int>(std::floor(std::log10(lo))) - 1; e <= static_cast<int>(std::ceil(std::log10(hi)));
         ++e)
      for (double m : multiples) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) tics.push_back(v);
      }
    return tics;
  };
  std::vector<std::vector<double>> candidates = {{2, 5}, {2, 3, 5, 7}};
  for (double step : {1.0, 0.5, 0.2, 0.1}) {
    std::vector<double> multiples;
    for (int k = 1; 1 + k * step < 10 - 1e-9; ++k) multiples.push_back(1 + k * step);
    candidates.push_back(std::move(multiples));
  }
  std::vector<double> tics = ticsFor(candidates.front());
  for (std::size_t c = 1; c < candidates.size(); ++c) {
    std::vector<double> finer = ticsFor(candidates[c]);
    if (finer.size() > 8) break;
    tics = std::move(finer);
  }
  std::string list;
  for (double v : tics) list += fmt::format("{}{:g}", list.empty() ? "" : ", ", v);
  return list.empty() ? "" : fmt::format("set {}tics add ({})\n", axis, list);
}

// Point labels placed so they do not overlap: each label takes the first of
// four places around its point (above/below, right/left) whose text box,
// estimated as a fraction of the data range (the plot area of a 900×600
// chart is ~600×490 px; a 9 pt character ~7 px wide, plus a margin), meets
// no label placed before it (else the least overlapping one). Deterministic
// in point order.
class LabelPlacer {
 public:
  // The data ranges of the axes (after the log of a log axis).
  LabelPlacer(double x0, double x1, double y0, double y1) : x0_(x0), x1_(x1), y0_(y0), y1_(y1) {}

  static constexpr int kPlaces = 4;
  // gnuplot's offset (character units) and justification of each place.
  static const char* place(int k) {
    static const char* places[kPlaces] = {"offset 0.6,0.6 left", "offset 0.6,-0.7 left", "offset -0.6,0.6 right",
                                          "offset -0.6,-0.7 right"};
    return places[k];
  }

  // The place for a label of `chars` characters at the (log'd) point (x, y).
  int add(double x, double y, std::size_t chars) {
    const double px = fraction(x, x0_, x1_), py = fraction(y, y0_, y1_);
    const double w = 0.013 * static_cast<double>(chars) + 0.004, h = 0.032, dx = 0.008, dy = 0.022;
    int best = 0;
    double bestOverlap = INFINITY;
    Box chosen{};
    for (int k = 0; k < kPlaces; ++k) {
      const bool right = k < 2, up = k % 2 == 0;
      const Box b{right ? px + dx : px - dx - w, up ? py + dy - h / 2 : py - dy - h / 2, w, h};
      double overlap = 0;
      for (const Box& o : placed_) overlap += b.overlap(o);
      if (overlap < bestOverlap) {
        bestOverlap = overlap;
        best = k;
        chosen = b;
      }
      if (overlap == 0) break;
    }
    placed_.push_back(chosen);
    return best;
  }

 private:
  struct Box {
    double x, y, w, h;
    double overlap(const Box& o) const {
      const double ox = std::min(x + w, o.x + o.w) - std::max(x, o.x);
      const double oy = std::min(y + h, o.y + o.h) - std::max(y, o.y);
      return ox > 0 && oy > 0 ? ox * oy : 0;
    }
  };
  static double fraction(double v, double lo, double hi) { return hi > lo ? (v - lo) / (hi - lo) : 0.5; }
  double x0_, x1_, y0_, y1_;
  std::vector<Box> placed_;
};

std::string seriesTitle(const std::string& columns, const std::string& name) {
  if (columns.empty()) return "runs";
  std::string title = columns;
  for (std::size_t i = title.find(','); i != std::string::npos; i = title.find(',', i + 2)) title.replace(i, 1, ", ");
  return title + " = " + name;
}

}  // namespace

nlohmann::json MachineInfo::toJson() const {
  return {{"cpu", cpu},           {"cores", cores},
          {"memory_bytes", memoryBytes}, {"vulkan_device", vulkanDevice},
          {"vulkan_device_kind", vulkanDeviceKind}, {"git_revision", gitRevision},
          {"date", date}};
}

MachineInfo describeMachine(const std::string& vulkanDevice, const std::string& vulkanDeviceKind) {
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
  m.vulkanDeviceKind = vulkanDeviceKind;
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
    seriesOf.push_back(seriesName(row, spec.seriesColumn));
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
  // Explicit ranges (the data with an 8% margin, in log units on a log axis),
  // so the label placer knows where the points land.
  auto axis = [](bool log, double v) { return log ? std::log10(v) : v; };
  auto range = [&axis, &script](const char* name, bool log, const std::vector<double>& values) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    const double a = axis(log, *lo), b = axis(log, *hi);
    const double pad = b > a ? 0.08 * (b - a) : log ? 0.1 : std::max(1e-9, 0.05 * std::abs(b));
    const std::pair<double, double> r{a - pad, b + pad};
    auto value = [log](double t) { return log ? std::pow(10.0, t) : t; };
    script += fmt::format("set {}range [{:g}:{:g}]\n", name, value(r.first), value(r.second));
    if (log) script += fmt::format("set logscale {}\n", name) + logTics(name, value(r.first), value(r.second));
    return r;
  };
  const auto [x0, x1] = range("x", spec.logX, xs);
  const auto [y0, y1] = range("y", spec.logY, ys);
  LabelPlacer labels(x0, x1, y0, y1);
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
    const std::string title = seriesTitle(spec.seriesColumn, name);
    // Explicit colours: label plots would otherwise advance the colour cycle.
    plots.push_back(
        fmt::format("$S{} using 1:2 with linespoints lc {} pt 7 ps 1.2 title {}", block, block + 1, quoted(title)));
    if (!spec.labelColumn.empty()) {
      std::string places[LabelPlacer::kPlaces];
      for (const auto* row : points) {
        const double x = (*row)[spec.xColumn].get<double>(), y = (*row)[spec.yColumn].get<double>();
        const std::string text = cellText((*row)[spec.labelColumn]);
        places[labels.add(axis(spec.logX, x), axis(spec.logY, y), text.size())] +=
            fmt::format("{} {} {}\n", x, y, quoted(text));
      }
      for (int k = 0; k < LabelPlacer::kPlaces; ++k) {
        if (places[k].empty()) continue;
        script += fmt::format("$L{}_{} << EOD\n{}EOD\n", block, k, places[k]);
        plots.push_back(fmt::format("$L{}_{} using 1:2:3 with labels {} font ',9' notitle", block, k,
                                    LabelPlacer::place(k)));
      }
    }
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
    // Its points boxed, as in the per-series fronts (a one-point front has no line).
    plots.push_back("$PARETO using 1:2 with steps lw 2 lc rgb '#555555' dt 2 title 'Pareto front'");
    plots.push_back("$PARETO using 1:2 with points pt 4 ps 2.2 lw 1.5 lc rgb '#555555' notitle");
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
                      const std::vector<StageReport>& stages, double wallSeconds) {
  std::filesystem::create_directories(dir);
  const double processorSeconds = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  nlohmann::json run = {{"machine", machine.toJson()},
                        {"stages", nlohmann::json::array()},
                        {"wall_seconds", wallSeconds},
                        {"processor_seconds", processorSeconds}};
  std::string md = "# btftile benchmark report\n\n";
  std::string vulkan = "none (no `gpu` rows)";
  if (!machine.vulkanDevice.empty())
    vulkan = machine.vulkanDeviceKind == "CPU"
                 ? fmt::format("{} — a CPU implementation of Vulkan: the `gpu` rows below ran on the same CPU cores as "
                               "the `cpu` rows",
                               machine.vulkanDevice)
                 : fmt::format("{} ({}): the `gpu` rows below ran on it", machine.vulkanDevice,
                               machine.vulkanDeviceKind);
  md += fmt::format("- machine: {} ({} hardware threads, {:.1f} GiB)\n- Vulkan device: {}\n- revision: {}\n- date: {}\n",
                    machine.cpu, machine.cores, static_cast<double>(machine.memoryBytes) / (1ull << 30), vulkan,
                    machine.gitRevision, machine.date);
  md += fmt::format("- run time: {} wall clock, {} processor time (user + system, all threads) before the charts\n\n",
                    formatSeconds(wallSeconds), formatSeconds(processorSeconds));
  md += "Every number below comes from the tables of this run (CSV and JSON beside this file). "
        "Charts show accuracy against time with each knob swept while the others stay fixed; the dashed grey "
        "line through boxed points is the Pareto front (nothing is both faster and more accurate) — one per series "
        "where series are different inputs (meshes, presets) — and the black circle the default setting. Times are wall "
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
