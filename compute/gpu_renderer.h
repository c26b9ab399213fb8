#pragma once
// The Vulkan renderer of dressed meshes (paper §4.2; DESIGN.md "Rendering";
// issue #5 parts 2–5), deferred in three steps per frame:
//
//   1. raster   (shaders/render_gbuffer.{vert,frag}.glsl) offscreen with
//               dynamic rendering: per pixel the closest triangle + 1 (0 = no
//               surface), its barycentrics (b1, b2) and the object;
//   2. shadows  only when the frame has shadowed lights: the G-buffer is read
//               back, each covered pixel located (RenderSurface::locate) and
//               one Embree shadow ray cast per shadowed light, exactly as
//               engine::renderCpu casts them (shadowOrigin, no ray below
//               the horizon); the bits go up as a mask;
//   3. shading  (shaders/render_shade.comp.glsl) one dispatch per object:
//               locate, BTFel fetch, c(v), local and sampled lights ×
//               visibility, SH environments (per-pixel exact rotation or
//               per-vertex), linear RGB.
//
// The same SceneData and PreparedLights as the CPU reference renderer
// (engine/render/cpu_renderer.h), so the two agree pixel by pixel up to float
// rounding and raster-vs-ray coverage at silhouettes.
//
// Persistent state: every object's surface and every tile set are uploaded
// once at construction; switching the active tile set only changes which
// buffers the shading pass binds (no upload, no dressing change). Render
// targets are kept across frames of the same size. The BVH for shadows is
// built on the first frame that needs it and kept.
//
// Not thread-safe (one caller; the context's queue). The SceneData must
// outlive the renderer and its surfaces and tile sets must not change.
#include "compute/buffer.h"
#include "compute/context.h"
#include "engine/render/camera.h"
#include "engine/render/effect_plan.h"
#include "engine/render/scene_data.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace btf::compute {

// One G-buffer texel as read back (render_gbuffer.frag.glsl).
struct GBufferTexel {
  std::uint32_t triangle = 0;  // object-local triangle + 1; 0: no surface
  float b1 = 0, b2 = 0;        // barycentrics, Embree's (u, v)
  std::uint32_t object = 0;
};
static_assert(sizeof(GBufferTexel) == 16);

class GpuRenderer {
public:
  // Uploads every object's RenderSurface and tile sets. The context must have
  // been created with ContextOptions::graphics. Throws btf::Error (naming the
  // object) for a scene without objects, tile sets beyond the shaders' limits,
  // or Vulkan failures.
  GpuRenderer(Context& context, const engine::SceneData& scene);
  ~GpuRenderer();
  GpuRenderer(const GpuRenderer&) = delete;
  GpuRenderer& operator=(const GpuRenderer&) = delete;

  // Instant: the next render binds tile set `set` of `object` (indices into
  // SceneData::objects and its tileSets; btf::Error when out of range).
  // Per-vertex SH environments depend on the light bands of the active set:
  // prepare the lights again when those differ.
  void setActiveTileSet(int object, int set);
  int activeTileSet(int object) const;

  // Renders one frame. `plan` only attributes the measured times to passes
  // (RenderStats); what is drawn comes from `lights`. Raster seconds go to
  // PassKind::Raster, BVH and rays to Bvh / ShadowRays, the single fused
  // shading dispatch to the first of SampledShading, ShEnvironment, Local the
  // plan contains. RenderResult::covered is 1 where the raster found a surface.
  engine::RenderResult render(const engine::CameraView& camera, const engine::RenderPlan& plan,
                              const engine::PreparedLights& lights);

  // The raster pass alone, read back (tests, picking): width × height texels,
  // row-major from the top row.
  std::vector<GBufferTexel> rasterize(const engine::CameraView& camera);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One frame with a fresh renderer (offline `btftile render --device gpu`):
// creates a graphics context (validation per BTFTILE_VALIDATION), renders,
// and reports the setup (context, pipelines, uploads) under PassKind::Raster
// as well. `prior` holds earlier times and counters of the frame (those of
// prepareLights); they are kept and this render's are added, as renderCpu
// does. Throws btf::Error when no Vulkan device is available (the message
// says why).
engine::RenderResult renderSceneGpu(const engine::SceneData& scene, const engine::CameraView& camera,
                                    const engine::RenderPlan& plan, const engine::PreparedLights& lights,
                                    const engine::RenderStats& prior = {});

}  // namespace btf::compute
