// The Vulkan renderer (compute/gpu_renderer.h) against the CPU: the raster
// G-buffer against Embree primary rays through the same pixel centres; the
// shading pass against the CPU shading arithmetic (engine/render/
// btf_shading.h) at the very surface points the G-buffer names, for point,
// directional, shadowed and SH-environment lighting (per pixel and per
// vertex); and (issue #5 acceptance) whole renders of the dressed bunny
// against the CPU reference renderer after the same 8-bit tone map. On
// lavapipe with validation; any validation message fails.
#include "compute/gpu_renderer.h"
#include "engine/light/environment_sh.h"
#include "engine/light/procedural_sky.h"
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/render/btf_shading.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/ray_caster.h"
#include "engine/render/tone_map.h"
#include "engine/sh/hemisphere.h"
#include "engine/tiling/canonical_arrangement.h"
#include "engine/tiling/dressing.h"
#include "engine/util/error.h"
#include "gpu_test.h"
#include "tests/render/render_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace btf::compute {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// A Vulkan context with a graphics queue (the raster pass needs one).
class GpuRendererTest : public testing::GpuTest {
protected:
  void SetUp() override {
    testing::useTestEnvironmentDefaults();
    log_ = std::make_shared<MessageLog>();
    ContextOptions options;
    options.log = log_;
    options.graphics = true;
    Result<std::unique_ptr<Context>> created = Context::create(options);
    if (!created) GTEST_SKIP() << "no Vulkan device with graphics: " << created.error();
    context_ = std::move(created).value();
  }
};

// A torus dressed through its analytic UVs (scaled to 12 × 4 cells), with one
// or two synthetic tile sets.
engine::SceneData torusScene(int tileSets) {
  engine::TriangleMesh mesh = engine::makeTorus(48, 16);
  for (Eigen::Vector2d& uv : mesh.uvs) uv = Eigen::Vector2d(12 * uv.x(), 4 * uv.y());
  engine::SceneData scene;
  engine::SceneObjectData object;
  object.dressing = engine::dressFromUvMesh(mesh, {engine::TileSet::Surface96, 2, 3});
  object.surface = engine::buildRenderSurface(object.dressing, 1, "torus");
  using engine::testing::randomTileLibrary;
  object.tileSets.push_back(std::make_shared<engine::TileLibrary>(randomTileLibrary(3, 3, 8, 11, 700)));
  // More than 65536 entries: uint32 index maps.
  if (tileSets > 1)
    object.tileSets.push_back(std::make_shared<engine::TileLibrary>(randomTileLibrary(2, 2, 16, 12, 70000)));
  scene.mesh = object.dressing.mesh;
  scene.triangleObject.assign(idx(scene.mesh.triangleCount()), 0);
  scene.objects.push_back(std::move(object));
  return scene;
}

engine::CameraView torusCamera(const engine::SceneData& scene, int width, int height) {
  engine::SceneCamera camera;
  camera.azimuthDeg = 25;
  camera.elevationDeg = 40;
  return engine::makeCameraView(camera, scene.mesh.positions, width, height);
}

TEST_F(GpuRendererTest, RasterMatchesEmbreePrimaryRays) {
  const engine::SceneData scene = torusScene(1);
  const engine::CameraView camera = torusCamera(scene, 160, 120);
  GpuRenderer renderer(context(), scene);
  const std::vector<GBufferTexel> g = renderer.rasterize(camera);
  const engine::RayCaster caster(scene.mesh);
  int covered = 0, same = 0, onlyOne = 0;
  double maxBaryDiff = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const GBufferTexel& t = g[idx(y * camera.width + x)];
      const engine::RayHit hit = caster.intersect(camera.eye, camera.rayDirection(x + 0.5, y + 0.5));
      if (hit.hit() != (t.triangle != 0)) ++onlyOne;
      if (!hit.hit() || t.triangle == 0) continue;
      ++covered;
      if (static_cast<int>(t.triangle) - 1 == hit.triangle) {
        ++same;
        maxBaryDiff = std::max({maxBaryDiff, std::abs(t.b1 - hit.u), std::abs(t.b2 - hit.v)});
      }
    }
  std::printf("raster vs Embree: %d pixels covered by both, %d same triangle (%.2f%%), %d covered by one only, "
              "max |Δb| %.2e\n",
              covered, same, 100.0 * same / covered, onlyOne, maxBaryDiff);
  ASSERT_GT(covered, 4000);
  EXPECT_GE(same, 0.99 * covered);
  EXPECT_LE(onlyOne, 0.01 * covered);
  EXPECT_LT(maxBaryDiff, 1e-3);
}


