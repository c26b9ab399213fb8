// Orbit camera, light drag, effect toggles and tile-set switching of
// `btftile view` (issue #5 part 8). See viewer_controls.h.
#include "apps/btftile/viewer_controls.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::app {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Unit vector at azimuth (about +Y, from +Z towards +X) and elevation, degrees.
Eigen::Vector3d sphericalDirection(double azimuthDeg, double elevationDeg) {
  const double az = azimuthDeg * kDegToRad, el = elevationDeg * kDegToRad;
  return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

// Inverse of sphericalDirection for a non-zero vector.
void sphericalAngles(const Eigen::Vector3d& d, double& azimuthDeg, double& elevationDeg) {
  const Eigen::Vector3d u = d.normalized();
  elevationDeg = std::asin(std::clamp(u.y(), -1.0, 1.0)) / kDegToRad;
  azimuthDeg = std::atan2(u.x(), u.z()) / kDegToRad;
}

// Degrees into (−180, 180], so long drags do not grow the angle without bound.
double wrapDegrees(double deg) {
  const double wrapped = std::remainder(deg, 360.0);
  return wrapped == -180.0 ? 180.0 : wrapped;
}

}  // namespace

OrbitCamera OrbitCamera::fromView(const engine::CameraView& view, const Eigen::Vector3d& centre) {
  OrbitCamera orbit;
  // The nearest point of the view axis to the centre; at least a little in
  // front of the eye, so a centre behind the camera still gives an orbit.
  orbit.distance = std::max((centre - view.eye).dot(view.forward), 1e-3 * std::max(1.0, view.farPlane));
  orbit.target = view.eye + orbit.distance * view.forward;
  sphericalAngles(-view.forward, orbit.azimuthDeg, orbit.elevationDeg);
  orbit.elevationDeg = std::clamp(orbit.elevationDeg, -kMaxElevationDeg, kMaxElevationDeg);
  orbit.fovDeg = 2.0 * std::atan(view.tanHalfFov) / kDegToRad;
  return orbit;
}

Eigen::Vector3d OrbitCamera::eye() const { return target + distance * sphericalDirection(azimuthDeg, elevationDeg); }

engine::SceneCamera OrbitCamera::sceneCamera() const {
  engine::SceneCamera camera;
  camera.autoFrame = false;
  camera.position = eye();
  camera.target = target;
  camera.up = Eigen::Vector3d::UnitY();
  camera.fovDeg = fovDeg;
  return camera;
}

void OrbitCamera::drag(double dxPixels, double dyPixels) {
  azimuthDeg = wrapDegrees(azimuthDeg - dxPixels * kDegreesPerPixel);
  elevationDeg = std::clamp(elevationDeg + dyPixels * kDegreesPerPixel, -kMaxElevationDeg, kMaxElevationDeg);
}

void OrbitCamera::zoom(double steps) { distance *= std::pow(0.9, steps); }

int draggableLight(const engine::Scene& scene) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type != engine::LightType::Environment) return static_cast<int>(i);
  return -1;
}

void dragLight(engine::Scene& scene, int index, const Eigen::Vector3d& centre, double dxPixels, double dyPixels) {
  if (index < 0 || index >= static_cast<int>(scene.lights.size()) ||
      scene.lights[static_cast<std::size_t>(index)].type == engine::LightType::Environment)
    fail("viewer: light {} is not a point or directional light of the scene ({} lights)", index, scene.lights.size());
  engine::SceneLight& light = scene.lights[static_cast<std::size_t>(index)];
  const bool point = light.type == engine::LightType::Point;
  const Eigen::Vector3d offset = point ? Eigen::Vector3d(light.position - centre) : light.direction;
  const double radius = offset.norm();
  if (radius == 0) return;  // a point light at the centre has no direction to turn
  double az = 0, el = 0;
  sphericalAngles(offset, az, el);
  // The light follows the mouse: right moves it right, up raises it.
  az = wrapDegrees(az + dxPixels * OrbitCamera::kDegreesPerPixel);
  el = std::clamp(el - dyPixels * OrbitCamera::kDegreesPerPixel, -OrbitCamera::kMaxElevationDeg,
                  OrbitCamera::kMaxElevationDeg);
  const Eigen::Vector3d turned = sphericalDirection(az, el);
  if (point)
    light.position = centre + radius * turned;
  else
    light.direction = turned;
}

EffectToggles EffectToggles::fromScene(const engine::Scene& scene) {
  EffectToggles toggles;
  for (const engine::SceneLight& light : scene.lights) {
    toggles.enabled.push_back(1);
    toggles.shadows.push_back(light.shadows ? 1 : 0);
  }
  return toggles;
}

engine::Scene EffectToggles::apply(const engine::Scene& scene) const {
  if (enabled.size() != scene.lights.size() || shadows.size() != scene.lights.size())
    fail("viewer: effect toggles for {} lights, the scene has {}", enabled.size(), scene.lights.size());
  engine::Scene out = scene;
  for (std::size_t i = 0; i < out.lights.size(); ++i) out.lights[i].shadows = shadows[i] != 0;
  return out;
}

engine::RenderPlan planWithToggles(const engine::Scene& scene, const EffectToggles& toggles) {
  const engine::Scene toggled = toggles.apply(scene);
  engine::Scene enabledOnly = toggled;
  std::vector<int> original;  // index in `scene` of each light of enabledOnly
  enabledOnly.lights.clear();
  for (std::size_t i = 0; i < toggled.lights.size(); ++i)
    if (toggles.enabled[i]) {
      original.push_back(static_cast<int>(i));
      enabledOnly.lights.push_back(toggled.lights[i]);
    }
  engine::RenderPlan plan = engine::planRender(enabledOnly);
  for (engine::PlannedPass& pass : plan.passes)
    for (int& light : pass.lights) light = original[static_cast<std::size_t>(light)];
  return plan;
}

int switchTileSet(engine::SceneData& data, int set) {
  if (set < 0) fail("viewer: tile set {} does not exist (sets are numbered from 1 on the keys)", set + 1);
  int changed = 0;
  for (std::size_t i = 0; i < data.objects.size(); ++i) {
    engine::SceneObjectData& object = data.objects[i];
    if (set >= static_cast<int>(object.tileSets.size()) || object.activeTileSet == set) continue;
    object.activeTileSet = set;
    if (i < data.scene.objects.size()) data.scene.objects[i].activeTileSet = set;
    ++changed;
  }
  return changed;
}

int maxTileSets(const engine::SceneData& data) {
  int most = 0;
  for (const engine::SceneObjectData& object : data.objects)
    most = std::max(most, static_cast<int>(object.tileSets.size()));
  return most;
}

}  // namespace btf::app
