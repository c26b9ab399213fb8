#pragma once
// The CPU reference renderer (issue #5 item 7, paper §4.2): Embree primary
// rays through the pixel centres of the shared camera (camera.h) stand in for
// the raster pass, RenderSurface::locate turns each hit into the G-buffer
// entry the fragment shader computes, and the shading of btf_shading.h runs
// per pixel, one sweep per planned pass so each pass is timed on its own.
// The tests compare the Vulkan output with this image pixel by pixel.
//
// Passes (effect_plan.h) and what they do here:
//   raster           primary rays, locate, c(v) per covered pixel
//   local            Σ point/directional terms (× visibility when shadowed)
//   sh-project       (prepareLights) SH projection of the map
//   sh-environment   per-pixel D(W) rotation, or the per-vertex vectors
//   sample-lights    (prepareLights) q2tree / median cut
//   bvh              the Embree scene of the primary rays is reused: no second
//                    build. RenderStats::bvhBuilds counts the Embree scenes the
//                    shadow rays use (1 when the plan has shadowed lights, 0
//                    otherwise); primaryBvhBuilds counts the primary-ray scene.
//   shadow-rays      one Embree occlusion ray per covered pixel per shadowed
//                    light whose direction is above the pixel's tile horizon
//                    (others contribute 0 without a ray)
//   sampled-shading  Σ_i V_i f(l_i, v) E_i
//   tone-map         not here: the caller (tone_map.h) times it into the stats
// Uncovered pixels are 0 (black) with covered = 0.
//
// Deterministic: pixels are independent and rows are split over OpenMP
// threads, so the image does not depend on the thread count.
#include "engine/render/btf_shading.h"
#include "engine/render/camera.h"
#include "engine/render/effect_plan.h"
#include "engine/render/ray_caster.h"
#include "engine/render/scene_data.h"

#include <vector>

namespace btf::engine {

// One pixel of the CPU G-buffer.
struct GBufferPixel {
  int object = -1;    // −1: background
  int triangle = -1;  // within the object
  float b1 = 0, b2 = 0;  // Embree barycentrics
  SurfacePoint point;
  Eigen::Vector3d toEye = Eigen::Vector3d::UnitZ();  // unit, world
  bool covered() const { return object >= 0; }
};

struct GBuffer {
  int width = 0, height = 0;
  std::vector<GBufferPixel> pixels;  // row-major, row 0 = top
  const GBufferPixel& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// Primary rays through the centres of the pixels (x, y) with x % stride == 0
// and y % stride == 0 (others stay background); counts primaryRays and
// coveredPixels into stats. Precondition: caster built from data.mesh, stride ≥ 1.
GBuffer castPrimaryRays(const SceneData& data, const RayCaster& caster, const CameraView& camera, int stride,
                        RenderStats& stats);

// The scene's bounding radius (about the box centre), for the shadow bias.
double sceneRadius(const SceneData& data);
// Shadow ray origin for a surface point: p + kShadowBias·radius·n.
Eigen::Vector3d shadowOrigin(const SurfacePoint& point, double radius);
// The shadow ray from `origin` (shadowOrigin) towards a point light at
// `target` (tMax just short of it) or along the direction `target`; `cast` is
// false when the light is below the horizon of `normal` (f = 0: no ray).
struct ShadowRay {
  Eigen::Vector3d direction;  // unit
  double tMax = 0;
  bool cast = false;
};
ShadowRay shadowRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal, bool pointLight,
                    const Eigen::Vector3d& target);

struct CpuRenderOptions {
  bool quiet = true;  // no progress lines
};

// Renders the scene as planned. `lights` from prepareLights(data, plan, ...),
// whose pass times the caller passes in `stats` (they are kept, and this
// render's times and counters are added). The image has the camera's size.
RenderResult renderCpu(const SceneData& data, const RenderPlan& plan, const PreparedLights& lights,
                       const CameraView& camera, RenderStats stats, const CpuRenderOptions& options = {});

// Everything in one call: plan, prepareLights, camera from the scene, renderCpu.
RenderResult renderSceneCpu(const SceneData& data, const CpuRenderOptions& options = {});

}  // namespace btf::engine
