// Monte Carlo environment reference (environment_reference.h).
#include "engine/render/environment_reference.h"

#include "engine/render/btf_shading.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/ray_caster.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// SplitMix64 (Steele, Lea, Flood 2014): a counter-based stream per pixel.
std::uint64_t splitMix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t& state) { return static_cast<double>(splitMix(state) >> 11) * 0x1.0p-53; }

// P_q of the header as a cumulative table over the pixels (row-major).
std::vector<double> environmentCdf(const EnvironmentMap& map) {
  double meanLuminance = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) meanLuminance += luminance(map.texel(x, y));
  meanLuminance = std::max(meanLuminance / map.pixelCount(), 1e-30);
  std::vector<double> cdf(idx(map.pixelCount()));
  double sum = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      sum += std::max(luminance(map.texel(x, y)), 1e-3 * meanLuminance) * map.pixelSolidAngle(y);
      cdf[idx(y) * idx(map.width()) + idx(x)] = sum;
    }
  for (double& c : cdf) c /= sum;
  return cdf;
}

}  // namespace

EnvironmentReference renderEnvironmentReference(const SceneData& data, int sceneLight, const CameraView& camera,
                                                const EnvironmentReferenceOptions& options) {
  if (sceneLight < 0 || sceneLight >= static_cast<int>(data.scene.lights.size()) ||
      data.scene.lights[idx(sceneLight)].type != LightType::Environment)
    fail("environment reference: scene light {} is not an environment", sceneLight);
  if (options.samplesPerPixel < 1 || options.pixelStride < 1)
    fail("environment reference: samples per pixel and pixel stride must be ≥ 1");
  const SceneLight& light = data.scene.lights[idx(sceneLight)];
  const EnvironmentMap& map = *data.environments[idx(sceneLight)];
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(light.rotationDeg * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Stopwatch clock;
  EnvironmentReference out;
  const int n = options.samplesPerPixel;
  out.samplesPerPixel = n;
  const std::vector<double> cdf = environmentCdf(map);
  const RayCaster caster(data.mesh);
  RenderStats stats;
  const GBuffer g = castPrimaryRays(data, caster, camera, options.pixelStride, stats);
  const int w = camera.width, h = camera.height, mw = map.width(), mh = map.height();
  out.radiance = Image(w, h);
  out.evaluated.assign(idx(w) * idx(h), 0);
  const double radius = sceneRadius(data);
  Progress progress("reference", static_cast<std::uint64_t>((h + options.pixelStride - 1) / options.pixelStride),
                    options.quiet);
  std::uint64_t rays = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : rays)
  for (int y = 0; y < h; y += options.pixelStride) {
    for (int x = 0; x < w; x += options.pixelStride) {
      const std::size_t p = idx(y) * idx(w) + idx(x);
      const GBufferPixel& px = g.pixels[p];
      if (!px.covered()) continue;
      out.evaluated[p] = 1;
      const ViewTexel texel = viewTexel(data.objects[idx(px.object)].activeTiles(), px.point, px.toEye);
      if (!texel.visible) continue;
      const Eigen::Vector3d origin = shadowOrigin(px.point, radius);
      std::uint64_t state = options.seed ^ (static_cast<std::uint64_t>(y) << 32) ^ static_cast<std::uint64_t>(x);
      (void)splitMix(state);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int s = 0; s < n; ++s) {
        const double u = (s + uniform01(state)) / n;
        const auto q = static_cast<int>(std::min<std::ptrdiff_t>(
            std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), static_cast<std::ptrdiff_t>(cdf.size()) - 1));
        const int qx = q % mw, qy = q / mw;
        // Uniform in solid angle inside the pixel: azimuth, then cos θ over the row.
        const double c0 = std::cos(std::numbers::pi * qy / mh), c1 = std::cos(std::numbers::pi * (qy + 1) / mh);
        const double cosTheta = c0 + (c1 - c0) * uniform01(state);
        const double v = std::acos(std::clamp(cosTheta, -1.0, 1.0)) / std::numbers::pi;
        const Eigen::Vector3d envDirection = latLongDirection((qx + uniform01(state)) / mw, v);
        const Eigen::Vector3d lWorld = rotation * envDirection;
        const Eigen::Vector3d f = btfValue(texel, px.point.worldToTile * lWorld);
        if (f.isZero(0)) continue;
        if (options.shadows) {
          ++rays;
          if (caster.occluded(origin, lWorld)) continue;
        }
        const double probability = cdf[idx(q)] - (q > 0 ? cdf[idx(q) - 1] : 0.0);
        sum += f.cwiseProduct(map.texel(qx, qy)) * (map.pixelSolidAngle(qy) / probability);
      }
      out.radiance.at(x, y) = (sum * (light.scale / n)).cast<float>();
    }
    progress.advance();
  }
  progress.finish();
  out.shadowRays = rays;
  out.seconds = clock.seconds();
  return out;
}

double relativeRmse(const Image& image, const EnvironmentReference& reference) {
  if (image.width != reference.radiance.width || image.height != reference.radiance.height)
    fail("relative RMSE: image {}×{} against a reference of {}×{}", image.width, image.height,
         reference.radiance.width, reference.radiance.height);
  double num = 0, den = 0;
  for (std::size_t p = 0; p < reference.evaluated.size(); ++p) {
    if (!reference.evaluated[p]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double a = image.rgb[3 * p + c], r = reference.radiance.rgb[3 * p + c];
      num += (a - r) * (a - r);
      den += r * r;
    }
  }
  if (!(den > 0)) fail("relative RMSE: the reference has no evaluated pixel with radiance");
  return std::sqrt(num / den);
}

}  // namespace btf::engine
