// btftile bench dress: what the tile scale costs in map quality and time when
// dressing a mesh (paper §4.1; engine/tiling/dressing.h). For each mesh and
// target cell count (the tile scale: fewer cells = larger tiles) the whole
// dressMesh pipeline runs once and the table records the quality of the final
// (untangled) polycube map — flipped triangles, area ratio p5/p95 and angle
// distortion p95/max, as `btftile dress` and `btftile info` print them
// (param/polycube_map.h MapQuality) — with the wall-clock time of every stage.
//
// Meshes: "procedural:<shape>" (sphere, rounded-cube, three-holes, torus:
// always available), a bare name such as "bunny" (<mesh-dir>/bunny.obj, the
// shared test meshes) or a mesh file path. Every mesh takes the polycube map,
// the torus included (its analytic UVs are `btftile dress`'s default for it,
// but they have no map stage to measure).
#include "apps/btftile/bench.h"
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/tiling/dressing.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace btf::app {
namespace {

constexpr const char* kProceduralPrefix = "procedural:";

bool isProcedural(const std::string& name) { return name.rfind(kProceduralPrefix, 0) == 0; }

// The polycube-mapped procedural shapes at the resolutions `btftile dress`
// uses for them; the torus at a fixed resolution (58 × 20 segments, what
// `dress` builds for ~300 tiles), since its UV grid is not used here.
engine::TriangleMesh proceduralMesh(const std::string& name) {
  const std::string shape = name.substr(std::string(kProceduralPrefix).size());
  if (shape == "sphere") return engine::makeCubeSphere(24);
  if (shape == "rounded-cube") return engine::makeRoundedCube(16);
  if (shape == "three-holes") return engine::makeThreeHoles(40);
  if (shape == "torus") return engine::makeTorus(58, 20);
  fail("--meshes {}: unknown procedural shape '{}', expected sphere, rounded-cube, three-holes or torus", name, shape);
}

// The file behind a mesh name: a bare name (no '/', no extension) is
// <meshDir>/<name>.obj, anything else a path.
std::filesystem::path meshPath(const std::string& name, const std::string& meshDir) {
  const std::filesystem::path p(name);
  if (!p.has_parent_path() && !p.has_extension()) return std::filesystem::path(meshDir) / (name + ".obj");
  return p;
}

double stageSeconds(const engine::DressResult& result, const char* stage) {
  for (const engine::DressTiming& t : result.timings)
    if (t.stage == stage) return t.seconds;
  return 0;
}

}  // namespace

std::vector<std::string> benchDressFullMeshes() {
  return {"bunny", "3holes", "Laurana", "procedural:sphere", "procedural:rounded-cube", "procedural:three-holes",
          "procedural:torus"};
}
std::vector<std::string> benchDressQuickMeshes() {
  return {"bunny", "procedural:sphere", "procedural:rounded-cube", "procedural:three-holes", "procedural:torus"};
}
std::vector<int> benchDressQuickCells() { return {100, 300}; }

std::string defaultBenchMeshDir() {
  return (std::filesystem::path(BTFTILE_SOURCE_DIR).parent_path() / "shared" / "data" / "meshes").string();
}

std::vector<std::string> availableBenchMeshes(const std::vector<std::string>& names, const std::string& meshDir) {
  std::vector<std::string> present;
  for (const std::string& name : names)
    if (isProcedural(name) || std::filesystem::exists(meshPath(name, meshDir))) present.push_back(name);
  return present;
}

Table benchDressTable(const BenchDressArgs& args, bool quiet) {
  if (args.meshes.empty()) fail("--meshes: no mesh given");
  if (args.cells.empty()) fail("--cells: no tile scale given");
  for (int c : args.cells)
    if (c < 1) fail("--cells {}: every target cell count must be at least 1", c);
  Table table({"mesh", "triangles", "target_cells", "cells", "charts", "flipped", "area_p5", "area_median",
               "area_p95", "area_spread", "angle_median_deg", "angle_p95_deg", "angle_max_deg", "validate_s",
               "label_s", "map_s", "cells_s", "tiling_s", "frames_s", "total_s"});
  Progress progress("bench dress", args.meshes.size() * args.cells.size(), quiet);
  for (const std::string& name : args.meshes) {
    engine::TriangleMesh mesh;
    if (isProcedural(name)) {
      mesh = proceduralMesh(name);
    } else {
      const std::filesystem::path path = meshPath(name, args.meshDir);
      if (!std::filesystem::exists(path)) fail("--meshes {}: no such mesh file {}", name, path.string());
      mesh = engine::loadMesh(path);
    }
    for (int target : args.cells) {
      engine::DressOptions options;
      options.param = engine::DressParam::Polycube;
      options.targetCells = target;
      options.quiet = true;
      const engine::DressResult result = engine::dressMesh(mesh, options, name);
      const engine::Dressing& d = result.dressing;
      if (d.stages.empty()) fail("{}: the dressing reports no map stage", name);
      const engine::MapQuality& q = d.stages.back().quality;
      double total = 0;
      for (const engine::DressTiming& t : result.timings) total += t.seconds;
      // p95 / p5 of the normalised area ratio: 1 when every triangle keeps its
      // share of the surface, the spread of tile sizes on the mesh otherwise.
      const double spread = q.areaP5 > 0 ? q.areaP95 / q.areaP5 : NAN;
      table.addRow({name, static_cast<long long>(result.inputTriangles), static_cast<long long>(target),
                    static_cast<long long>(d.cellCount()), static_cast<long long>(d.chartCount()),
                    static_cast<long long>(q.flipped), q.areaP5, q.areaMedian, q.areaP95, spread, q.angleMedian,
                    q.angleP95, q.angleMax, stageSeconds(result, "validate"), stageSeconds(result, "label"),
                    stageSeconds(result, "map"), stageSeconds(result, "cells"), stageSeconds(result, "tiling"),
                    stageSeconds(result, "frames"), total});
      progress.advance();
    }
  }
  progress.finish();
  return table;
}

StageReport benchDressStage(const BenchDressArgs& args, bool quiet) {
  Stopwatch clock;
  StageReport stage{.stage = "dress", .table = benchDressTable(args, quiet)};
  constexpr long long kDefaultCells = engine::DressOptions().targetCells;
  stage.about = fmt::format(
      "Meshes {} dressed with the polycube map (paper §4.1) at target cell counts {} (the tile scale: fewer cells = "
      "larger tiles; {} is `btftile dress`'s default), Surface96 tiles. Accuracy is the distortion of the final "
      "(untangled) map against the 3D surface: the p95 of the per-triangle angle error (degrees) and the spread "
      "p95 / p5 of the normalised area ratio (1 = every tile the same size on the surface); `flipped` counts folded "
      "map triangles. Time is the whole `dressMesh` (validate, label, map, cells, tiling, frames; each stage in the "
      "table). Points of one mesh form a series with its own Pareto front; labels are the target cell counts. "
      "CPU only: the dressing has no GPU path, so there is no CPU vs GPU chart for it.",
      fmt::join(args.meshes, ", "), fmt::join(args.cells, ", "), kDefaultCells);
  auto isDefault = [](const nlohmann::json& r) {
    return r.contains("target_cells") && r["target_cells"].is_number_integer() &&
           r["target_cells"].get<long long>() == kDefaultCells;
  };
  stage.charts.push_back({"dress_angle", "Dressing: tile scale vs angle distortion (polycube map)", "total_s",
                          "dressing time (s)", "angle_p95_deg", "angle distortion, p95 over triangles (degrees)",
                          "mesh", "target_cells", true, false, {}, isDefault, true});
  stage.charts.push_back({"dress_area", "Dressing: tile scale vs area distortion (polycube map)", "total_s",
                          "dressing time (s)", "area_spread", "area ratio spread p95 / p5 (1 = uniform)", "mesh",
                          "target_cells", true, false, {}, isDefault, true});
  stage.seconds = clock.seconds();
  return stage;
}

namespace {

void runBenchDress(const BenchDressArgs& args, const GlobalOptions& global) {
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  const StageReport stage = benchDressStage(args, global.quiet);
  fmt::print("{}", stage.table.toText());
  stage.table.write(out / "dress");
  const nlohmann::json rows = stage.table.toJson();
  for (const ChartSpec& chart : stage.charts) plotChart(out, rows, chart);
  fmt::print("wrote {}, {} and {} charts (PNG)\n", (out / "dress.csv").string(), (out / "dress.json").string(),
             stage.charts.size());
}

}  // namespace

void addBenchDress(CLI::App& bench, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BenchDressArgs>();
  auto* cmd = bench.add_subcommand(
      "dress",
      "Dressing benchmark: the tile scale (target cell count) against the polycube map's distortion\n"
      "(flipped triangles, area ratio p5/p95, angle p95) and the time of every dressing stage.\n"
      "Default meshes: the shared test meshes found in --mesh-dir plus procedural shapes.");
  cmd->add_option("--meshes", args->meshes,
                  "Meshes (comma-separated): procedural:sphere|rounded-cube|three-holes|torus, a name in "
                  "--mesh-dir (bunny, 3holes, Laurana) or a mesh file")
      ->delimiter(',');
  CLI::Option* cells =
      cmd->add_option("--cells", args->cells, "Target cell counts (the tile scale)")->delimiter(',')->capture_default_str();
  cmd->add_option("--mesh-dir", args->meshDir, "Folder of named meshes (<name>.obj)")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Procedural shapes and bunny at 100 and 300 cells (unless given)");
  cmd->add_option("--out", args->out, "Folder for dress.csv / dress.json")->capture_default_str();
  cmd->callback([args, cells, &global, &action] {
    if (args->quick && cells->count() == 0) args->cells = benchDressQuickCells();
    if (args->meshes.empty())
      args->meshes = availableBenchMeshes(args->quick ? benchDressQuickMeshes() : benchDressFullMeshes(), args->meshDir);
    action = [args, &global] { runBenchDress(*args, global); };
  });
}

}  // namespace btf::app
