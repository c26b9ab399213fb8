// btftile render: a scene file (engine/render/scene.h) rendered offline to a
// PNG (tone-mapped) or EXR (linear), on the CPU reference renderer
// (engine/render/cpu_renderer.h) or the Vulkan renderer
// (compute/gpu_renderer.h), with the effect plan (effect_plan.h) printed on
// --explain and the measured time per pass at the end (issue #5).
#include "apps/btftile/commands.h"
#include "engine/render/camera.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/effect_plan.h"
#include "engine/render/scene.h"
#include "engine/render/scene_data.h"
#include "engine/render/tone_map.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#if defined(BTFTILE_HAS_GPU) && __has_include("compute/gpu_renderer.h")
#include "compute/device_select.h"
#include "compute/gpu_renderer.h"
#define BTFTILE_RENDER_GPU 1
#endif

namespace btf::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string device = "auto";
  int width = 0, height = 0;  // 0: the scene's
  bool explain = false;
};

// The one GPU call site: true when the Vulkan renderer made the image.
bool renderOnGpu(const engine::SceneData& data, const engine::CameraView& camera, const engine::RenderPlan& plan,
                 const engine::PreparedLights& lights, const engine::RenderStats& stats, bool required,
                 engine::RenderResult& result, bool quiet) {
#ifdef BTFTILE_RENDER_GPU
  if (!required) {
    // A CPU Vulkan device (lavapipe) is slower than the CPU path: auto keeps the CPU.
    const auto devices = compute::listDevices();
    if (!devices.ok() || devices.value().chosen < 0) return false;
    const compute::DeviceInfo& device = devices.value().devices[static_cast<std::size_t>(devices.value().chosen)];
    if (device.kind == compute::DeviceKind::Cpu) {
      if (!quiet) fmt::print(stderr, "render: only a CPU Vulkan device ({}); rendering on the CPU path\n", device.name);
      return false;
    }
  }
  try {
    result = compute::renderSceneGpu(data, camera, plan, lights, stats);  // R2: prepareLights' stats kept
    return true;
  } catch (const Error& e) {
    if (required) throw;
    if (!quiet) fmt::print(stderr, "render: no GPU renderer ({}); using the CPU\n", e.what());
    return false;
  }
#else
  (void)data, (void)camera, (void)plan, (void)lights, (void)stats, (void)result, (void)quiet;
  if (required) fail("--device gpu: this btftile was built without the Vulkan renderer (BTFTILE_GPU=OFF)");
  return false;
#endif
}

void runRender(const RenderArgs& args, const GlobalOptions& global) {
  if (args.device != "cpu" && args.device != "gpu" && args.device != "auto")
    fail("--device: '{}' is not cpu, gpu or auto", args.device);
  if (args.width < 0 || args.height < 0) fail("--width/--height must be positive");
  if (!args.explain && args.output.empty()) fail("-o/--output is required (unless --explain)");
  if (!args.output.empty()) engine::checkRenderOutput(args.output);
  Stopwatch total;
  engine::Scene scene = engine::loadScene(args.scene);
  if (args.width > 0) scene.output.width = args.width;
  if (args.height > 0) scene.output.height = args.height;
  const engine::RenderPlan plan = engine::planRender(scene);
  if (args.explain) {
    fmt::print("{}", plan.explain());
    if (args.output.empty()) return;
  }
  const engine::SceneData data = engine::loadSceneData(scene, global.quiet);
  const double loadSeconds = total.seconds();
  engine::RenderStats stats;
  Stopwatch clock;
  const engine::PreparedLights lights = engine::prepareLights(data, plan, stats);
  stats.totalSeconds = clock.seconds();
  const engine::CameraView camera =
      engine::makeCameraView(scene.camera, data.mesh.positions, scene.output.width, scene.output.height);
  engine::RenderResult result;
  const bool gpu = args.device != "cpu" && renderOnGpu(data, camera, plan, lights, stats, args.device == "gpu", result,
                                                       global.quiet);
  if (!gpu) {
    engine::CpuRenderOptions options;
    options.quiet = global.quiet;
    result = engine::renderCpu(data, plan, lights, camera, stats, options);
  }
  clock.reset();
  engine::writeRender(args.output, result.radiance, scene.output);
  result.stats.time(engine::PassKind::ToneMap) += clock.seconds();
  result.stats.peakMemoryBytes = peakResidentBytes();
  if (global.quiet) return;
  if (args.explain) fmt::print("measured:\n");
  fmt::print("{}", result.stats.summary(plan));
  fmt::print("render: {} ({}×{}, {} device) in {:.2f} s end to end (loading {:.2f} s)\n", args.output,
             scene.output.width, scene.output.height, gpu ? "gpu" : "cpu", total.seconds(), loadSeconds);
}

}  // namespace

void addRenderCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render a scene file (dressed meshes, tile sets, camera, lights, output; schema in the README)\n"
      "offline: PNG tone-mapped with the scene's operator, EXR linear. The effect planner runs only\n"
      "the passes the scene needs (no Embree scene without shadowed lights, no sampling where SH\n"
      "suffices); --explain prints the plan and its costs. At the end: time per pass, rays, memory.\n\n"
      "Examples:\n"
      "  btftile render scene.json -o bunny.png\n"
      "  btftile render scene.json --explain\n"
      "  btftile render scene.json -o bunny.exr --device cpu --width 320 --height 240");
  cmd->add_option("scene", args->scene, "Scene file (.json)")->required();
  cmd->add_option("-o,--output", args->output, "Image to write (.png: tone-mapped sRGB; .exr: linear radiance)");
  cmd->add_flag("--explain", args->explain,
                "Print the render plan; with -o also render and print the measured times after");
  cmd->add_option("--device", args->device,
                  "cpu (reference renderer), gpu (Vulkan) or auto (Vulkan on a real GPU, else the CPU)")
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Image width (default: the scene's output.width)");
  cmd->add_option("--height", args->height, "Image height (default: the scene's output.height)");
  cmd->callback([args, &global, &action] { action = [args, &global] { runRender(*args, global); }; });
}

}  // namespace btf::app
