// btftile bench all: every stage's benchmark with each accuracy knob swept,
// into one folder with CSV/JSON per stage, accuracy-versus-time charts and
// report.md (bench_report.h). --compare prints ratios against an earlier run.
#include "apps/btftile/bench.h"
#include "apps/btftile/bench_report.h"
#include "engine/btf/synthetic.h"
#include "engine/stability/stability_checks.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#ifdef BTFTILE_HAS_GPU
#include "compute/device_select.h"
#endif

namespace btf::app {
namespace {

struct BenchAllArgs {
  std::string out = "bench-report";
  bool quick = false;
  std::string compare;
  std::vector<std::string> devices = {"cpu", "gpu"};
};

// The Vulkan device the gpu rows run on: {name, kind}, both "" when none.
std::pair<std::string, std::string> vulkanDevice() {
#ifdef BTFTILE_HAS_GPU
  const compute::Result<compute::DeviceList> list = compute::listDevices("");
  if (!list || list.value().chosen < 0) return {};
  const compute::DeviceInfo& device = list.value().devices[static_cast<std::size_t>(list.value().chosen)];
  return {device.name, compute::deviceKindName(device.kind)};
#else
  return {};
#endif
}

bool isInt(const nlohmann::json& row, const char* key, long long value) {
  return row.contains(key) && row[key].is_number_integer() && row[key].get<long long>() == value;
}
bool isNumber(const nlohmann::json& row, const char* key, double value) {
  return row.contains(key) && row[key].is_number() && row[key].get<double>() == value;
}
// A synth row with the default search rank and refinement threshold (not a knob sweep).
bool atDefaults(const nlohmann::json& row) {
  return isInt(row, "search_rank", 32) && isNumber(row, "max_texel_error", 1.0);
}
bool isText(const nlohmann::json& row, const char* key, const char* value) {
  return row.contains(key) && row[key].is_string() && row[key].get<std::string>() == value;
}

// Generated inputs and intermediate files of the stages: <out>/scratch, kept
// so a later run reuses the inputs; not part of the report.
std::string scratchDir(const BenchAllArgs& args) { return (std::filesystem::path(args.out) / "scratch").string(); }

// Appends the rows of `more` (same columns) to `table`. JSON objects keep
// their keys sorted, so cells are copied in column order.
void appendRows(Table& table, const Table& more) {
  if (more.columns() != table.columns()) fail("bench all: appending a table with different columns");
  for (const auto& row : more.toJson()) {
    std::vector<Table::Cell> cells;
    for (const std::string& column : more.columns()) {
      const nlohmann::json& v = row[column];
      cells.push_back(v.is_string()           ? Table::Cell(v.get<std::string>())
                      : v.is_number_integer() ? Table::Cell(v.get<long long>())
                      : v.is_number()         ? Table::Cell(v.get<double>())
                                              : Table::Cell(NAN));  // NaN is null in JSON
    }
    table.addRow(cells);
  }
}

StageReport compressStage(const BenchAllArgs& args, bool quiet) {
  Stopwatch clock;
  StageReport stage{.stage = "compress"};
  BenchCompressArgs bands;
  bands.size = args.quick ? 32 : 64;
  bands.bands = args.quick ? std::vector<int>{2, 3, 4, 5} : std::vector<int>{2, 3, 4, 5, 6, 7};
  bands.out = scratchDir(args);
  // Both fits on the CPU; CPU vs the other devices (the GPU) with CLS only,
  // the fit the CPU vs GPU chart compares, at 32×32 texels — on lavapipe GPU
  // rows cost ~10-20× the CPU's, and at the full run's 64×64 they alone took
  // 7 of its 30 minutes. Quick mode is at 32×32 already and reuses its CPU rows.
  constexpr int kDeviceSize = 32;
  std::vector<std::string> others;
  for (const std::string& d : args.devices)
    if (d != "cpu") others.push_back(d);
  bands.devices = {"cpu"};
  Table table = benchCompressTable(bands, quiet);
  if (!others.empty()) {
    BenchCompressArgs device = bands;
    device.size = kDeviceSize;
    device.devices = others;
    if (bands.size != kDeviceSize) device.devices.insert(device.devices.begin(), "cpu");
    device.fits = {"cls"};
    appendRows(table, benchCompressTable(device, quiet));
  }
  BenchCompressArgs bits = bands;
  bits.bands = {args.quick ? 4 : 5};
  bits.fits = {"cls"};
  bits.bits = {3, 4, 5, 6, 7};  // 8 is in the bands sweep already
  appendRows(table, benchCompressTable(bits, quiet));
  stage.table = std::move(table);
  const int defaultBands = args.quick ? 4 : 5;
  stage.about = fmt::format(
      "Synthetic `wrinkles` BTF, {0}×{0} texels, UBO2003 directions (81 × 81). Swept at 8 bits: SH bands (light = "
      "view) × fit (CLS vs least squares) on the CPU; quantization bits at {1} bands CLS on the CPU; CPU vs GPU "
      "(`btftile compress --device gpu`: the SH fit in Vulkan compute, when there is a device) over the bands "
      "with CLS at {2}×{2} texels. Accuracy is the RMSE at 200 held-out direction pairs after quantization (exact ground truth of the "
      "generator); time is the whole compression (read, both fits, evaluation, write). `projection_over_eigen` "
      "compares the fits with plain Eigen products of the same shapes.",
      bands.size, defaultBands, kDeviceSize);
  const int mainSize = bands.size;
  auto defaultAt = [defaultBands](int size) {
    return [defaultBands, size](const nlohmann::json& r) {
      return isInt(r, "size", size) && isInt(r, "bands", defaultBands) && isText(r, "fit", "cls") &&
             isInt(r, "bits", 8) && isText(r, "device", "cpu");
    };
  };
  stage.charts.push_back({"compress_bands", "Compression: SH bands and fit (CPU, 8 bits)", "seconds",
                          "compression time (s)", "rmse_heldout_q", "held-out RMSE after quantization (linear radiance)",
                          "fit", "bands", true, true,
                          [mainSize](const nlohmann::json& r) {
                            return isInt(r, "size", mainSize) && isText(r, "device", "cpu") && isInt(r, "bits", 8);
                          },
                          defaultAt(mainSize), false});
  // The .shbtf stores one byte per code whatever the bits, so its size does
  // not fall with them: the cost axis is the bits per coefficient themselves.
  stage.charts.push_back({"compress_bits", "Compression: quantization bits (CLS, CPU)", "bits",
                          "quantization bits per coefficient (the .shbtf stores one byte each)", "rmse_heldout_q",
                          "held-out RMSE after quantization (linear radiance)", "", "", false, true,
                          [defaultBands, mainSize](const nlohmann::json& r) {
                            return isInt(r, "size", mainSize) && isText(r, "device", "cpu") && isText(r, "fit", "cls") &&
                                   isInt(r, "bands", defaultBands);
                          },
                          defaultAt(mainSize), false, true});
  if (!others.empty())
    stage.charts.push_back({"compress_devices",
                            fmt::format("Compression: CPU vs GPU fit (CLS, 8 bits, {0}×{0} texels)", kDeviceSize),
                            "seconds", "compression time (s)", "rmse_heldout_q",
                            "held-out RMSE after quantization (linear radiance)", "device", "bands", true, true,
                            [](const nlohmann::json& r) {
                              return isInt(r, "size", kDeviceSize) && isText(r, "fit", "cls") && isInt(r, "bits", 8);
                            },
                            defaultAt(kDeviceSize), false});
  stage.seconds = clock.seconds();
  return stage;
}

StageReport synthStage(const BenchAllArgs& args, bool quiet) {
  Stopwatch clock;
  BenchSynthArgs synth;
  synth.out = scratchDir(args);
  synth.presets = args.quick ? std::vector<std::string>{"wrinkles", "holes"} : engine::syntheticPresetNames();
  synth.bands = args.quick ? std::vector<int>{3} : std::vector<int>{5};
  // The full run at 96×96 (tiles 48, h 12): at 128×128 (tiles 64, h 16) its
  // ten four-step sets took 20 minutes, the whole run 30 min 14 s, on the
  // shared 2-core machine (load 8-9).
  synth.size = args.quick ? 64 : 96;
  synth.tileSize = args.quick ? 32 : 48;
  synth.edgeHeight = args.quick ? 8 : 12;
  // Rank-0 (full-dimension) search costs minutes per set: `btftile bench synth`
  // measures it; the report keeps to rank 32 so the full run stays under 30 min.
  synth.quick = true;
  synth.sweepRanks = args.quick ? std::vector<int>{8, 16} : std::vector<int>{8, 16, 64};
  synth.sweepTexelErrors = {0.5, 2};
  // CPU vs GPU error maps, the same options on both: in quick mode on the
  // sets above; in the full run on 64×64 exemplars (tiles 32, h 8) at the same
  // bands — on lavapipe a GPU four-step set takes ~4× the CPU's, which at
  // 128×128 would add ~30 minutes.
  BenchSynthArgs devices = synth;
  devices.devices = args.devices;
  devices.sweepRanks.clear();
  devices.sweepTexelErrors.clear();
  if (!args.quick) {
    devices.size = 64;
    devices.tileSize = 32;
    devices.edgeHeight = 8;
  }
  const bool anyGpu =
      std::any_of(args.devices.begin(), args.devices.end(), [](const std::string& d) { return d != "cpu"; });
  const bool separate = devices.size != synth.size && anyGpu;
  if (!separate) synth.devices = args.devices;
  Table table = benchSynthTable(synth, quiet);
  if (separate) appendRows(table, benchSynthTable(devices, quiet));
  StageReport stage{.stage = "synth", .table = std::move(table)};
  stage.about = fmt::format(
      "Synthetic presets compressed to {}×{} texels, tiles w = {}, h = {}, bands {}. Four-step (paper §3.2) vs the "
      "diamond baseline of Cohen et al. 2003 with the same graph cut and metric{}. Accuracy is the seam ratio "
      "(99th percentile of the full-dimension squared SH difference of adjacent texels in a random 64×64-tile "
      "planar tiling ÷ the exemplar's); time is the whole synthesis. The knob sweeps run on the CPU. CPU vs GPU: "
      "both methods with the candidate error maps on the CPU and on the GPU when there is one (`btftile synth "
      "--gpu on`; the graph cuts and the rest stay on the CPU) at {}×{} texels, tiles w = {}, h = {}, on the "
      "Vulkan device named at the top.",
      synth.size, synth.size, synth.tileSize, synth.edgeHeight, synth.bands.front(),
      " (search rank 32; `btftile bench synth` adds rank 0 and Surface96 on a cube)", devices.size, devices.size,
      devices.tileSize, devices.edgeHeight);
  // The main sweeps: CPU rows at the main size (device rows may be smaller).
  const int mainSize = synth.size, deviceSize = devices.size;
  auto onCpu = [mainSize](const nlohmann::json& r) { return isText(r, "device", "cpu") && isInt(r, "size", mainSize); };
  // One series per preset (its methods are the alternatives), labelled by method.
  stage.charts.push_back({"synth_methods", "Tile synthesis: four-step vs diamond (Planar16)", "total_s",
                          "synthesis time (s)", "seam_ratio", "seam ratio (1 = as smooth as the exemplar)", "preset",
                          "method", true, false,
                          [onCpu](const nlohmann::json& r) {
                            return isText(r, "set", "Planar16") && atDefaults(r) && onCpu(r);
                          },
                          [](const nlohmann::json& r) {
                            return isText(r, "method", "four-step") && isInt(r, "search_rank", 32);
                          },
                          true});
  // The default options on both devices: one series per preset, from its CPU
  // point to its GPU point (the diamond rows on both are in the table).
  if (anyGpu)
    stage.charts.push_back({"synth_devices",
                            fmt::format("Tile synthesis (four-step, Planar16, rank 32, {0}×{0}): error maps on "
                                        "CPU vs GPU",
                                        deviceSize),
                            "total_s", "synthesis time (s)", "seam_ratio", "seam ratio (1 = as smooth as the exemplar)",
                            "preset", "device", true, false,
                            [deviceSize](const nlohmann::json& r) {
                              return isInt(r, "size", deviceSize) && isText(r, "set", "Planar16") && atDefaults(r) &&
                                     isText(r, "method", "four-step");
                            },
                            [](const nlohmann::json& r) { return isText(r, "device", "cpu"); }, true});
  const std::string first = synth.presets.front();
  auto fourStepOfFirst = [first, onCpu](const nlohmann::json& r) {
    return isText(r, "preset", first.c_str()) && isText(r, "set", "Planar16") && isText(r, "method", "four-step") &&
           onCpu(r);
  };
  stage.charts.push_back({"synth_rank", fmt::format("Tile synthesis ({}): PCA rank of the candidate search", first),
                          "total_s", "synthesis time (s)", "seam_ratio", "seam ratio (1 = as smooth as the exemplar)",
                          "", "search_rank", true, false,
                          [fourStepOfFirst](const nlohmann::json& r) {
                            return fourStepOfFirst(r) && isNumber(r, "max_texel_error", 1.0);
                          },
                          [](const nlohmann::json& r) { return isInt(r, "search_rank", 32); }, false, true});
  stage.charts.push_back({"synth_threshold",
                          fmt::format("Tile synthesis ({}): refinement threshold (max texel error)", first), "total_s",
                          "synthesis time (s)", "seam_ratio", "seam ratio (1 = as smooth as the exemplar)", "",
                          "max_texel_error", true, false,
                          [fourStepOfFirst](const nlohmann::json& r) {
                            return fourStepOfFirst(r) && isInt(r, "search_rank", 32);
                          },
                          [](const nlohmann::json& r) { return isNumber(r, "max_texel_error", 1.0); }, false, true});
  stage.seconds = clock.seconds();
  return stage;
}

// Tile scale sweep of the dressing (bench_dress.cpp). Quick: bunny (when the
// shared meshes are there) and the procedural shapes at 2 scales; full: every
// mesh at 4 scales.
StageReport dressStage(const BenchAllArgs& args, bool quiet) {
  BenchDressArgs dress;
  dress.out = scratchDir(args);
  dress.quick = args.quick;
  dress.meshes = availableBenchMeshes(args.quick ? benchDressQuickMeshes() : benchDressFullMeshes(), dress.meshDir);
  dress.cells = args.quick ? benchDressQuickCells() : std::vector<int>{100, 300, 1000, 3000};
  return benchDressStage(dress, quiet);
}

// The render stage: environment bands, per-pixel vs per-vertex rotation,
// sampled lights (Q2-tree vs median cut), CPU vs GPU, and the effects table
// (each effect alone and all together on one scene), on the CPU renderer
// and the Vulkan one (bench_render.cpp).
StageReport renderStage(const BenchAllArgs& args, bool quiet) {
  Stopwatch clock;
  BenchRenderArgs render;
  render.quick = args.quick;
  render.out = scratchDir(args);
  render.devices = args.devices;
  if (args.quick) render.presets = {"wrinkles"};
  StageReport stage{.stage = "render", .table = benchRenderTable(render, quiet)};
  stage.about = fmt::format(
      "Environment lighting of a dressed mesh (the bunny with ../shared present, else procedural three-holes; "
      "grace.hdr, else the procedural sky) with tile sets of the presets {}. Accuracy is the relative RMSE against "
      "a Monte Carlo reference of the same SH BTF and the full environment map (importance-sampled, 4096 samples "
      "per pixel on a pixel stride; with shadows for the sampled lights). Swept: SH bands 3/4/5 with per-pixel "
      "and per-vertex rotation (no shadows), Q2-tree and median cut at 16/50/200 lights (shadows, Embree rays), "
      "CPU reference vs Vulkan. The end-to-end rows render 640×480 with 50 Q2-tree lights and shadows, split "
      "into raster, rays and shading.",
      fmt::join(render.presets, ", "));
  const std::string first = render.presets.front();
  auto accuracyOf = [first](const char* device) {
    return [first, device](const nlohmann::json& r) {
      return isText(r, "case", "accuracy") && isText(r, "preset", first.c_str()) && isText(r, "device", device);
    };
  };
  auto shRows = [accuracy = accuracyOf("cpu")](const nlohmann::json& r) {
    return accuracy(r) && (isText(r, "method", "sh-per-pixel") || isText(r, "method", "sh-per-vertex"));
  };
  auto sampledRows = [accuracy = accuracyOf("cpu")](const nlohmann::json& r) {
    return accuracy(r) && (isText(r, "method", "q2tree") || isText(r, "method", "median-cut"));
  };
  stage.charts.push_back({"render_sh_bands", "Environment in the SH domain (no shadows): bands and rotation",
                          "seconds", "render time (s)", "rel_rmse", "relative RMSE vs Monte Carlo", "method", "bands",
                          true, true, shRows,
                          [](const nlohmann::json& r) { return isText(r, "method", "sh-per-pixel") && isInt(r, "bands", 5); }});
  stage.charts.push_back({"render_sampled_lights", "Environment with shadows: Q2-tree vs median cut",
                          "seconds", "render time (s)", "rel_rmse", "relative RMSE vs shadowed Monte Carlo", "method",
                          "lights", true, true, sampledRows,
                          [](const nlohmann::json& r) { return isText(r, "method", "q2tree") && isInt(r, "lights", 50); }});
  // CPU reference vs Vulkan, the same settings on both: one series per device
  // and method along its knob; one front over all (the alternatives for this scene).
  auto accuracyRows = [first](const nlohmann::json& r) {
    return isText(r, "case", "accuracy") && isText(r, "preset", first.c_str());
  };
  stage.charts.push_back({"render_devices", "Environment with shadows: CPU reference vs Vulkan (sampled lights)",
                          "seconds", "render time (s)", "rel_rmse", "relative RMSE vs shadowed Monte Carlo",
                          "device,method", "lights", true, true,
                          [accuracyRows](const nlohmann::json& r) {
                            return accuracyRows(r) &&
                                   (isText(r, "method", "q2tree") || isText(r, "method", "median-cut"));
                          },
                          [](const nlohmann::json& r) {
                            return isText(r, "device", "cpu") && isText(r, "method", "q2tree") && isInt(r, "lights", 50);
                          }});
  stage.charts.push_back({"render_devices_sh", "Environment in the SH domain: CPU reference vs Vulkan", "seconds",
                          "render time (s)", "rel_rmse", "relative RMSE vs Monte Carlo", "device,method", "bands", true,
                          true,
                          [accuracyRows](const nlohmann::json& r) {
                            return accuracyRows(r) &&
                                   (isText(r, "method", "sh-per-pixel") || isText(r, "method", "sh-per-vertex"));
                          },
                          [](const nlohmann::json& r) {
                            return isText(r, "device", "cpu") && isText(r, "method", "sh-per-pixel") &&
                                   isInt(r, "bands", 5);
                          }});
  stage.tables.push_back({"render_effects", "Effects",
                          "Render time of one scene with each effect on alone and all together: passes run, Embree "
                          "scenes built for shadows and shadow rays cast (effect_plan.h). An effect the scene does "
                          "not ask for costs nothing.",
                          benchEffectsTable(render, quiet)});
  stage.seconds = clock.seconds();
  return stage;
}

// The numerical-stability table: the hard-case registry the tests assert.
StageReport stabilityStage() {
  Stopwatch clock;
  Table table({"area", "hard case", "quantity", "bound", "measured", "passed"});
  for (const auto& c : engine::runStabilityChecks())
    table.addRow({c.area, c.input, c.quantity, c.bound, c.measured, std::string(c.passed() ? "yes" : "NO")});
  return {.stage = "stability",
          .about = "The numerical hard cases of `engine/stability` (the same registry `tests/stability` asserts): "
                   "each row is an adversarial input, the quantity measured on it and the bound it must stay within.",
          .table = std::move(table),
          .seconds = clock.seconds()};
}

void runBenchAll(const BenchAllArgs& args, const GlobalOptions& global) {
  Stopwatch clock;
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  const auto [vulkanName, vulkanKind] = vulkanDevice();
  const MachineInfo machine = describeMachine(vulkanName, vulkanKind);
  std::vector<StageReport> stages;
  stages.push_back(compressStage(args, global.quiet));
  stages.push_back(synthStage(args, global.quiet));
  stages.push_back(dressStage(args, global.quiet));
  stages.push_back(renderStage(args, global.quiet));
  stages.push_back(stabilityStage());
  writeBenchReport(out, machine, stages, clock.seconds());
  if (!global.quiet)
    fmt::print("bench all: {} stage(s) in {}; report {}\n", stages.size(), formatSeconds(clock.seconds()),
               (out / "report.md").string());
  if (!args.compare.empty()) fmt::print("{}", compareBenchRuns(out, args.compare));
}

}  // namespace

void addBenchAll(CLI::App& bench, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BenchAllArgs>();
  auto* cmd = bench.add_subcommand(
      "all",
      "Every stage's benchmark with each accuracy knob swept while the others stay fixed; writes CSV + JSON\n"
      "per stage, accuracy-versus-time charts (PNG, Pareto front and default marked), run.json (machine,\n"
      "revision) and report.md into --out (generated inputs under --out/scratch). --quick is a smaller\n"
      "sweep (minutes).");
  cmd->add_option("--out", args->out, "Report folder")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Smaller inputs and sweeps");
  cmd->add_option("--devices", args->devices, "Devices to compare where a stage has both (gpu skipped when unavailable)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--compare", args->compare, "An earlier report folder: print new/old ratios")
      ->check(CLI::ExistingDirectory);
  cmd->callback([args, &global, &action] { action = [args, &global] { runBenchAll(*args, global); }; });
}

}  // namespace btf::app
