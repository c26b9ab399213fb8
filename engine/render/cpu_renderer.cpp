// The CPU reference renderer: Embree primary rays, the shared locate() and
// shading, one timed sweep per planned pass (cpu_renderer.h).
#include "engine/render/cpu_renderer.h"

#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <algorithm>
#include <cmath>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// One light that shadow rays are cast towards: a shadowed local light or a
// sampled environment light.
struct ShadowSlot {
  bool point = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // point
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // directional, unit
};

// Per covered pixel c(v) (3·k_l floats, padded to the scene's largest k_l).
class ViewTexels {
public:
  ViewTexels(std::size_t pixels, int maxCoefficients)
      : stride_(3 * idx(maxCoefficients)), values_(pixels * stride_, 0.0f), bands_(pixels, 0), visible_(pixels, 0) {}
  void store(std::size_t pixel, const ViewTexel& t) {
    bands_[pixel] = static_cast<std::uint8_t>(t.lightBands);
    visible_[pixel] = t.visible ? 1 : 0;
    const int n = 3 * t.lightBands * t.lightBands;
    for (int i = 0; i < n; ++i) values_[pixel * stride_ + idx(i)] = static_cast<float>(t.c[idx(i)]);
  }
  bool visible(std::size_t pixel) const { return visible_[pixel] != 0; }
  ViewTexel load(std::size_t pixel) const {
    ViewTexel t;
    t.lightBands = bands_[pixel];
    t.visible = visible_[pixel] != 0;
    const int n = 3 * t.lightBands * t.lightBands;
    for (int i = 0; i < n; ++i) t.c[idx(i)] = values_[pixel * stride_ + idx(i)];
    return t;
  }

private:
  std::size_t stride_;
  std::vector<float> values_;
  std::vector<std::uint8_t> bands_, visible_;
};

// Barycentric mix of the per-vertex vectors of triangle t's corners.
void interpolatePerVertex(const PreparedShEnvironment& env, const SceneData& data, const GBufferPixel& px,
                          float* out) {
  const RenderSurface& s = data.objects[idx(px.object)].surface;
  const int kl = env.perVertexBands[idx(px.object)] * env.perVertexBands[idx(px.object)];
  const std::vector<float>& a = env.perVertex[idx(px.object)];
  const float w[3] = {1.0f - px.b1 - px.b2, px.b1, px.b2};
  for (int i = 0; i < 3 * kl; ++i) out[i] = 0;
  for (int c = 0; c < 3; ++c) {
    const std::size_t v = s.indices[3 * idx(px.triangle) + idx(c)];
    for (int i = 0; i < 3 * kl; ++i) out[i] += w[c] * a[v * idx(3 * kl) + idx(i)];
  }
}

}  // namespace

double sceneRadius(const SceneData& data) {
  if (data.mesh.positions.empty()) return 1.0;
  Eigen::Vector3d lo = data.mesh.positions[0], hi = lo;
  for (const Eigen::Vector3d& p : data.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double r = 0;
  for (const Eigen::Vector3d& p : data.mesh.positions) r = std::max(r, (p - centre).norm());
  return std::max(r, 1e-12);
}

Eigen::Vector3d shadowOrigin(const SurfacePoint& point, double radius) {
  return point.position + kShadowBias * radius * point.normal();
}

ShadowRay shadowRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal, bool pointLight,
                    const Eigen::Vector3d& target) {
  ShadowRay ray{target, INFINITY, false};
  if (pointLight) {
    ray.direction = target - origin;
    ray.tMax = ray.direction.norm() * (1 - 1e-6);
    ray.direction /= ray.direction.norm();
  }
  ray.cast = normal.dot(ray.direction) > 0;
  return ray;
}

