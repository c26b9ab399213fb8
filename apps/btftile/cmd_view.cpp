// btftile view: the real-time viewer of a scene file (issue #5 part 8;
// apps/btftile/viewer_app.h): orbit camera, light drag, tile-set switching
// with the number keys, effect toggles, fps and the render plan in an overlay.
// `--frames N --screenshot out.png` renders N frames and writes the last, for
// scripted runs under `xvfb-run -a`.
#include "apps/btftile/commands.h"
#include "engine/render/scene.h"
#include "engine/util/error.h"

#ifdef BTFTILE_HAS_GPU
#include "apps/btftile/viewer_app.h"
#include "engine/render/scene_data.h"
#endif

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

namespace btf::app {
namespace {

struct ViewArgs {
  std::string scene;
  int frames = 0;
  std::string screenshot;
  int width = 0, height = 0;
  bool hidden = false;
  bool noOverlay = false;
  std::string renderer = "gpu";
};

void runView(const ViewArgs& args, const GlobalOptions& global) {
  if (args.frames < 0) fail("--frames must be 0 (until the window closes) or more");
  if (args.width < 0 || args.height < 0) fail("--width and --height must be positive (0: the scene's output size)");
  if (!args.screenshot.empty() && args.frames == 0)
    fail("--screenshot needs --frames N (the screenshot is the last of N frames)");
#ifdef BTFTILE_HAS_GPU
  Viewer::checkDisplay();
#endif
  const engine::Scene scene = engine::loadScene(args.scene);
#ifdef BTFTILE_HAS_GPU
  ViewerOptions options;
  options.width = args.width;
  options.height = args.height;
  options.quiet = global.quiet;
  options.visible = !args.hidden;
  options.overlay = !args.noOverlay;
  options.renderer = parseFrameSourceKind(args.renderer);
  Viewer viewer(engine::loadSceneData(scene, global.quiet), options);
  viewer.run(args.frames, args.screenshot);
  if (!global.quiet && !args.screenshot.empty())
    fmt::print("screenshot: {} ({}×{})\n", args.screenshot, viewer.capturedWidth(), viewer.capturedHeight());
  if (viewer.context().messageCount() > 0) {
    for (const std::string& m : viewer.context().messages()) fmt::print(stderr, "vulkan: {}\n", m);
    fail("{}: the Vulkan validation layer or driver reported {} messages", args.scene,
         viewer.context().messageCount());
  }
#else
  (void)scene;
  (void)global;
  fail("btftile was built without Vulkan (BTFTILE_GPU=OFF); the viewer needs it");
#endif
}

}  // namespace

void addViewCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand(
      "view",
      "Open a window on a scene (the JSON of `btftile render`) and render it live.\n"
      "Left drag orbits the camera, right drag (or shift + left drag) turns the first point or\n"
      "directional light, the wheel zooms, keys 1-9 switch every object's tile set (instant:\n"
      "the dressing is not touched), Esc quits. The overlay shows fps and the render plan and\n"
      "toggles lights and their shadows. Needs a display: under `xvfb-run -a` for scripted runs.\n\n"
      "Example:\n"
      "  xvfb-run -a btftile view scene.json --frames 10 --screenshot view.png --width 640 --height 480");
  cmd->add_option("scene", args->scene, "Scene file (.json)")->required();
  cmd->add_option("--frames", args->frames, "Render this many frames, then exit (0: until the window closes)")
      ->capture_default_str();
  cmd->add_option("--screenshot", args->screenshot, "Write the last frame here (.png), atomically");
  cmd->add_option("--width", args->width, "Window width in pixels (0: the scene's output width)")
      ->capture_default_str();
  cmd->add_option("--height", args->height, "Window height in pixels (0: the scene's output height)")
      ->capture_default_str();
  cmd->add_option("--renderer", args->renderer,
                  "What draws each frame: gpu (Vulkan raster, BTF shading), cpu (the CPU reference, slow)\n"
                  "or preview (the first object's cells in tile-id colours, no BTF)")
      ->capture_default_str();
  cmd->add_flag("--no-overlay", args->noOverlay, "No ImGui panel (screenshots show the render alone)");
  cmd->add_flag("--hidden", args->hidden, "Do not show the window (it still renders and presents)");
  cmd->callback([args, &global, &action] { action = [args, &global] { runView(*args, global); }; });
}

}  // namespace btf::app
