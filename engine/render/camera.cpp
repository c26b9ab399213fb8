// The shared pinhole camera (camera.h).
#include "engine/render/camera.h"

#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::engine {

Eigen::Vector3d CameraView::rayDirection(double px, double py) const {
  const double sx = (2 * px / width - 1) * tanHalfFov * aspect();
  const double sy = (1 - 2 * py / height) * tanHalfFov;
  return (forward + sx * right + sy * up).normalized();
}

Eigen::Matrix4d CameraView::viewProjection() const {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  // Camera space: x = right, y = down (image y), z = forward.
  view.row(0).head<3>() = right.transpose();
  view.row(1).head<3>() = -up.transpose();
  view.row(2).head<3>() = forward.transpose();
  view(0, 3) = -right.dot(eye);
  view(1, 3) = up.dot(eye);
  view(2, 3) = -forward.dot(eye);
  // Perspective: x_ndc = x / (z tan·aspect), y_ndc = y / (z tan), depth = f (z − n) / (z (f − n)).
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = 1 / (tanHalfFov * aspect());
  projection(1, 1) = 1 / tanHalfFov;
  projection(2, 2) = farPlane / (farPlane - nearPlane);
  projection(2, 3) = -farPlane * nearPlane / (farPlane - nearPlane);
  projection(3, 2) = 1;
  return projection * view;
}

CameraView makeCameraView(const SceneCamera& camera, std::span<const Eigen::Vector3d> points, int width,
                          int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    fail("camera: image size {}×{} out of range 1..16384", width, height);
  if (!(camera.fovDeg > 1 && camera.fovDeg < 170)) fail("camera: field of view {}° out of range (1, 170)", camera.fovDeg);
  if (points.empty()) fail("camera: the scene has no vertices to frame");
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double radius = 1e-9;
  for (const Eigen::Vector3d& p : points) radius = std::max(radius, (p - centre).norm());

  CameraView view;
  view.width = width;
  view.height = height;
  view.tanHalfFov = std::tan(0.5 * camera.fovDeg * std::numbers::pi / 180);
  Eigen::Vector3d target = camera.target, up = camera.up;
  if (camera.autoFrame) {
    const double az = camera.azimuthDeg * std::numbers::pi / 180, el = camera.elevationDeg * std::numbers::pi / 180;
    const Eigen::Vector3d toCamera(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    const double halfAngle = std::atan(view.tanHalfFov * std::min(1.0, view.aspect()));
    target = centre;
    view.eye = centre + toCamera * (1.08 * radius / std::sin(halfAngle));
    up = std::abs(toCamera.y()) > 0.999 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  } else {
    view.eye = camera.position;
  }
  const Eigen::Vector3d toTarget = target - view.eye;
  if (!(toTarget.norm() > 1e-12)) fail("camera: the position equals the target");
  view.forward = toTarget.normalized();
  const Eigen::Vector3d right = view.forward.cross(up);
  if (!(right.norm() > 1e-9 * up.norm())) fail("camera: \"up\" is parallel to the view direction");
  view.right = right.normalized();
  view.up = view.right.cross(view.forward);
  const double distance = (centre - view.eye).dot(view.forward);
  view.farPlane = distance + 1.01 * radius;
  view.nearPlane = std::max(view.farPlane * 1e-4, distance - 1.01 * radius);
  return view;
}

}  // namespace btf::engine