GBuffer castPrimaryRays(const SceneData& data, const RayCaster& caster, const CameraView& camera, int stride,
                        RenderStats& stats) {
  BTF_CHECK(stride >= 1);
  GBuffer g;
  g.width = camera.width;
  g.height = camera.height;
  g.pixels.resize(idx(g.width) * idx(g.height));
  std::uint64_t rays = 0, covered = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : rays, covered)
  for (int y = 0; y < g.height; y += stride) {
    for (int x = 0; x < g.width; x += stride) {
      const Eigen::Vector3d dir = camera.rayDirection(x + 0.5, y + 0.5);
      const RayHit hit = caster.intersect(camera.eye, dir);
      ++rays;
      if (!hit.hit()) continue;
      GBufferPixel& px = g.pixels[idx(y) * idx(g.width) + idx(x)];
      px.object = data.objectOf(hit.triangle);
      px.triangle = data.localTriangle(hit.triangle);
      px.b1 = static_cast<float>(hit.u);
      px.b2 = static_cast<float>(hit.v);
      const SceneObjectData& object = data.objects[idx(px.object)];
      px.point = object.surface.locate(px.triangle, px.b1, px.b2, object.activeTiles().tileSize());
      px.toEye = -dir;
      ++covered;
    }
  }
  stats.primaryRays += rays;
  stats.coveredPixels += covered;
  return g;
}

