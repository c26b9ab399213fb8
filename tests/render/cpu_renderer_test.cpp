// The CPU reference renderer (cpu_renderer.h): primary rays land where the
// camera says, a pixel under a point light is the BTF value × I/d² of its
// texel, macroscale shadows darken exactly the shadowed region, per-vertex
// SH matches per-pixel SH on a plane (one frame everywhere), the image is
// deterministic; the Monte Carlo environment reference agrees with the SH
// result where SH is exact (a constant environment); tone-map formulas.
#include "engine/render/cpu_renderer.h"
#include "engine/render/environment_reference.h"
#include "engine/render/tone_map.h"

#include "engine/mesh/procedural.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"
#include "tests/render/render_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// A 4 × 4 plane at z = 0 seen from above and in front, plus (optionally) a
// 1 × 1 occluder at z = 1 over the centre. One tile library.
struct TwoPlanes {
  testing::TempFolder folder{"btftile-cpu-renderer"};
  TileLibrary tiles = testing::randomTileLibrary(3, 3, 8, 9);
  Scene scene;
  explicit TwoPlanes(bool occluder) {
    const Dressing ground = dressFromUvMesh(makePlane(4, 4, 2), {TileSet::Surface96, 2, 5});
    scene = testing::sceneOf(folder.path, ground, tiles, 96, 72);
    if (occluder) {
      Dressing top = dressFromUvMesh(makePlane(1, 1, 1), {TileSet::Surface96, 2, 6});
      for (Eigen::Vector3d& p : top.mesh.positions) p += Eigen::Vector3d(1.5, 1.5, 1.0);
      saveDressing(folder.path / "top.btfdress", top);
      SceneObject o = scene.objects[0];
      o.dressing = folder.path / "top.btfdress";
      scene.objects.push_back(o);
    }
    scene.camera.autoFrame = false;
    scene.camera.position = Eigen::Vector3d(2, -6, 6);
    scene.camera.target = Eigen::Vector3d(2, 2, 0);
    scene.camera.up = Eigen::Vector3d::UnitZ();
    scene.camera.fovDeg = 50;
  }
};

CameraView cameraOf(const SceneData& data) {
  return makeCameraView(data.scene.camera, data.mesh.positions, data.scene.output.width, data.scene.output.height);
}

TEST(CpuRenderer, PointLightPixelsAreTheBtfTimesInverseSquare) {
  TwoPlanes fx(false);
  SceneLight light;
  light.position = Eigen::Vector3d(1, 3, 2.5);
  light.intensity = Eigen::Vector3d(4, 3, 2);
  fx.scene.lights.push_back(light);
  const SceneData data = loadSceneData(fx.scene, true);
  const RenderResult r = renderSceneCpu(data);
  const CameraView camera = cameraOf(data);
  RenderStats stats;
  const GBuffer g = castPrimaryRays(data, RayCaster(data.mesh), camera, 1, stats);
  int checked = 0;
  for (int y = 0; y < camera.height; y += 3)
    for (int x = 0; x < camera.width; x += 3) {
      const GBufferPixel& px = g.at(x, y);
      EXPECT_EQ(r.covered[idx(y) * idx(camera.width) + idx(x)], px.covered() ? 1 : 0);
      if (!px.covered()) continue;
      // The hit is where the camera ray meets z = 0.
      const Eigen::Vector3d dir = camera.rayDirection(x + 0.5, y + 0.5);
      const Eigen::Vector3d hit = camera.eye - camera.eye.z() / dir.z() * dir;
      EXPECT_LT((px.point.position - hit).norm(), 1e-5);
      const Eigen::Vector3d l = light.position - px.point.position;
      const Eigen::Vector3d expected =
          fx.tiles.evaluate(px.point.tileId, px.point.texelX, px.point.texelY, px.point.worldToTile * l.normalized(),
                            px.point.worldToTile * (camera.eye - px.point.position).normalized())
              .cast<double>().cwiseProduct(light.intensity) / l.squaredNorm();
      const Eigen::Vector3d got = r.radiance.at(x, y).cast<double>();
      EXPECT_LT((got - expected).norm(), 1e-5 * std::max(1e-3, expected.norm())) << x << ", " << y;
      ++checked;
    }
  EXPECT_GT(checked, 50);
  EXPECT_EQ(r.stats.coveredPixels, stats.coveredPixels);
  EXPECT_EQ(r.stats.primaryRays, static_cast<std::uint64_t>(camera.width * camera.height));
  // Deterministic.
  EXPECT_EQ(renderSceneCpu(data).radiance.rgb, r.radiance.rgb);
}

// Pixels of the ground whose point lies in the square [lo, hi]² (x, y).
std::vector<std::size_t> groundPixels(const SceneData& data, double lo, double hi) {
  RenderStats stats;
  const GBuffer g = castPrimaryRays(data, RayCaster(data.mesh), cameraOf(data), 1, stats);
  std::vector<std::size_t> out;
  for (std::size_t p = 0; p < g.pixels.size(); ++p) {
    const GBufferPixel& px = g.pixels[p];
    const Eigen::Vector3d& q = px.point.position;
    if (px.object == 0 && q.x() > lo && q.x() < hi && q.y() > lo && q.y() < hi) out.push_back(p);
  }
  return out;
}

Eigen::Vector3d pixel(const RenderResult& r, std::size_t p) {
  return Eigen::Vector3d(r.radiance.rgb[3 * p], r.radiance.rgb[3 * p + 1], r.radiance.rgb[3 * p + 2]);
}

