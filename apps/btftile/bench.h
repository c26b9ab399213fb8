#pragma once
// `btftile bench <stage>`: benchmark programs that print a table and write
// CSV + JSON. One file per stage registers its subcommand and exposes its
// table so `bench all` (bench_all.cpp) can sweep every stage into one report.
#include "apps/btftile/bench_report.h"
#include "apps/btftile/commands.h"
#include "engine/util/table.h"

#include <string>
#include <vector>

namespace btf::app {

struct BenchCompressArgs {
  std::vector<std::string> presets = {"wrinkles"};
  int size = 64;
  std::vector<int> bands = {2, 3, 4, 5, 6, 7, 8};
  std::vector<std::string> fits = {"cls", "ls"};
  std::vector<int> bits = {8};
  std::vector<std::string> devices = {"cpu", "gpu"};
  std::string out = "bench-out";  // scratch inputs go here
  std::string dirs = "ubo2003";
};
// Every combination of presets × devices × bands × fits × bits (gpu skipped
// when unavailable). bench_compress.cpp.
Table benchCompressTable(const BenchCompressArgs& args, bool quiet);

struct BenchSynthArgs {
  std::vector<std::string> presets = {"all"};
  std::vector<int> bands = {4, 5};
  int size = 128;        // exemplar texels per side
  int tileSize = 64;     // w
  int edgeHeight = 16;   // h
  bool quick = false;    // Planar16, rank 32 only
  std::string out = "bench-out";
  std::string dirs = "ubo2003";
  // Knob sweeps on the first preset and bands (Planar16 four-step, the other
  // settings at their defaults): search ranks, and refinement thresholds
  // (max texel error, × the exemplar's neighbour difference) at rank 32.
  std::vector<int> sweepRanks;
  std::vector<double> sweepTexelErrors;
  // Candidate error maps: "cpu" (the reference) and/or "gpu" (Vulkan; skipped
  // when unavailable). The variants run on each device; the sweeps on the first.
  std::vector<std::string> devices = {"cpu"};
};
// Per preset × bands × device: four-step and diamond (plane; cube for
// Surface96), per-step times, rank 0 vs 32; plus the knob sweeps of
// BenchSynthArgs. Presets must be names ("all" is expanded by the CLI).
// bench_synth.cpp.
Table benchSynthTable(const BenchSynthArgs& args, bool quiet);

// ../shared/data/meshes beside the source tree this binary was built from.
std::string defaultBenchMeshDir();

struct BenchDressArgs {
  std::vector<std::string> meshes;  // empty: the default list (bench_dress.cpp), those present
  std::vector<int> cells = {100, 300, 1000};  // target cell counts (the tile scale)
  std::string meshDir = defaultBenchMeshDir();  // named meshes: <meshDir>/<name>.obj
  bool quick = false;
  std::string out = "bench-out";
};
// Per mesh × target cells: dressMesh (polycube map, Surface96 tiling) once;
// the final map's quality (flips, area ratio p5/median/p95 and p95/p5 spread,
// angle distortion median/p95/max in degrees) and each stage's seconds.
// Throws btf::Error for an unknown mesh name or a missing file. bench_dress.cpp.
Table benchDressTable(const BenchDressArgs& args, bool quiet);
// The table with its about text and charts (angle p95 and area spread vs
// total time, one Pareto front per mesh, 300 cells circled), for bench all.
StageReport benchDressStage(const BenchDressArgs& args, bool quiet);
// Defaults of the sweep: shared test meshes (by name) + procedural shapes.
std::vector<std::string> benchDressFullMeshes();
std::vector<std::string> benchDressQuickMeshes();
std::vector<int> benchDressQuickCells();
// The names among `names` that are procedural or whose file exists.
std::vector<std::string> availableBenchMeshes(const std::vector<std::string>& names, const std::string& meshDir);

struct BenchRenderArgs {
  bool quick = false;  // smaller images, sparser references, 4-band tiles, 320×240 end to end
  std::vector<std::string> presets = {"wrinkles", "holes"};  // tile sets; the first one for end to end and effects
  std::vector<std::string> devices = {"cpu", "gpu"};        // gpu skipped when unavailable
  int width = 0, height = 0;      // accuracy and effects images; 0: 320×240 (quick 160×120)
  std::string out = "bench-out";  // inputs (tile sets, dressing) and the end-to-end PNGs go here
};
// Environment accuracy vs time (SH 3/4/5 bands per-pixel and per-vertex vs a
// 4096-spp Monte Carlo reference; Q2-tree and median cut at 16/50/200 lights
// with shadows vs a shadowed reference), plus the end-to-end rows (640×480
// bunny, 50 Q2-tree lights, shadows: raster / rays / shading). bench_render.cpp.
Table benchRenderTable(const BenchRenderArgs& args, bool quiet);
// One scene with each effect alone and all together: seconds, passes, BVH
// builds, rays. bench_render.cpp.
Table benchEffectsTable(const BenchRenderArgs& args, bool quiet);

void addBenchCompress(CLI::App& bench, const GlobalOptions& global, Action& action);  // bench_compress.cpp
void addBenchSynth(CLI::App& bench, const GlobalOptions& global, Action& action);     // bench_synth.cpp
void addBenchDress(CLI::App& bench, const GlobalOptions& global, Action& action);     // bench_dress.cpp
void addBenchRender(CLI::App& bench, const GlobalOptions& global, Action& action);    // bench_render.cpp
void addBenchAll(CLI::App& bench, const GlobalOptions& global, Action& action);       // bench_all.cpp
void addBenchBatch(CLI::App& bench, const GlobalOptions& global, Action& action);     // bench_batch.cpp

}  // namespace btf::app