// The CPU shading (btf_shading.h) of the point the G-buffer texel names.
Eigen::Vector3d cpuShade(const engine::SceneData& scene, int tileSet, const GBufferTexel& g,
                         const engine::CameraView& camera, const engine::PreparedLights& lights,
                         const engine::RayCaster* shadows) {
  const engine::SceneObjectData& object = scene.objects[g.object];
  const engine::TileLibrary& tiles = *object.tileSets[idx(tileSet)];
  const int t = static_cast<int>(g.triangle) - 1;
  const engine::SurfacePoint p = object.surface.locate(t, g.b1, g.b2, tiles.tileSize());
  const engine::ViewTexel texel = engine::viewTexel(tiles, p, (camera.eye - p.position).normalized());
  // Shadow rays as engine::renderCpu casts them.
  const Eigen::Vector3d origin = engine::shadowOrigin(p, engine::sceneRadius(scene));
  auto visible = [&](Eigen::Vector3d direction, bool toPoint) {
    double tMax = INFINITY;
    if (toPoint) {
      tMax = direction.norm() * (1 - 1e-6);
      direction.normalize();
    }
    return !shadows->occluded(origin, direction, 0, tMax);
  };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const engine::PreparedLocalLight& l : lights.local) {
    if (l.shadows && !visible(l.point ? Eigen::Vector3d(l.position - origin) : l.direction, l.point)) continue;
    sum += engine::localLightRadiance(texel, p, l);
  }
  for (const engine::PreparedSampledEnvironment& env : lights.sampledEnvironments)
    for (const engine::DirectionalLight& l : env.lights)
      if (visible(l.direction, false)) sum += engine::directionalRadiance(texel, p, l);
  for (const engine::PreparedShEnvironment& env : lights.shEnvironments) {
    if (env.rotation == engine::ShRotationMode::PerPixel) {
      sum += engine::shEnvironmentRadiance(texel, p, env);
      continue;
    }
    const int kl = tiles.lightBands() * tiles.lightBands();
    const std::vector<float>& a = env.perVertex[g.object];
    const std::uint32_t* corner = object.surface.indices.data() + 3 * idx(t);
    const float w1 = g.b1, w2 = g.b2, w0 = 1.0f - w1 - w2;
    std::vector<float> mixed(3 * idx(kl));
    for (std::size_t k = 0; k < mixed.size(); ++k)
      mixed[k] = w0 * a[corner[0] * mixed.size() + k] + w1 * a[corner[1] * mixed.size() + k] +
                 w2 * a[corner[2] * mixed.size() + k];
    const int frameTurns = object.surface.cells[idx(p.cell)].frameTurns;
    sum += engine::shEnvironmentRadianceFromVertex(texel, mixed.data(), frameTurns);
  }
  return sum;
}

struct Agreement {
  int pixels = 0;
  int outliers = 0;     // |Δ| > tolerance in some channel
  double maxDiff = 0;   // over non-outliers
  double meanDiff = 0;  // over all covered pixels and channels
  double maxValue = 0;
};

// GPU radiance against cpuShade at every covered pixel; tolerance relative
// to the image's largest value.
Agreement compareWithCpu(const engine::SceneData& scene, int tileSet, const std::vector<GBufferTexel>& g,
                         const engine::RenderResult& gpu, const engine::CameraView& camera,
                         const engine::PreparedLights& lights, double relativeTolerance) {
  std::unique_ptr<engine::RayCaster> caster;
  if (lights.shadowedLights() > 0) caster = std::make_unique<engine::RayCaster>(scene.mesh);
  std::vector<Eigen::Vector3d> expected(g.size(), Eigen::Vector3d::Zero());
  Agreement a;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i].triangle != 0) {
      expected[i] = cpuShade(scene, tileSet, g[i], camera, lights, caster.get());
      a.maxValue = std::max(a.maxValue, expected[i].cwiseAbs().maxCoeff());
    }
  const double tolerance = relativeTolerance * a.maxValue;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(gpu.covered[i], g[i].triangle != 0 ? 1 : 0);
    if (g[i].triangle == 0) {
      EXPECT_EQ(Eigen::Vector3f(&gpu.radiance.rgb[3 * i]), Eigen::Vector3f::Zero());
      continue;
    }
    ++a.pixels;
    const double d = (Eigen::Vector3f(&gpu.radiance.rgb[3 * i]).cast<double>() - expected[i]).cwiseAbs().maxCoeff();
    a.meanDiff += d;
    if (d > tolerance) ++a.outliers;
    else a.maxDiff = std::max(a.maxDiff, d);
  }
  a.meanDiff /= std::max(1, a.pixels);
  return a;
}

