// btftile tune: hue/saturation/gain of an SH-BTF applied directly to its SH
// coefficients (issue #7 part 3; engine/edit/colour_tuning.h), optionally
// leaving the texels of a feature mask (engine/edit/segmentation.h) as they are.
#include "apps/btftile/cli_parse.h"
#include "apps/btftile/commands.h"
#include "engine/codec/shbtf.h"
#include "engine/edit/colour_tuning.h"
#include "engine/edit/exemplar_view.h"
#include "engine/edit/segmentation.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

namespace btf::app {
namespace {

struct TuneArgs {
  std::string input;
  std::string output;
  engine::ColourTuning tuning;
  std::string keep;
  std::string light = "0,0";
  std::string view = "0,0";
};

void runTune(const TuneArgs& args, const GlobalOptions& global) {
  if (!std::filesystem::exists(args.input)) fail("{}: no such file", args.input);
  if (!engine::isShBtfFile(args.input)) fail("{}: not a .shbtf file (compress it first: btftile compress)", args.input);
  try {
    args.tuning.validate();
  } catch (const Error& e) {
    fail("--hue/--saturation/--gain: {}", e.what());
  }
  const engine::Direction light = parseDirection(args.light, "--light");
  const engine::Direction view = parseDirection(args.view, "--view");
  const Stopwatch clock;
  const engine::ShBtf input = engine::loadShBtf(args.input);
  std::optional<engine::FeatureMask> keep;
  if (!args.keep.empty()) keep = engine::loadFeatureMask(args.keep, input.shape().width, input.shape().height);
  const engine::ShBtf tuned = engine::applyColourTuning(input, args.tuning, keep ? &*keep : nullptr);
  engine::saveShBtf(args.output, tuned);
  if (global.quiet) return;
  const double before = engine::meanChroma(engine::renderExemplar(input, light.vector(), view.vector()));
  const double after = engine::meanChroma(engine::renderExemplar(tuned, light.vector(), view.vector()));
  fmt::print("tuned {} -> {}: hue {:+.1f}°, saturation ×{:.3f}, gain ×{:.3f}\n", args.input, args.output,
             args.tuning.hueDegrees, args.tuning.saturation, args.tuning.gain);
  if (keep)
    fmt::print("kept {} texels of feature '{}' unchanged\n", engine::featureArea(*keep), keep->name);
  fmt::print("mean chroma at light {} / view {}: {:.5f} before, {:.5f} after (linear RGB distance from grey)\n",
             args.light, args.view, before, after);
  fmt::print("done in {:.2f} s\n", clock.seconds());
}

}  // namespace

void addTuneCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<TuneArgs>();
  auto* cmd = app.add_subcommand(
      "tune",
      "Change the hue, saturation and brightness of a .shbtf in its SH coefficients: every reconstructed\n"
      "colour, under every light and view, becomes M·colour with M = gain · saturation · hue rotation\n"
      "(linear RGB; the hue turns about the grey axis, saturation scales chroma about the Rec. 709\n"
      "luminance). Texels of --keep's feature mask stay as they are (tune the background, keep the\n"
      "features). Exact up to the 8-bit requantization. Example:\n"
      "  btftile tune holes.shbtf -o holes_blue.shbtf --hue 180 --saturation 1.5 --keep holes_mask.png");
  cmd->add_option("input", args->input, ".shbtf file to tune")->required();
  cmd->add_option("-o,--output", args->output, ".shbtf file to write (atomically)")->required();
  cmd->add_option("--hue", args->tuning.hueDegrees, "Hue rotation in degrees (120 turns red into green)")
      ->capture_default_str();
  cmd->add_option("--saturation", args->tuning.saturation, "Chroma scale, ≥ 0 (0 = grey, 1 = unchanged)")
      ->capture_default_str();
  cmd->add_option("--gain", args->tuning.gain, "Overall linear brightness scale, > 0")->capture_default_str();
  cmd->add_option("--keep", args->keep,
                  "Feature mask PNG of the whole exemplar (white = feature, e.g. from btftile edit) to leave unchanged");
  cmd->add_option("--light", args->light, "Light θ,φ in degrees for the printed mean chroma")->capture_default_str();
  cmd->add_option("--view", args->view, "View θ,φ in degrees for the printed mean chroma")->capture_default_str();
  cmd->callback([args, &global, &action] { action = [args, &global] { runTune(*args, global); }; });
}

}  // namespace btf::app
