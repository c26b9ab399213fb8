#pragma once
// The report of `btftile bench all`: the machine and revision a run was made
// on, accuracy-versus-time charts (gnuplot PNGs with the Pareto front and the
// default setting marked), report.md linking every table and chart, and the
// comparison of two runs. Every number comes from the run's own tables.
#include "engine/util/table.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace btf::app {

struct MachineInfo {
  std::string cpu;           // /proc/cpuinfo model name
  int cores = 0;             // hardware threads
  std::uint64_t memoryBytes = 0;
  std::string vulkanDevice;  // "" when none or not probed
  std::string vulkanDeviceKind;  // compute::deviceKindName ("CPU" for lavapipe), "" when none
  std::string gitRevision;   // of the source tree, "unknown" outside a checkout
  std::string date;          // UTC, ISO 8601
  nlohmann::json toJson() const;
};

MachineInfo describeMachine(const std::string& vulkanDevice, const std::string& vulkanDeviceKind);

// One accuracy-versus-time chart of a stage table. Rows are JSON objects of
// the table (Table::toJson). Points: x = rows[xColumn] (a time), y =
// rows[yColumn] (an error); one line per distinct seriesColumn value, each
// point labelled with labelColumn; the Pareto front over all points
// (smaller x and y are better) is drawn on top — or one front per series when
// paretoPerSeries (points of different series are not alternatives, e.g.
// different meshes) — and the default point(s) circled.
struct ChartSpec {
  std::string file;   // PNG file stem in the report folder
  std::string title;
  std::string xColumn, xLabel;
  std::string yColumn, yLabel;
  std::string seriesColumn;  // "" = one series; "a,b": one series per distinct (a, b)
  std::string labelColumn;   // "" = no labels
  bool logX = true, logY = true;
  std::function<bool(const nlohmann::json&)> keep;       // rows to plot (all if empty)
  std::function<bool(const nlohmann::json&)> isDefault;  // the default setting
  bool paretoPerSeries = false;
  // Points of a series joined in ascending x instead of table order (for a
  // knob on the x axis whose default row comes from another sweep).
  bool sortByX = false;
};

// Indices of the non-dominated points (minimising both), in ascending x.
std::vector<std::size_t> paretoFront(const std::vector<double>& x, const std::vector<double>& y);

// Writes <dir>/<file>.png (and the gnuplot script + data beside it, for
// re-plotting). Throws btf::Error when gnuplot fails or no row is plottable.
void plotChart(const std::filesystem::path& dir, const nlohmann::json& rows, const ChartSpec& spec);

// A further table of a stage, in its own section of report.md and its own
// <dir>/<name>.csv/.json (the render stage's effects table).
struct ReportTable {
  std::string name;   // file stem
  std::string title;  // section heading
  std::string about;  // one paragraph (Markdown)
  Table table;
};

// Every member has a default, so stages are built with designated initializers.
struct StageReport {
  std::string stage{};  // "compress", "synth", ...
  std::string about{};  // what was swept, one paragraph (Markdown)
  Table table = Table({});
  std::vector<ChartSpec> charts{};
  double seconds = 0;
  std::vector<ReportTable> tables{};  // further sections of the stage
  // Non-empty: the stage did not run, and why. report.md then says
  // "<stage> stage: not available (<why>)" and names each further table as
  // not measured; no CSV, JSON or chart is written for it.
  std::string unavailable{};
};

// Writes <dir>/<stage>.csv/.json per stage (and per further table), the
// charts, <dir>/run.json (machine + stages + run time) and <dir>/report.md,
// atomically. `wallSeconds`: the run's wall clock so far; the processor time
// (all threads of this process so far, lavapipe's included) is read here.
void writeBenchReport(const std::filesystem::path& dir, const MachineInfo& machine,
                      const std::vector<StageReport>& stages, double wallSeconds);

// Ratios new / old of every numeric column, rows matched on their text and
// integer columns; a text table per stage present in both runs.
std::string compareBenchRuns(const std::filesystem::path& newDir, const std::filesystem::path& oldDir);

}  // namespace btf::app