void report(const char* what, const Agreement& a) {
  std::printf("%s: %d pixels, max value %.4g, max |gpu - cpu| %.3g (%.2e relative), mean %.3g, %d outliers\n", what,
              a.pixels, a.maxValue, a.maxDiff, a.maxDiff / a.maxValue, a.meanDiff, a.outliers);
}

engine::PreparedLocalLight pointLight(const Eigen::Vector3d& position, const Eigen::Vector3d& intensity, bool shadows) {
  engine::PreparedLocalLight l;
  l.point = true;
  l.position = position;
  l.power = intensity;
  l.shadows = shadows;
  return l;
}

// Renders, reads the G-buffer of the same frame and compares.
Agreement renderAndCompare(GpuRenderer& renderer, const engine::SceneData& scene, int tileSet,
                           const engine::CameraView& camera, const engine::PreparedLights& lights,
                           double relativeTolerance, const char* what) {
  const engine::RenderResult gpu = renderer.render(camera, engine::RenderPlan{}, lights);
  const std::vector<GBufferTexel> g = renderer.rasterize(camera);
  const Agreement a = compareWithCpu(scene, tileSet, g, gpu, camera, lights, relativeTolerance);
  report(what, a);
  return a;
}

// Tolerance: float shading against double; a pixel whose texel lookup lands
// on the other side of a texel edge through rounding is an outlier (rare).
constexpr double kShadingTolerance = 2e-4;

TEST_F(GpuRendererTest, LocalLightsMatchCpuShadingForBothIndexWidths) {
  engine::SceneData scene = torusScene(2);
  const engine::CameraView camera = torusCamera(scene, 160, 120);
  engine::PreparedLights lights;
  const Eigen::Vector3d lightPosition = camera.eye + 0.5 * camera.up + 0.3 * camera.right;
  lights.local.push_back(pointLight(lightPosition, Eigen::Vector3d(8, 7, 6), false));
  engine::PreparedLocalLight sun;
  sun.point = false;
  sun.direction = Eigen::Vector3d(0.3, 1, 0.2).normalized();
  sun.power = Eigen::Vector3d(1, 0.9, 0.8);
  lights.local.push_back(sun);
  GpuRenderer renderer(context(), scene);
  ASSERT_EQ(scene.objects[0].tileSets[0]->table.indexBytes(), 2);
  ASSERT_EQ(scene.objects[0].tileSets[1]->table.indexBytes(), 4);
  for (int set : {0, 1}) {
    renderer.setActiveTileSet(0, set);
    const Agreement a = renderAndCompare(renderer, scene, set, camera, lights, kShadingTolerance,
                                         set == 0 ? "point + directional, uint16 indices" : "uint32 indices");
    EXPECT_GT(a.maxValue, 0.1);
    EXPECT_LE(a.outliers, a.pixels / 200);
  }
  EXPECT_THROW(renderer.setActiveTileSet(0, 2), Error);
  EXPECT_THROW(renderer.setActiveTileSet(1, 0), Error);
}

TEST_F(GpuRendererTest, ShadowedLightsMatchCpuVisibility) {
  const engine::SceneData scene = torusScene(1);
  const engine::CameraView camera = torusCamera(scene, 160, 120);
  engine::PreparedLights lights;
  // Low, to the side: the torus shadows itself.
  lights.local.push_back(pointLight(Eigen::Vector3d(2.5, 0.3, 0.8), Eigen::Vector3d(5, 5, 5), true));
  engine::PreparedSampledEnvironment env;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0.2), Eigen::Vector3d(-1, 1, 0.1)})
    env.lights.push_back({d.normalized(), Eigen::Vector3d(0.3, 0.4, 0.5)});
  lights.sampledEnvironments.push_back(env);
  GpuRenderer renderer(context(), scene);
  const engine::RenderResult gpu = renderer.render(camera, engine::RenderPlan{}, lights);
  EXPECT_EQ(gpu.stats.bvhBuilds, 1);
  // No ray where the light is below the horizon.
  EXPECT_GT(gpu.stats.shadowRays, gpu.stats.coveredPixels);
  EXPECT_LT(gpu.stats.shadowRays, 4 * gpu.stats.coveredPixels);
  const Agreement a = renderAndCompare(renderer, scene, 0, camera, lights, kShadingTolerance, "shadowed lights");
  EXPECT_LE(a.outliers, a.pixels / 200);
  // The BVH is kept for the next frame.
  EXPECT_EQ(renderer.render(camera, engine::RenderPlan{}, lights).stats.bvhBuilds, 0);
}