TEST(CpuRenderer, ShadowsDarkenOnlyTheShadowedRegion) {
  for (const bool point : {false, true}) {
    TwoPlanes fx(true);
    SceneLight light;
    light.type = point ? LightType::Point : LightType::Directional;
    light.position = Eigen::Vector3d(2, 2, 5);  // straight above the occluder
    light.direction = Eigen::Vector3d(0, 0, 1);
    light.shadows = true;
    fx.scene.lights.push_back(light);
    const SceneData shadowed = loadSceneData(fx.scene, true);
    fx.scene.lights[0].shadows = false;
    const SceneData unshadowed = loadSceneData(fx.scene, true);
    const RenderResult a = renderSceneCpu(shadowed), b = renderSceneCpu(unshadowed);
    EXPECT_GT(a.stats.shadowRays, 0u);
    EXPECT_EQ(b.stats.shadowRays, 0u);
    const std::vector<std::size_t> under = groundPixels(shadowed, 1.85, 2.15);
    const std::vector<std::size_t> open = groundPixels(shadowed, 3.2, 3.9);
    ASSERT_GT(under.size(), 3u);
    ASSERT_GT(open.size(), 3u);
    for (std::size_t p : under) {
      EXPECT_EQ(pixel(a, p).norm(), 0.0) << (point ? "point" : "directional");
      EXPECT_GT(pixel(b, p).norm(), 0.0);
    }
    for (std::size_t p : open) EXPECT_EQ(pixel(a, p), pixel(b, p));
  }
}

TEST(CpuRenderer, PerVertexShMatchesPerPixelOnAPlane) {
  TwoPlanes fx(false);
  SceneLight sky;
  sky.type = LightType::Environment;
  sky.builtinSky = true;
  sky.shBands = 4;
  fx.scene.lights.push_back(sky);
  const SceneData perPixel = loadSceneData(fx.scene, true);
  fx.scene.lights[0].shRotation = ShRotationMode::PerVertex;
  const SceneData perVertex = loadSceneData(fx.scene, true);
  const RenderResult a = renderSceneCpu(perPixel), b = renderSceneCpu(perVertex);
  double maxDiff = 0, maxValue = 0;
  for (std::size_t i = 0; i < a.radiance.rgb.size(); ++i) {
    maxDiff = std::max(maxDiff, static_cast<double>(std::abs(a.radiance.rgb[i] - b.radiance.rgb[i])));
    maxValue = std::max(maxValue, static_cast<double>(std::abs(a.radiance.rgb[i])));
  }
  EXPECT_GT(maxValue, 0);
  EXPECT_LT(maxDiff, 1e-5 * maxValue);  // one frame everywhere: interpolation is exact
}

TEST(EnvironmentReference, AgreesWithShForAConstantEnvironment) {
  TwoPlanes fx(false);
  Image constant(64, 32);
  for (float& v : constant.rgb) v = 0.7f;
  EnvironmentMap(constant, "constant").save(fx.folder.path / "constant.exr");
  SceneLight env;
  env.type = LightType::Environment;
  env.map = fx.folder.path / "constant.exr";
  env.shBands = 2;
  env.scale = 1.5;
  fx.scene.lights.push_back(env);
  const SceneData data = loadSceneData(fx.scene, true);
  const RenderResult sh = renderSceneCpu(data);
  EnvironmentReferenceOptions options;
  options.samplesPerPixel = 4096;
  options.pixelStride = 4;
  const EnvironmentReference ref = renderEnvironmentReference(data, 0, cameraOf(data), options);
  EXPECT_EQ(ref.samplesPerPixel, 4096);
  EXPECT_EQ(ref.shadowRays, 0u);
  // 4096 stratified samples of a smooth integrand (half of them below the
  // horizon): Monte Carlo noise well below 1%.
  EXPECT_LT(relativeRmse(sh.radiance, ref), 5e-3);
  // Shadows on an open plane change nothing but cost rays.
  options.shadows = true;
  const EnvironmentReference shadowed = renderEnvironmentReference(data, 0, cameraOf(data), options);
  EXPECT_GT(shadowed.shadowRays, 0u);
  EXPECT_EQ(shadowed.radiance.rgb, ref.radiance.rgb);
  EXPECT_THROW((void)renderEnvironmentReference(data, 5, cameraOf(data), options), Error);
}

TEST(ToneMap, OperatorsAndEncoding) {
  EXPECT_FLOAT_EQ(toneMapValue(1.0f, ToneMap::Reinhard, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(toneMapValue(1.0f, ToneMap::Reinhard, 3.0f), 0.75f);
  EXPECT_FLOAT_EQ(toneMapValue(2.0f, ToneMap::Clamp, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(toneMapValue(0.25f, ToneMap::Clamp, 2.0f), 0.5f);
  EXPECT_EQ(toneMapValue(-1.0f, ToneMap::Aces, 1.0f), 0.0f);
  EXPECT_EQ(toneMapValue(NAN, ToneMap::Reinhard, 1.0f), 0.0f);
  EXPECT_NEAR(toneMapValue(1e6f, ToneMap::Aces, 1.0f), 1.0f, 1e-6);
  float previous = 0;
  for (float x = 0.01f; x < 20; x *= 1.3f) {  // monotone
    const float y = toneMapValue(x, ToneMap::Aces, 1.0f);
    EXPECT_GE(y, previous);
    previous = y;
  }
  Image one(1, 1);
  one.rgb = {0.0f, 1.0f, 100.0f};
  const std::vector<std::uint8_t> codes = toneMapSrgb8(one, ToneMap::Reinhard, 0.0);
  EXPECT_EQ(codes, (std::vector<std::uint8_t>{0, encodeSrgb8(0.5f), encodeSrgb8(100.0f / 101.0f)}));
  EXPECT_EQ(toneMapSrgb8(one, ToneMap::Reinhard, 1.0)[1], encodeSrgb8(2.0f / 3.0f));  // one stop: × 2
}

}  // namespace
}  // namespace btf::engine
