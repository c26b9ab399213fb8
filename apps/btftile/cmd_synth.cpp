// btftile synth: a Wang BTF tile set (.btftiles) from an SH-BTF (.shbtf) by
// the four-step method of paper §3.2 or the diamond baseline of Cohen et al.
// 2003 (engine/synth/tile_synthesis.h), packed by engine/synth/btftiles_file.h.
#include "apps/btftile/commands.h"
#include "apps/btftile/steps.h"
#include "engine/codec/shbtf.h"
#include "engine/synth/btftiles_file.h"
#include "engine/synth/error_map_backend.h"
#include "engine/synth/seam_metrics.h"
#include "engine/synth/synthesis_constraints.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <memory>

#ifdef BTFTILE_HAS_GPU
#include "compute/context.h"
#include "compute/patch_error_gpu.h"
#endif

namespace btf::app {
namespace {


// The error-map backend of --gpu, with the Vulkan context it needs (declared
// first so it outlives the backend). Null backend: the CPU reference.
struct Backend {
#ifdef BTFTILE_HAS_GPU
  std::unique_ptr<compute::Context> context;
#endif
  std::unique_ptr<engine::ErrorMapBackend> backend;
  std::string name = "cpu";
};

std::unique_ptr<Backend> openBackend(const std::string& gpu, bool quiet) {
  auto result = std::make_unique<Backend>();
  if (gpu == "off") return result;
  if (gpu != "on" && gpu != "auto") fail("--gpu: '{}' is not auto, on or off", gpu);
#ifdef BTFTILE_HAS_GPU
  compute::ContextOptions options;
  options.validation = compute::validationRequestedByEnvironment();
  auto context = compute::Context::create(options);
  if (!context.ok()) {
    if (gpu == "on") fail("--gpu on: {}", context.error());
    return result;
  }
  // A CPU Vulkan device (lavapipe) is slower than the CPU path: auto keeps the CPU.
  if (gpu == "auto" && context.value()->deviceInfo().kind == compute::DeviceKind::Cpu) {
    if (!quiet)
      fmt::print(stderr, "btftile synth: only a CPU Vulkan device ({}); error maps on the CPU path\n",
                 context.value()->deviceInfo().name);
    return result;
  }
  result->context = std::move(context).value();
  result->backend = std::make_unique<compute::GpuErrorMapBackend>(*result->context);
  result->name = result->backend->name();
  return result;
#else
  if (gpu == "on") fail("--gpu on: btftile was built without Vulkan (BTFTILE_GPU=OFF)");
  (void)quiet;
  return result;
#endif
}

// runSynth with a constraints file (--constraints; empty = none).
void runConstrainedSynth(const SynthArgs& args, const std::string& constraintsPath, const GlobalOptions& global) {
  engine::TileSynthesisOptions o = args.options;
  o.set = engine::parseTileSet(args.set, "--set");
  engine::WeightScheme scheme = engine::WeightScheme::kUniform;
  if (args.weights == "per-band")
    scheme = engine::WeightScheme::kPerBand;
  else if (args.weights != "uniform")
    fail("--weights: '{}' is not uniform or per-band", args.weights);
  o.quiet = global.quiet;
  o.validate();

  const std::filesystem::path input(args.input);
  if (!std::filesystem::exists(input)) fail("{}: no such file", input.string());
  if (!engine::isShBtfFile(input)) fail("{}: not an SH-BTF (.shbtf) file", input.string());
  const engine::ShBtf shbtf = engine::loadShBtf(input);
  const engine::ShBtfShape& shape = shbtf.shape();
  const engine::RotatedExemplars exemplars(engine::Exemplar::fromShBtf(shbtf, scheme), shape.lightBands,
                                           shape.viewBands);
  // Checked before any work, so a bad file fails at once (naming the file).
  const engine::SynthesisConstraints constraints =
      constraintsPath.empty() ? engine::SynthesisConstraints{} : engine::SynthesisConstraints::load(constraintsPath);
  try {
    constraints.validate(o, shape.width, shape.height);
  } catch (const Error& e) {
    fail("{}: {}", constraintsPath, e.what());
  }
  const std::unique_ptr<Backend> backend = openBackend(args.gpu, global.quiet);

  const Stopwatch clock;
  const engine::SynthesizedTileSet tiles =
      engine::synthesizeTiles(exemplars, o, constraints, backend->backend.get());
  nlohmann::json metadata = engine::synthesisMetadata(o, input.filename().string(), args.weights, backend->name);
  if (!constraints.empty()) {
    metadata["constraints"] = std::filesystem::path(constraintsPath).filename().string();
    metadata["pinnedFeatures"] = constraints.placements.size();
  }
  engine::TileLibrary library = engine::makeTileLibrary(tiles, exemplars, metadata);
  if (!args.recordTimes) library.times = {};
  engine::saveBtfTiles(args.output, library);
  if (global.quiet) return;
  fmt::print("{}: {} {} tiles of {}² texels (h = {}, {} colours, {}×{} bands) by {} in {} → {}\n", input.string(),
             tiles.tiles.size(), engine::tileSetName(tiles.set), tiles.tileSize, tiles.edgeHeight, tiles.colours,
             shape.lightBands, shape.viewBands, tiles.method, formatSeconds(clock.seconds()), args.output);
  if (!constraints.empty())
    fmt::print("  constraints {}: {} feature placements, {} fixed corner pairs\n", constraintsPath,
               constraints.placements.size(), constraints.corners.size());
  fmt::print("  steps: corners {}, edges {}, frames {}, interiors {} (error maps: {})\n",
             formatSeconds(tiles.times.corners), formatSeconds(tiles.times.edges), formatSeconds(tiles.times.frames),
             formatSeconds(tiles.times.interiors), backend->name);
  const auto& seams = library.seams;
  auto line = [](const char* where, const nlohmann::json& t) {
    fmt::print("  seams ({}): edge ratio {:.3f}, seam ratio {:.3f}, worst edge {:.3f} (1 = as smooth as the exemplar)\n",
               where, t.value("edge_ratio", 0.0), t.value("seam_ratio", 0.0), t.value("worst_edge_ratio", 0.0));
  };
  if (seams.contains("planar")) line("random 64×64 planar tiling", seams["planar"]);
  if (seams.contains("surface") && seams["surface"].is_object()) line("cube, 8×8 cells per face", seams["surface"]);
}

}  // namespace

void runSynth(const SynthArgs& args, const GlobalOptions& global) { runConstrainedSynth(args, "", global); }

void addSynthCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<SynthArgs>();
  auto constraints = std::make_shared<std::string>();
  engine::TileSynthesisOptions& o = args->options;
  auto* cmd = app.add_subcommand(
      "synth",
      "Synthesize a Wang BTF tile set from an SH-BTF: corner sampling, edge synthesis, frame\n"
      "construction and interior synthesis by graph cuts (paper §3.2), or the diamond baseline\n"
      "(Cohen et al. 2003). surface96 dresses any surface (and planar layouts: its first 16\n"
      "tiles are the planar16 set); tile sides are edge-strip halves turned in space and SH.\n\n"
      "Example:\n"
      "  btftile synth wrinkles.shbtf -o wrinkles.btftiles --set surface96 --tile-size 64 --edge-height 16");
  cmd->add_option("input", args->input, "SH-BTF exemplar (.shbtf)")->required();
  cmd->add_option("-o,--output", args->output, "Tile set to write (.btftiles)")->required();
  cmd->add_option("--set", args->set, "planar16 (16 tiles) or surface96 (96 tiles, any topology)")
      ->capture_default_str();
  cmd->add_option("--method", o.method, "four-step or diamond")->capture_default_str();
  cmd->add_option("--tile-size", o.tileSize, "Tile size w in texels")->capture_default_str();
  cmd->add_option("--edge-height", o.edgeHeight, "Edge height h in texels (even, < w; the feature size)")
      ->capture_default_str();
  cmd->add_option("--colours", o.colours, "Edge colours (2 gives 16 / 96 tiles)")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Random seed (same input and seed, same tiles)")->capture_default_str();
  cmd->add_option("--rank", o.searchRank, "PCA rank of the candidate search (0 = all coefficients)")
      ->capture_default_str();
  cmd->add_option("--max-texel-error", o.maxTexelError,
                  "Refinement stops when every texel's error is below this × the exemplar's neighbour difference")
      ->capture_default_str();
  cmd->add_option("--max-total-error", o.maxTotalError,
                  "... and the mean texel error is below this × the exemplar's neighbour difference")
      ->capture_default_str();
  cmd->add_option("--patch-size", o.patchSize, "Graph-cut patch size in texels")->capture_default_str();
  cmd->add_option("--refine", o.refinePatches, "Refinement patches per region once it is full")
      ->capture_default_str();
  cmd->add_option("--turns", o.patchTurns, "Exemplar turns patches may come from: 1, 2 or 4")
      ->capture_default_str();
  cmd->add_option("--weights", args->weights, "Coefficient weights of the metric: uniform or per-band")
      ->capture_default_str();
  cmd->add_option("--gpu", args->gpu, "Error maps on the GPU: auto (a real GPU when present), on or off")
      ->capture_default_str();
  cmd->add_option("--constraints", *constraints,
                  "Pinned features and fixed corner samples (JSON, docs/constraints.md; four-step only):\n"
                  "the same tiles as `btftile edit` makes for the same constraints")
      ->check(CLI::ExistingFile);
  cmd->callback([args, constraints, &global, &action] {
    action = [args, constraints, &global] { runConstrainedSynth(*args, *constraints, global); };
  });
}

}  // namespace btf::app
