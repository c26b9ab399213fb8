// btftile bench synth: quality and cost of Wang BTF tile synthesis (paper
// §3.2, Table 3 per-step times) — the four-step method against the diamond
// baseline of Cohen et al. 2003 on every synthetic preset, at 4 and 5 SH bands
// (16×16 and 25×25 coefficients per channel). Quality is the seam measure of
// seam_metrics.h (edge ratio: mean across tile edges over the exemplar's mean;
// seam ratio: 99th percentile over the exemplar's), on the plane and, for
// Surface96, on the cube. The candidate search in the full coefficient space
// (rank 0) is compared with the reduced PCA space (rank 32). CPU against GPU:
// whole syntheses with the candidate error maps on each device (--devices;
// the other steps stay on the CPU), and the error-map micro benchmark
// benchErrorMaps (bench_error_maps.h).
#include "apps/btftile/bench.h"
#include "apps/btftile/bench_error_maps.h"
#include "apps/btftile/fit_backends.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/shbtf.h"
#include "engine/synth/seam_metrics.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>

namespace btf::app {
namespace {

// A synthetic preset compressed at `bands` × `bands` SH bands (CLS, 8 bits),
// as the exemplar synthesis takes. The scratch .shbtf is removed again.
engine::RotatedExemplars benchExemplar(const std::filesystem::path& out, const std::string& preset, int size,
                                       int bands, const engine::DirectionSet& dirs) {
  const engine::SyntheticSource source(
      engine::SyntheticBtf::fromSpec({{"preset", preset}, {"size", size}, {"seed", 1}}), dirs, dirs);
  engine::CompressOptions options;
  options.lightBands = options.viewBands = bands;
  options.quiet = true;
  const auto path = out / fmt::format("synth_{}_{}_{}.shbtf", preset, size, bands);
  const std::unique_ptr<engine::FitBackend> fit = makeFitBackend("cpu", true);
  engine::compressBtf(source, path, options, *fit);
  const engine::ShBtf shbtf = engine::loadShBtf(path);
  std::filesystem::remove(path);
  return engine::RotatedExemplars(engine::Exemplar::fromShBtf(shbtf), bands, bands);
}

struct Variant {
  engine::TileSet set;
  std::string method;
  int rank;
  double maxTexelError = engine::TileSynthesisOptions{}.maxTexelError;
};

// The variants measured per (preset, bands): both methods on the plane at
// rank 32; unless quick, four-step at rank 0 (full space) and both methods
// as Surface96 sets (cube measure).
std::vector<Variant> variants(bool quick) {
  std::vector<Variant> v = {{engine::TileSet::Planar16, "four-step", 32}, {engine::TileSet::Planar16, "diamond", 32}};
  if (!quick) {
    v.push_back({engine::TileSet::Planar16, "four-step", 0});
    v.push_back({engine::TileSet::Surface96, "four-step", 32});
    v.push_back({engine::TileSet::Surface96, "diamond", 32});
  }
  return v;
}

// The knob sweeps (first preset and bands only), skipping the defaults that
// variants() measures already.
std::vector<Variant> sweepVariants(const BenchSynthArgs& args) {
  const Variant base{engine::TileSet::Planar16, "four-step", 32};
  std::vector<Variant> v;
  for (int rank : args.sweepRanks)
    if (rank != base.rank && !(rank == 0 && !args.quick)) v.push_back({base.set, base.method, rank});
  for (double error : args.sweepTexelErrors)
    if (error != base.maxTexelError) v.push_back({base.set, base.method, base.rank, error});
  return v;
}

}  // namespace

Table benchSynthTable(const BenchSynthArgs& args, bool quiet) {
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  const engine::DirectionSet dirs = engine::DirectionSet::byName(args.dirs);
  if (args.devices.empty()) fail("bench synth: --devices is empty (use cpu, gpu or both)");
  // The error-map backends, opened once (a Vulkan context per run, not per set).
  std::vector<std::unique_ptr<ErrorMapDevice>> devices;
  std::vector<std::string> deviceNames;  // "cpu" / "gpu", as in the other stages' tables
  for (const std::string& name : args.devices)
    if (auto device = openErrorMapDevice(name, quiet)) {
      devices.push_back(std::move(device));
      deviceNames.push_back(name);
    }
  if (devices.empty()) fail("bench synth: none of the devices {} can be used", fmt::join(args.devices, ","));
  Table table({"preset", "size", "bands", "set", "method", "search_rank", "max_texel_error", "device", "tile_size",
               "edge_height", "edge_ratio", "seam_ratio", "worst_edge_ratio", "cube_edge_ratio", "cube_seam_ratio",
               "corners_s", "edges_s", "frames_s", "interiors_s", "total_s", "rank0_speedup",
               "seam_ratio_minus_rank0"});
  const std::vector<Variant> sweeps = sweepVariants(args);
  for (const std::string& preset : args.presets)
    for (int bands : args.bands) {
      if (!quiet) fmt::print(stderr, "bench synth: {} at {} bands\n", preset, bands);
      const engine::RotatedExemplars exemplars = benchExemplar(out, preset, args.size, bands, dirs);
      struct Measured {
        Variant variant;
        std::size_t device;  // index into devices
        engine::SeamMetrics metrics;
        engine::SynthesisTimes times;
      };
      std::vector<Measured> measured;
      for (std::size_t d = 0; d < devices.size(); ++d) {
        std::vector<Variant> all = variants(args.quick);
        if (d == 0 && preset == args.presets.front() && bands == args.bands.front())
          all.insert(all.end(), sweeps.begin(), sweeps.end());
        for (const Variant& v : all) {
          engine::TileSynthesisOptions o;
          o.set = v.set;
          o.method = v.method;
          o.searchRank = v.rank;
          o.maxTexelError = v.maxTexelError;
          o.tileSize = args.tileSize;
          o.edgeHeight = args.edgeHeight;
          o.patchSize = std::min(o.patchSize, args.tileSize);
          o.quiet = true;
          // The CPU reference is synthesizeTiles' own default (null backend).
          engine::ErrorMapBackend* backend = devices[d]->cpu ? nullptr : devices[d]->backend.get();
          const engine::SynthesizedTileSet tiles = engine::synthesizeTiles(exemplars, o, backend);
          measured.push_back({v, d, engine::measureSeams(tiles, exemplars), tiles.times});
          const engine::SeamMetrics& m = measured.back().metrics;
          if (!quiet)
            fmt::print(stderr,
                       "bench synth: {} {} bands {} {} rank {} max texel error {} on {}: edge {:.3f} seam {:.3f} in "
                       "{:.1f} s\n",
                       preset, bands, engine::tileSetName(v.set), v.method, v.rank, v.maxTexelError,
                       devices[d]->name, m.planar.edgeRatio, m.planar.seamRatio, tiles.times.total());
        }
      }
      for (const Measured& r : measured) {
        const Variant& v = r.variant;
        const engine::SeamMetrics& m = r.metrics;
        // Planar four-step at rank 0 on the same device (when measured): the
        // speed-up of a reduced search and its change in seam ratio.
        const Measured* rank0 = nullptr;
        for (const Measured& c : measured)
          if (c.device == r.device && c.variant.set == engine::TileSet::Planar16 && c.variant.method == "four-step" &&
              c.variant.rank == 0 && c.variant.maxTexelError == engine::TileSynthesisOptions{}.maxTexelError)
            rank0 = &c;
        const bool compare = rank0 && v.set == engine::TileSet::Planar16 && v.method == "four-step" && v.rank != 0;
        const double speedup = compare && r.times.total() > 0 ? rank0->times.total() / r.times.total() : 0.0;
        const double seamChange = compare ? m.planar.seamRatio - rank0->metrics.planar.seamRatio : 0.0;
        table.addRow({preset, static_cast<long long>(args.size), static_cast<long long>(bands),
                      std::string(engine::tileSetName(v.set)), v.method, static_cast<long long>(v.rank),
                      v.maxTexelError, deviceNames[r.device], static_cast<long long>(args.tileSize),
                      static_cast<long long>(args.edgeHeight), m.planar.edgeRatio, m.planar.seamRatio,
                      m.planar.worstEdgeRatio, m.surface ? m.surface->edgeRatio : 0.0,
                      m.surface ? m.surface->seamRatio : 0.0, r.times.corners, r.times.edges, r.times.frames,
                      r.times.interiors, r.times.total(), speedup, seamChange});
      }
    }
  return table;
}

namespace {

void runBenchSynth(const BenchSynthArgs& args, const GlobalOptions& global) {
  const std::filesystem::path out(args.out);
  const Table table = benchSynthTable(args, global.quiet);
  fmt::print("{}", table.toText());
  table.write(out / "synth");
  fmt::print("wrote {} and {}\n", (out / "synth.csv").string(), (out / "synth.json").string());
  // CPU against GPU candidate error maps at each coefficient count (gpu rows
  // are skipped with a note when no device is available).
  Table maps({"bands"});
  for (int bands : args.bands) {
    ErrorMapBenchOptions e;
    e.exemplarSize = args.size;
    e.window = std::min(args.tileSize, args.size);
    e.dims = 3 * bands * bands * bands * bands;
    e.repeats = args.quick ? 1 : 3;
    e.quiet = global.quiet;
    const Table t = benchErrorMaps(e);
    fmt::print("error maps, {} bands ({} coefficients):\n{}", bands, e.dims, t.toText());
    t.write(out / fmt::format("synth_error_maps_{}", bands));
  }
}

}  // namespace

void addBenchSynth(CLI::App& bench, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BenchSynthArgs>();
  auto* cmd = bench.add_subcommand(
      "synth",
      "Tile synthesis benchmark: four-step vs diamond on synthetic presets at several SH bands —\n"
      "edge and seam ratios (plane; cube for Surface96), per-step and total time, full-space vs\n"
      "rank-32 candidate search, and CPU vs GPU error maps.");
  cmd->add_option("--presets", args->presets, "Synthetic presets (comma-separated, or 'all')")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--bands", args->bands, "SH bands (light = view)")->delimiter(',')->capture_default_str();
  cmd->add_option("--size", args->size, "Exemplar texels per side")->capture_default_str();
  cmd->add_option("--tile-size", args->tileSize, "Tile size w (texels)")->capture_default_str();
  cmd->add_option("--edge-height", args->edgeHeight, "Edge height h (texels)")->capture_default_str();
  cmd->add_option("--dirs", args->dirs, "Direction set")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Planar16 at rank 32 only (no rank 0, no Surface96)");
  cmd->add_option("--sweep-ranks", args->sweepRanks,
                  "Also the four-step Planar16 set of the first preset at these search ranks (e.g. 8,16,64)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sweep-texel-errors", args->sweepTexelErrors,
                  "... and at these refinement thresholds (max texel error × the exemplar's neighbour difference)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--devices", args->devices,
                  "Error maps of the synthesis runs: cpu, gpu or both (gpu skipped when unavailable; the sweeps run "
                  "on the first)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for synth.csv / synth.json")->capture_default_str();
  cmd->callback([args, &global, &action] {
    action = [args, &global] {
      if (args->presets == std::vector<std::string>{"all"}) args->presets = engine::syntheticPresetNames();
      runBenchSynth(*args, global);
    };
  });
}

}  // namespace btf::app
