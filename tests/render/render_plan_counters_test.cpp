// The effect planner's promise, measured on the CPU renderer (issue #5 item
// 6): a scene pays only for what it asks for. Without shadowed lights no
// shadow BVH is used and no shadow ray is cast; without a shadowed
// environment nothing is sampled; without an environment nothing is
// projected to SH; and a shadowed environment samples exactly its lights.
#include "engine/render/cpu_renderer.h"

#include "engine/mesh/procedural.h"
#include "tests/render/render_test_util.h"

#include <gtest/gtest.h>

namespace btf::engine {
namespace {

struct Counters {
  RenderPlan plan;
  RenderStats stats;
};

Counters renderWith(const std::vector<SceneLight>& lights) {
  testing::TempFolder folder("btftile-plan-counters");
  const Dressing plane = dressFromUvMesh(makePlane(3, 3, 1), {TileSet::Surface96, 2, 5});
  Scene scene = testing::sceneOf(folder.path, plane, testing::randomTileLibrary(2, 2, 4, 1), 40, 30);
  scene.lights = lights;
  const SceneData data = loadSceneData(scene, true);
  return {planRender(scene), renderSceneCpu(data).stats};
}

SceneLight pointLight(bool shadows) {
  SceneLight l;
  l.position = Eigen::Vector3d(1, 1, 3);
  l.shadows = shadows;
  return l;
}

SceneLight sky(bool shadows, int samples = 16) {
  SceneLight l;
  l.type = LightType::Environment;
  l.builtinSky = true;
  l.shadows = shadows;
  l.samples = samples;
  l.shBands = 3;
  return l;
}

TEST(RenderPlanCounters, PointLightWithoutShadowsDoesNoExtraWork) {
  const Counters c = renderWith({pointLight(false)});
  EXPECT_FALSE(c.plan.buildsBvh);
  EXPECT_EQ(c.stats.bvhBuilds, 0);
  EXPECT_EQ(c.stats.shadowRays, 0u);
  EXPECT_EQ(c.stats.sampledLights, 0);
  EXPECT_EQ(c.stats.shProjections, 0);
  EXPECT_EQ(c.stats.time(PassKind::ShProject), 0.0);
  EXPECT_EQ(c.stats.time(PassKind::SampleLights), 0.0);
  EXPECT_EQ(c.stats.time(PassKind::ShadowRays), 0.0);
  EXPECT_EQ(c.stats.primaryBvhBuilds, 1);
  EXPECT_GT(c.stats.coveredPixels, 0u);
}

TEST(RenderPlanCounters, UnshadowedEnvironmentIsProjectedNotSampled) {
  const Counters c = renderWith({sky(false)});
  EXPECT_EQ(c.stats.shProjections, 1);
  EXPECT_EQ(c.stats.sampledLights, 0);
  EXPECT_EQ(c.stats.bvhBuilds, 0);
  EXPECT_EQ(c.stats.shadowRays, 0u);
}

TEST(RenderPlanCounters, ShadowedEnvironmentIsSampledNotProjected) {
  const Counters c = renderWith({sky(true, 16)});
  EXPECT_EQ(c.stats.shProjections, 0);
  EXPECT_EQ(c.stats.sampledLights, 16);
  EXPECT_EQ(c.stats.bvhBuilds, 1);
  EXPECT_GT(c.stats.shadowRays, 0u);
  EXPECT_LE(c.stats.shadowRays, c.stats.coveredPixels * 16);
  EXPECT_LE(c.stats.shadowRays, c.plan.maxShadowRays);
}

TEST(RenderPlanCounters, ShadowRaysOnlyForShadowedLights) {
  const Counters c = renderWith({pointLight(false), pointLight(true), sky(false)});
  EXPECT_EQ(c.stats.bvhBuilds, 1);
  EXPECT_EQ(c.stats.shProjections, 1);
  EXPECT_EQ(c.stats.sampledLights, 0);
  // One shadowed light above every covered point of the plane: one ray each.
  EXPECT_EQ(c.stats.shadowRays, c.stats.coveredPixels);
}

}  // namespace
}  // namespace btf::engine
