#pragma once
// Where each frame of `btftile view` comes from (issue #5 part 8): one small
// class the viewer calls once per frame with the scene, the plan, the
// prepared lights and the camera, and that returns linear RGB radiance. It is
// the only place that knows which renderer draws the scene — the Vulkan
// raster renderer (compute/gpu_renderer.h) by default, the CPU reference
// (engine/render/cpu_renderer.h) for comparison, or the dressing preview
// (engine/render/dress_preview.h: tile-id colours, no BTF) — so adding or
// swapping a renderer is a change to viewer_frame_source.cpp alone; the
// window, overlay and controls do not care.
//
// Tile-set switches reach the GPU renderer here: before each frame the
// renderer's binding is synchronised with SceneObjectData::activeTileSet
// (GpuRenderer::setActiveTileSet, no upload).
#include "compute/context.h"
#include "engine/image/image.h"
#include "engine/render/camera.h"
#include "engine/render/effect_plan.h"
#include "engine/render/scene_data.h"

#include <memory>
#include <string>

namespace btf::compute {
class GpuRenderer;
}

namespace btf::app {

struct FrameInputs {
  const engine::SceneData& data;      // active tile sets as switched
  const engine::RenderPlan& plan;     // planWithToggles
  const engine::PreparedLights& lights;  // prepareLights(data, plan, ...)
  const engine::CameraView& camera;   // camera.width × camera.height pixels
};

enum class FrameSourceKind {
  Gpu,      // compute::GpuRenderer: the BTF shading of the offline renderer
  Cpu,      // engine::renderCpu: the CPU reference (Embree primary rays), slow
  Preview,  // renderDressingPreview of the first object: cells in tile-id colours
};

// "gpu" / "cpu" / "preview"; btf::Error naming the choices otherwise.
FrameSourceKind parseFrameSourceKind(const std::string& text);

class FrameSource {
public:
  // `context` is the viewer's (graphics queue); the GPU renderer records on it
  // and uploads every surface and tile set of `data` here. `data` must outlive
  // the source and keep its surfaces and tile sets (only activeTileSet may
  // change). Throws btf::Error from the renderer's setup.
  FrameSource(compute::Context& context, const engine::SceneData& data, FrameSourceKind kind);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  // Linear RGB radiance (scene light units, before exposure and tone map),
  // camera.width × camera.height, row 0 at the top. Throws btf::Error.
  engine::Image render(const FrameInputs& inputs);
  // For the overlay, e.g. "Vulkan raster renderer".
  const std::string& name() const { return name_; }
  // Per-pass times and counters of the last frame (zero for the preview).
  const engine::RenderStats& lastStats() const { return stats_; }

private:
  const engine::SceneData& data_;
  FrameSourceKind kind_;
  std::string name_;
  std::unique_ptr<compute::GpuRenderer> gpu_;
  engine::RenderStats stats_;
};

// Display bytes of a radiance image: exposure (stops), the scene's tone map,
// then sRGB encoding (tone_map.h, as `btftile render` writes PNGs), 4 bytes per pixel in BGRA order when `bgra`, else RGBA
// (alpha 255). `out` must hold width × height × 4 bytes.
void encodeDisplayImage(const engine::Image& radiance, const engine::SceneOutput& output, bool bgra,
                        std::uint8_t* out);

}  // namespace btf::app
