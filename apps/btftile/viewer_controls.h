#pragma once
// What the user changes in `btftile view` (issue #5 part 8), without any
// window: the orbit camera, the dragged light, the effect toggles that give a
// new render plan, and the tile-set switch. Everything here edits plain data
// (SceneCamera, SceneLight, SceneData::objects[].activeTileSet), so the tests
// drive it directly and the window code only maps events to these calls.
//
// Tile-set switching is instant by construction (DESIGN.md "Rendering"):
// every tile set of every object is loaded with the scene (scene_data.h), and a
// switch only changes which one each object's activeTileSet names — the
// dressing (cells, tile ids, rotations) and its RenderSurface arrays are never
// touched, so there is no retiling and no resynthesis.
#include "engine/render/camera.h"
#include "engine/render/effect_plan.h"
#include "engine/render/scene.h"
#include "engine/render/scene_data.h"

#include <Eigen/Core>

#include <vector>

namespace btf::app {

// A camera on a sphere around `target`: azimuth about +Y from +Z towards +X,
// elevation above the horizontal plane (degrees), distance in file units.
struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance = 3;
  double azimuthDeg = 30;
  double elevationDeg = 20;
  double fovDeg = 40;  // vertical

  // The orbit that reproduces `view` (its eye, forward and field of view),
  // turning about the point of the view axis nearest to `centre` (the scene's
  // bounding-box centre, where auto framing looks).
  static OrbitCamera fromView(const engine::CameraView& view, const Eigen::Vector3d& centre);
  Eigen::Vector3d eye() const;
  // An explicit SceneCamera (autoFrame off) for makeCameraView.
  engine::SceneCamera sceneCamera() const;
  // Mouse drag by (dx, dy) pixels (y down), kDegreesPerPixel per pixel, as if
  // grabbing the object: dragging right turns it to the right (the camera
  // moves left), dragging down tips its top towards the viewer (the camera
  // rises). Elevation stays within ±kMaxElevationDeg (the up vector stays valid).
  void drag(double dxPixels, double dyPixels);
  // Scroll: each step moves 10% closer (positive) or farther (negative).
  void zoom(double steps);

  static constexpr double kDegreesPerPixel = 0.4;
  static constexpr double kMaxElevationDeg = 89;
};

// The first point or directional light of the scene (the one light drags
// move); -1 when there is none.
int draggableLight(const engine::Scene& scene);

// Turns light `index` (point or directional) about `centre` by a drag of
// (dx, dy) pixels, like OrbitCamera::drag: a point light keeps its distance
// from `centre`, a directional light its unit direction. Precondition: index
// names a point or directional light (else btf::Error).
void dragLight(engine::Scene& scene, int index, const Eigen::Vector3d& centre, double dxPixels, double dyPixels);

// Per scene light: whether it contributes and whether it casts macroscale
// shadows. Starts from the scene file.
struct EffectToggles {
  std::vector<char> enabled;  // 0/1 (char: std::vector<bool> has no addressable elements)
  std::vector<char> shadows;

  static EffectToggles fromScene(const engine::Scene& scene);
  // The scene with the toggles applied: shadows set per light. Disabled
  // lights stay (so light indices keep their meaning); see planWithToggles.
  engine::Scene apply(const engine::Scene& scene) const;
};

// planRender of the enabled lights only, with every pass's light indices
// mapped back to `scene`'s numbering, so prepareLights(data, plan) prepares
// exactly the enabled lights. With no light enabled the plan has the raster
// and tone-map passes only.
engine::RenderPlan planWithToggles(const engine::Scene& scene, const EffectToggles& toggles);

// Makes tile set `set` (0-based; key '1' is set 0) active on every object
// that has it; objects with fewer sets keep theirs. Returns how many objects
// changed. Only SceneObjectData::activeTileSet (and the scene's copy,
// SceneObject::activeTileSet) is written.
int switchTileSet(engine::SceneData& data, int set);

// The largest number of tile sets of any object (the keys that do something).
int maxTileSets(const engine::SceneData& data);

}  // namespace btf::app
