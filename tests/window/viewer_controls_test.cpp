// The viewer's controls without a window: the orbit camera reproduces the
// scene camera and turns as documented, a dragged light keeps its distance,
// effect toggles give plans in the scene's light numbering, and switching tile
// sets only changes the active-set binding.
#include "apps/btftile/viewer_controls.h"
#include "engine/render/scene_data.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace btf::app {
namespace {

engine::Scene twoLightScene() {
  engine::Scene scene;
  engine::SceneLight point;
  point.type = engine::LightType::Point;
  point.position = Eigen::Vector3d(0, 2, 2);
  engine::SceneLight env;
  env.type = engine::LightType::Environment;
  env.builtinSky = true;
  env.shadows = true;
  scene.lights = {env, point};
  return scene;
}

TEST(OrbitCamera, ReproducesTheViewItWasMadeFrom) {
  const std::vector<Eigen::Vector3d> points{{-1, -1, -1}, {1, 1, 1}};
  engine::SceneCamera camera;  // auto framing
  camera.azimuthDeg = 35;
  camera.elevationDeg = 25;
  const engine::CameraView view = engine::makeCameraView(camera, points, 64, 48);
  const OrbitCamera orbit = OrbitCamera::fromView(view, Eigen::Vector3d::Zero());
  EXPECT_NEAR(orbit.azimuthDeg, 35, 1e-9);
  EXPECT_NEAR(orbit.elevationDeg, 25, 1e-9);
  EXPECT_NEAR(orbit.fovDeg, camera.fovDeg, 1e-9);
  const engine::CameraView again = engine::makeCameraView(orbit.sceneCamera(), points, 64, 48);
  EXPECT_LT((again.eye - view.eye).norm(), 1e-9);
  EXPECT_LT((again.forward - view.forward).norm(), 1e-9);
  EXPECT_LT((again.right - view.right).norm(), 1e-9);
}

TEST(OrbitCamera, DragTurnsByTheStatedRateAndClampsElevation) {
  OrbitCamera orbit;
  orbit.azimuthDeg = 10;
  orbit.elevationDeg = 0;
  orbit.drag(25, 0);  // right: the camera moves left, azimuth −10°
  EXPECT_NEAR(orbit.azimuthDeg, 0, 1e-12);
  orbit.drag(0, 1000);  // far down: the camera rises to the clamp
  EXPECT_EQ(orbit.elevationDeg, OrbitCamera::kMaxElevationDeg);
  const double d = (orbit.eye() - orbit.target).norm();
  EXPECT_NEAR(d, orbit.distance, 1e-12);
  orbit.zoom(1);
  EXPECT_NEAR(orbit.distance, 0.9 * d, 1e-12);
}

TEST(DragLight, KeepsDistanceAndTurnsOnlyTheDraggableLight) {
  engine::Scene scene = twoLightScene();
  ASSERT_EQ(draggableLight(scene), 1);
  const Eigen::Vector3d centre(0, 0, 0);
  const double r = scene.lights[1].position.norm();
  dragLight(scene, 1, centre, 40, -20);
  EXPECT_NEAR(scene.lights[1].position.norm(), r, 1e-12);
  EXPECT_GT((scene.lights[1].position - Eigen::Vector3d(0, 2, 2)).norm(), 0.1);
  EXPECT_THROW(dragLight(scene, 0, centre, 1, 1), Error);  // an environment cannot be dragged
}

TEST(EffectToggles, PlanUsesTheScenesLightNumbers) {
  const engine::Scene scene = twoLightScene();
  EffectToggles toggles = EffectToggles::fromScene(scene);
  engine::RenderPlan plan = planWithToggles(scene, toggles);
  EXPECT_TRUE(plan.buildsBvh);  // the environment casts shadows
  EXPECT_TRUE(plan.has(engine::PassKind::SampleLights));

  toggles.shadows[0] = 0;  // environment without shadows: SH, no BVH
  plan = planWithToggles(scene, toggles);
  EXPECT_FALSE(plan.buildsBvh);
  EXPECT_TRUE(plan.has(engine::PassKind::ShEnvironment));

  toggles.enabled[0] = 0;  // environment off: only the point light, still light 1
  plan = planWithToggles(scene, toggles);
  EXPECT_FALSE(plan.has(engine::PassKind::ShEnvironment));
  ASSERT_TRUE(plan.has(engine::PassKind::Local));
  for (const engine::PlannedPass& pass : plan.passes)
    if (pass.kind == engine::PassKind::Local) {
      EXPECT_EQ(pass.lights, std::vector<int>{1});
    }
}

TEST(SwitchTileSet, ChangesOnlyTheBindingOfObjectsThatHaveTheSet) {
  engine::SceneData data;
  data.objects.resize(2);
  data.scene.objects.resize(2);
  auto library = std::make_shared<const engine::TileLibrary>();
  data.objects[0].tileSets = {library, library, library};
  data.objects[1].tileSets = {library};
  EXPECT_EQ(maxTileSets(data), 3);
  EXPECT_EQ(switchTileSet(data, 2), 1);
  EXPECT_EQ(data.objects[0].activeTileSet, 2);
  EXPECT_EQ(data.scene.objects[0].activeTileSet, 2);
  EXPECT_EQ(data.objects[1].activeTileSet, 0);
  EXPECT_EQ(switchTileSet(data, 2), 0);  // already active
  EXPECT_EQ(switchTileSet(data, 0), 1);  // object 1 already has set 0
  EXPECT_THROW(switchTileSet(data, -1), Error);
}

}  // namespace
}  // namespace btf::app