engine::PreparedShEnvironment shEnvironment(int bands, int lightBands, engine::ShRotationMode mode) {
  engine::PreparedShEnvironment env;
  env.bands = bands;
  env.coefficients = engine::projectEnvironment(engine::proceduralSky({.height = 32}), bands).coefficients;
  env.autocorrelation = engine::hemisphericalAutocorrelation(std::max(bands, lightBands));
  env.rotation = mode;
  return env;
}

TEST_F(GpuRendererTest, ShEnvironmentPerPixelMatchesCpuShading) {
  const engine::SceneData scene = torusScene(1);
  const engine::CameraView camera = torusCamera(scene, 160, 120);
  GpuRenderer renderer(context(), scene);
  // More, equal and fewer environment bands than the tile set's 3 light bands.
  for (int bands : {5, 3, 2}) {
    engine::PreparedLights lights;
    lights.shEnvironments.push_back(shEnvironment(bands, 3, engine::ShRotationMode::PerPixel));
    const std::string what = std::to_string(bands) + "-band SH environment, per pixel";
    const Agreement a = renderAndCompare(renderer, scene, 0, camera, lights, kShadingTolerance, what.c_str());
    EXPECT_GT(a.maxValue, 0.05);
    EXPECT_LE(a.outliers, a.pixels / 200);
  }
}

TEST_F(GpuRendererTest, ShEnvironmentPerVertexMatchesCpuShading) {
  const engine::SceneData scene = torusScene(1);
  const engine::CameraView camera = torusCamera(scene, 160, 120);
  engine::PreparedLights lights;
  engine::PreparedShEnvironment env = shEnvironment(4, 3, engine::ShRotationMode::PerVertex);
  const int kl = 9;
  std::vector<float>& a = env.perVertex.emplace_back();
  env.perVertexBands.push_back(3);
  for (const engine::RenderVertex& v : scene.objects[0].surface.vertices) {
    double out[3 * kl];
    engine::shEnvironmentVector(env, engine::vertexChartFrame(v), 3, out);
    for (int i = 0; i < kl; ++i)
      for (int ch = 0; ch < 3; ++ch) a.push_back(static_cast<float>(out[ch * kl + i]));
  }
  lights.shEnvironments.push_back(env);
  GpuRenderer renderer(context(), scene);
  const Agreement agreement =
      renderAndCompare(renderer, scene, 0, camera, lights, kShadingTolerance, "4-band SH environment, per vertex");
  EXPECT_GT(agreement.maxValue, 0.05);
  EXPECT_LE(agreement.outliers, agreement.pixels / 200);
}


// The dressed bunny (polycube map, ~300 cells), dressed once for the tests below.
const engine::Dressing& bunnyDressing() {
  static const engine::Dressing dressing = [] {
    const auto path = std::filesystem::path(BTFTILE_SHARED_DIR) / "data" / "meshes" / "bunny.obj";
    engine::DressOptions options;
    options.targetCells = 300;
    options.tiling = {engine::TileSet::Surface96, 2, 7};
    return engine::dressMesh(engine::loadMesh(path), options, "bunny.obj").dressing;
  }();
  return dressing;
}

struct ToneMappedAgreement {
  int pixels = 0;               // covered in both
  int coverageMismatch = 0;     // covered in one only
  Eigen::Vector3d meanCodes = Eigen::Vector3d::Zero();  // mean |Δ| of the 8-bit codes per channel
  int maxCodes = 0;
};

