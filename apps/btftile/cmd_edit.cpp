// btftile edit: the tile editor (issue #7 parts 4 and 5; paper §3.3, Fig. 7;
// apps/btftile/edit_app.h): the exemplar and the tile set side by side under
// an adjustable light and view, feature segmentation, drag and drop of
// features onto tile edges and interiors with partial re-synthesis, colour
// tuning, undo/redo, and Save (constraints JSON + .btftiles). `--script`
// runs a command file (edit_script.h) through the same actions, for tests and
// the docs' screenshots under `xvfb-run -a`.
#include "apps/btftile/commands.h"
#include "engine/util/error.h"

#ifdef BTFTILE_HAS_GPU
#include "apps/btftile/edit_app.h"
#include "apps/btftile/edit_model.h"
#include "apps/btftile/edit_script.h"
#include "apps/btftile/viewer_app.h"
#include "engine/codec/shbtf.h"
#endif

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

namespace btf::app {
namespace {

struct EditArgs {
  std::string exemplar;
  std::string tiles;
  std::string constraints;
  std::string script;
  std::string screenshots;
  std::string set = "planar16";
  int tileSize = 64;
  int edgeHeight = 16;
  std::uint64_t seed = 1;
  int frames = 0;
  int width = 1180, height = 620;
  bool hidden = false;
};

void runEdit(const EditArgs& args, const GlobalOptions& global) {
  if (args.frames < 0) fail("--frames must be 0 (until the window closes) or more");
#ifdef BTFTILE_HAS_GPU
  Viewer::checkDisplay();
  const std::filesystem::path input(args.exemplar);
  if (!std::filesystem::exists(input)) fail("{}: no such file", input.string());
  if (!engine::isShBtfFile(input)) fail("{}: not an SH-BTF (.shbtf) file", input.string());
  EditModelOptions options;
  engine::TileSynthesisOptions& o = options.synthesis;
  o.set = engine::parseTileSet(args.set, "--set");
  o.tileSize = args.tileSize;
  o.edgeHeight = args.edgeHeight;
  o.seed = args.seed;
  o.quiet = global.quiet;
  options.exemplarPath = input;
  options.tilesPath = args.tiles;
  options.constraintsPath = args.constraints;
  engine::SynthesisConstraints initial;
  if (!args.constraints.empty() && std::filesystem::exists(args.constraints))
    initial = engine::SynthesisConstraints::load(args.constraints);
  const std::vector<EditScriptLine> script =
      args.script.empty() ? std::vector<EditScriptLine>{} : loadEditScript(args.script);

  EditModel model(engine::loadShBtf(input), options, std::move(initial));
  if (!global.quiet) fmt::print("edit: {}\n", model.reportText());
  EditAppOptions appOptions;
  appOptions.width = args.width;
  appOptions.height = args.height;
  appOptions.visible = !args.hidden;
  appOptions.screenshots = args.screenshots;
  appOptions.quiet = global.quiet;
  if (!args.screenshots.empty()) std::filesystem::create_directories(args.screenshots);
  EditApp app(model, appOptions);
  const bool more = runEditScript(app, script, args.script.empty() ? std::string("script") : args.script);
  if (more) app.run(args.frames);
  if (!global.quiet) fmt::print("edit: {}\n", model.status());
  if (app.context().messageCount() > 0) {
    for (const std::string& m : app.context().messages()) fmt::print(stderr, "vulkan: {}\n", m);
    fail("{}: the Vulkan validation layer or driver reported {} messages", args.exemplar,
         app.context().messageCount());
  }
#else
  (void)global;
  fail("btftile edit needs a window and Vulkan: this btftile was built with BTFTILE_GPU=OFF");
#endif
}

}  // namespace

void addEditCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<EditArgs>();
  auto* cmd = app.add_subcommand(
      "edit",
      "Edit a tile set interactively (paper §3.3): the exemplar and the tile set side by side under an\n"
      "adjustable light and view; segment features (flood fill or graph-cut seeds), drag them onto tile\n"
      "edges or interiors (only the affected strips and tiles are re-synthesized), tune the colours,\n"
      "undo/redo (Ctrl+Z / Ctrl+Y) and save the constraints and the tile set. docs/edit.md explains.\n\n"
      "Example:\n"
      "  btftile edit holes.shbtf --tiles holes.btftiles --constraints holes.json --tile-size 32 --edge-height 16\n"
      "  xvfb-run -a btftile edit holes.shbtf --script steps.txt --screenshots shots --frames 1");
  cmd->add_option("exemplar", args->exemplar, "SH-BTF exemplar (.shbtf)")->required();
  cmd->add_option("--tiles", args->tiles, "Tile set Save writes (.btftiles)");
  cmd->add_option("--constraints", args->constraints,
                  "Constraints JSON: loaded when it exists, written by Save (docs/constraints.md)");
  cmd->add_option("--script", args->script, "Command file to run first (docs/edit.md lists the commands)");
  cmd->add_option("--screenshots", args->screenshots, "Folder of the script's `screenshot NAME` images");
  cmd->add_option("--set", args->set, "planar16 or surface96")->capture_default_str();
  cmd->add_option("--tile-size", args->tileSize, "Tile size w in texels")->capture_default_str();
  cmd->add_option("--edge-height", args->edgeHeight, "Edge height h in texels (even, < w)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed of the synthesis (as btftile synth --seed)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Frames to show after the script (0: until the window closes)")
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Window width in pixels")->capture_default_str();
  cmd->add_option("--height", args->height, "Window height in pixels")->capture_default_str();
  cmd->add_flag("--hidden", args->hidden, "Do not show the window (it still renders)");
  cmd->callback([args, &global, &action] { action = [args, &global] { runEdit(*args, global); }; });
}

}  // namespace btf::app
