#pragma once
// The pinhole camera both renderers use (DESIGN.md "Rendering"): the CPU
// reference shoots primary rays through pixel centres with rayDirection(),
// the Vulkan raster pipeline projects with viewProjection(); both describe
// the same camera, so a pixel sees the same surface point on both paths.
//
// Image convention: pixel (x, y) with x to the right and y DOWN, row 0 at the
// top; pixel centres at (x + 0.5, y + 0.5). viewProjection() maps world
// points to Vulkan clip space (x right, y down, depth 0 at `near`, 1 at `far`,
// no flip needed in the viewport), so NDC (−1, −1) is the top-left corner.
//
// Auto framing (SceneCamera::autoFrame): the camera looks at the centre of
// the scene's bounding box from azimuth (about +Y, from +Z towards +X) and
// elevation (above the horizontal plane), far enough that the bounding sphere
// (radius = max distance of a vertex from the centre) fits the narrower field
// of view with an 8% margin.
#include "engine/render/scene.h"

#include <Eigen/Core>

#include <span>

namespace btf::engine {

struct CameraView {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = -Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();     // unit, image x
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();        // unit, image −y
  double tanHalfFov = 0.36;  // vertical
  int width = 640, height = 480;
  double nearPlane = 0.01, farPlane = 100;  // distances along forward, file units

  double aspect() const { return static_cast<double>(width) / height; }
  // Unit world direction through image point (px, py) (pixels, y down).
  Eigen::Vector3d rayDirection(double px, double py) const;
  // World → Vulkan clip space (header), column-vector convention.
  Eigen::Matrix4d viewProjection() const;
};

// From the scene camera. `points` are the scene's vertex positions (for auto
// framing and the near/far planes; the planes enclose the bounding sphere).
// Throws btf::Error for a degenerate camera (eye at the target, up parallel to
// the view direction, fov outside (1°, 170°), no points, empty image).
CameraView makeCameraView(const SceneCamera& camera, std::span<const Eigen::Vector3d> points, int width,
                          int height);

}  // namespace btf::engine