// Issue #5 acceptance: Vulkan against the CPU reference renderer
// (engine::renderCpu), both tone-mapped with the scene's operator to sRGB 8-bit.
ToneMappedAgreement compareWithCpuRenderer(GpuRenderer& renderer, const engine::SceneData& data, const char* what) {
  const engine::RenderPlan plan = engine::planRender(data.scene);
  engine::RenderStats stats;
  const engine::PreparedLights lights = engine::prepareLights(data, plan, stats);
  const engine::CameraView camera =
      engine::makeCameraView(data.scene.camera, data.mesh.positions, data.scene.output.width, data.scene.output.height);
  const engine::RenderResult cpu = engine::renderCpu(data, plan, lights, camera, stats);
  const engine::RenderResult gpu = renderer.render(camera, plan, lights);
  const engine::SceneOutput& out = data.scene.output;
  const std::vector<std::uint8_t> a = engine::toneMapSrgb8(cpu.radiance, out.toneMap, out.exposure);
  const std::vector<std::uint8_t> b = engine::toneMapSrgb8(gpu.radiance, out.toneMap, out.exposure);
  ToneMappedAgreement r;
  for (std::size_t p = 0; p < cpu.covered.size(); ++p) {
    if (cpu.covered[p] != gpu.covered[p]) ++r.coverageMismatch;
    if (!cpu.covered[p] || !gpu.covered[p]) continue;
    ++r.pixels;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int{a[3 * p + idx(c)]} - int{b[3 * p + idx(c)]});
      r.meanCodes[c] += d;
      r.maxCodes = std::max(r.maxCodes, d);
    }
  }
  r.meanCodes /= std::max(1, r.pixels);
  std::printf("%s, %dx%d: %d pixels covered by both, %d by one only; mean |Δ| (8-bit codes) %.4f %.4f %.4f, max %d; "
              "GPU raster %.3f s, shading %.3f s; CPU total %.3f s\n",
              what, camera.width, camera.height, r.pixels, r.coverageMismatch, r.meanCodes[0], r.meanCodes[1],
              r.meanCodes[2], r.maxCodes, gpu.stats.time(engine::PassKind::Raster),
              gpu.stats.totalSeconds - gpu.stats.time(engine::PassKind::Raster), cpu.stats.totalSeconds);
  return r;
}

class BunnyRenderTest : public GpuRendererTest {
protected:
  engine::testing::TempFolder folder{"btftile-gpu-renderer"};
  engine::TileLibrary tiles = engine::testing::randomTileLibrary(4, 3, 16, 21, 3000);

  engine::Scene bunnyScene(const engine::SceneLight& light) {
    engine::Scene scene = engine::testing::sceneOf(folder.path, bunnyDressing(), tiles, 160, 120);
    scene.lights.push_back(light);
    return scene;
  }
};

TEST_F(BunnyRenderTest, PointLightMatchesCpuReferenceWithin1Of255) {
  const engine::Dressing& dressing = bunnyDressing();
  Eigen::Vector3d lo = dressing.mesh.positions[0], hi = lo;
  for (const Eigen::Vector3d& p : dressing.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  engine::SceneLight light;
  light.type = engine::LightType::Point;
  light.position = 0.5 * (lo + hi) + Eigen::Vector3d(0.6, 1.2, 1.0) * (hi - lo).norm();
  light.intensity = Eigen::Vector3d::Constant(3 * (hi - lo).squaredNorm());
  const engine::SceneData data = engine::loadSceneData(bunnyScene(light), true);
  GpuRenderer renderer(context(), data);
  const ToneMappedAgreement r = compareWithCpuRenderer(renderer, data, "bunny, point light");
  EXPECT_GT(r.pixels, 3000);
  EXPECT_LE(r.coverageMismatch, r.pixels / 100);
  EXPECT_LE(r.meanCodes.maxCoeff(), 1.0);
}

TEST_F(BunnyRenderTest, ShEnvironmentMatchesCpuReferenceWithin1Of255) {
  engine::SceneLight light;
  light.type = engine::LightType::Environment;
  light.builtinSky = true;
  light.shBands = 5;
  for (engine::ShRotationMode mode : {engine::ShRotationMode::PerPixel, engine::ShRotationMode::PerVertex}) {
    light.shRotation = mode;
    const engine::SceneData data = engine::loadSceneData(bunnyScene(light), true);
    GpuRenderer renderer(context(), data);
    const ToneMappedAgreement r = compareWithCpuRenderer(
        renderer, data, mode == engine::ShRotationMode::PerPixel ? "bunny, sky, SH per pixel" : "SH per vertex");
    EXPECT_GT(r.pixels, 3000);
    EXPECT_LE(r.coverageMismatch, r.pixels / 100);
    EXPECT_LE(r.meanCodes.maxCoeff(), 1.0);
  }
}

}  // namespace
}  // namespace btf::compute