RenderResult renderCpu(const SceneData& data, const RenderPlan& plan, const PreparedLights& lights,
                       const CameraView& camera, RenderStats stats, const CpuRenderOptions& options) {
  Stopwatch total;
  RenderResult result;
  result.stats = stats;
  RenderStats& st = result.stats;
  const int w = camera.width, h = camera.height;
  const std::size_t pixels = idx(w) * idx(h);
  const int sweeps = 1 + (plan.has(PassKind::Local) ? 1 : 0) + static_cast<int>(lights.shEnvironments.size()) +
                     (lights.shadowedLights() > 0 ? 1 : 0) + (lights.sampledEnvironments.empty() ? 0 : 1);
  Progress progress("render", static_cast<std::uint64_t>(h) * static_cast<std::uint64_t>(sweeps), options.quiet);

  // Raster: primary rays, locate, c(v).
  Stopwatch clock;
  const RayCaster caster(data.mesh);
  st.primaryBvhBuilds += 1;
  const GBuffer g = castPrimaryRays(data, caster, camera, 1, st);
  int maxBands = 1;
  for (const SceneObjectData& o : data.objects) maxBands = std::max(maxBands, o.activeTiles().lightBands());
  ViewTexels texels(pixels, maxBands * maxBands);
  result.covered.assign(pixels, 0);
#pragma omp parallel for schedule(dynamic, 4)
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = idx(y) * idx(w) + idx(x);
      const GBufferPixel& px = g.pixels[p];
      if (!px.covered()) continue;
      result.covered[p] = 1;
      texels.store(p, viewTexel(data.objects[idx(px.object)].activeTiles(), px.point, px.toEye));
    }
    progress.advance();
  }
  st.time(PassKind::Raster) += clock.seconds();
  std::vector<Eigen::Vector3d> radiance(pixels, Eigen::Vector3d::Zero());

  // Shadow rays towards every shadowed light (the Embree scene above is reused).
  std::vector<ShadowSlot> slots;
  for (const PreparedLocalLight& l : lights.local)
    if (l.shadows) slots.push_back({l.point, l.position, l.direction});
  for (const PreparedSampledEnvironment& e : lights.sampledEnvironments)
    for (const DirectionalLight& d : e.lights) slots.push_back({false, Eigen::Vector3d::Zero(), d.direction});
  const std::size_t nSlots = slots.size();
  std::vector<std::uint8_t> visibility(pixels * nSlots, 0);
  if (nSlots > 0) {
    st.bvhBuilds += 1;  // the shadow rays' Embree scene: the primary one, not rebuilt (header)
    clock.reset();
    const double radius = sceneRadius(data);
    std::uint64_t rays = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : rays)
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t p = idx(y) * idx(w) + idx(x);
        if (!result.covered[p] || !texels.visible(p)) continue;
        const SurfacePoint& sp = g.pixels[p].point;
        const Eigen::Vector3d origin = shadowOrigin(sp, radius);
        for (std::size_t s = 0; s < nSlots; ++s) {
          const ShadowRay ray =
              shadowRay(origin, sp.normal(), slots[s].point, slots[s].point ? slots[s].position : slots[s].direction);
          if (!ray.cast) continue;
          ++rays;
          visibility[p * nSlots + s] = caster.occluded(origin, ray.direction, 0, ray.tMax) ? 0 : 1;
        }
      }
      progress.advance();
    }
    st.shadowRays += rays;
    st.time(PassKind::ShadowRays) += clock.seconds();
  }

  // Local lights.
  if (plan.has(PassKind::Local)) {
    clock.reset();
#pragma omp parallel for schedule(dynamic, 4)
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t p = idx(y) * idx(w) + idx(x);
        if (!result.covered[p] || !texels.visible(p)) continue;
        const ViewTexel t = texels.load(p);
        std::size_t slot = 0;
        for (const PreparedLocalLight& l : lights.local) {
          const bool lit = !l.shadows || visibility[p * nSlots + slot] != 0;
          if (l.shadows) ++slot;
          if (lit) radiance[p] += localLightRadiance(t, g.pixels[p].point, l);
        }
      }
      progress.advance();
    }
    st.time(PassKind::Local) += clock.seconds();
  }

  // SH environments.
  for (const PreparedShEnvironment& env : lights.shEnvironments) {
    clock.reset();
    const bool perVertex = env.rotation == ShRotationMode::PerVertex;
    if (perVertex)
      for (std::size_t o = 0; o < data.objects.size(); ++o)
        if (o >= env.perVertexBands.size() || env.perVertexBands[o] != data.objects[o].activeTiles().lightBands())
          fail("render: the per-vertex SH of light {} was prepared for other tile sets; prepare the lights again",
               env.sceneLight);
#pragma omp parallel for schedule(dynamic, 4)
    for (int y = 0; y < h; ++y) {
      std::array<float, 3 * kMaxShadingCoefficients> a{};
      for (int x = 0; x < w; ++x) {
        const std::size_t p = idx(y) * idx(w) + idx(x);
        if (!result.covered[p] || !texels.visible(p)) continue;
        const ViewTexel t = texels.load(p);
        const GBufferPixel& px = g.pixels[p];
        if (perVertex) {
          interpolatePerVertex(env, data, px, a.data());
          const int turns = data.objects[idx(px.object)].surface.cells[idx(px.point.cell)].frameTurns;
          radiance[p] += shEnvironmentRadianceFromVertex(t, a.data(), turns);
        } else {
          radiance[p] += shEnvironmentRadiance(t, px.point, env);
        }
      }
      progress.advance();
    }
    st.time(PassKind::ShEnvironment) += clock.seconds();
  }

  // Sampled environment lights with visibility.
  if (!lights.sampledEnvironments.empty()) {
    clock.reset();
    std::size_t firstSlot = 0;
    for (const PreparedLocalLight& l : lights.local) firstSlot += l.shadows ? 1 : 0;
#pragma omp parallel for schedule(dynamic, 4)
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t p = idx(y) * idx(w) + idx(x);
        if (!result.covered[p] || !texels.visible(p)) continue;
        const ViewTexel t = texels.load(p);
        std::size_t slot = firstSlot;
        for (const PreparedSampledEnvironment& e : lights.sampledEnvironments)
          for (const DirectionalLight& d : e.lights)
            if (visibility[p * nSlots + slot++] != 0) radiance[p] += directionalRadiance(t, g.pixels[p].point, d);
      }
      progress.advance();
    }
    st.time(PassKind::SampledShading) += clock.seconds();
  }

  result.radiance = Image(w, h);
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) result.radiance.rgb[3 * p + idx(c)] = static_cast<float>(radiance[p][c]);
  progress.finish();
  st.totalSeconds += total.seconds();
  st.peakMemoryBytes = peakResidentBytes();
  return result;
}

RenderResult renderSceneCpu(const SceneData& data, const CpuRenderOptions& options) {
  const RenderPlan plan = planRender(data.scene);
  Stopwatch clock;
  RenderStats stats;
  const PreparedLights lights = prepareLights(data, plan, stats);
  stats.totalSeconds = clock.seconds();
  const CameraView camera =
      makeCameraView(data.scene.camera, data.mesh.positions, data.scene.output.width, data.scene.output.height);
  return renderCpu(data, plan, lights, camera, stats, options);
}

}  // namespace btf::engine
