// The per-pixel shading arithmetic (btf_shading.h; paper §4.2). Every loop
// here has a line-by-line counterpart in the Vulkan shaders.
#include "engine/render/btf_shading.h"

#include "engine/sh/basis.h"
#include "engine/sh/rotation.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

}  // namespace

ViewTexel viewTexel(const TileLibrary& tiles, const SurfacePoint& point, const Eigen::Vector3d& toEye) {
  ViewTexel out;
  const int lb = tiles.lightBands(), vb = tiles.viewBands();
  BTF_DCHECK(lb <= kMaxShadingBands && vb <= kMaxShadingBands);
  out.lightBands = lb;
  const Eigen::Vector3d v = point.worldToTile * toEye;
  if (v.z() <= 0) return out;
  out.visible = true;
  const int kl = lb * lb, kv = vb * vb;
  std::array<double, kMaxShadingCoefficients> yv{};
  evalSh(vb, v, yv.data());
  std::array<float, 3 * kMaxShadingCoefficients * kMaxShadingCoefficients> coefficients;  // filled below
  tiles.texelCoefficients(point.tileId, point.texelX, point.texelY, coefficients.data());
  // c(v)_ch,i = Σ_j C_ch[i][j] y_j(v).
  for (int ch = 0; ch < 3; ++ch)
    for (int i = 0; i < kl; ++i) {
      const float* row = coefficients.data() + idx((ch * kl + i) * kv);
      double sum = 0;
      for (int j = 0; j < kv; ++j) sum += row[j] * yv[idx(j)];
      out.c[idx(ch * kl + i)] = sum;
    }
  return out;
}

Eigen::Vector3d btfValue(const ViewTexel& texel, const Eigen::Vector3d& lightTile) {
  if (!texel.visible || lightTile.z() <= 0) return Eigen::Vector3d::Zero();
  const int kl = texel.lightBands * texel.lightBands;
  std::array<double, kMaxShadingCoefficients> yl{};
  evalSh(texel.lightBands, lightTile, yl.data());
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int ch = 0; ch < 3; ++ch)
    for (int i = 0; i < kl; ++i) f[ch] += yl[idx(i)] * texel.c[idx(ch * kl + i)];
  return f;
}

Eigen::Vector3d directionToLight(const SurfacePoint& point, const PreparedLocalLight& light, double& distance) {
  if (!light.point) {
    distance = std::numeric_limits<double>::infinity();
    return light.direction;
  }
  const Eigen::Vector3d d = light.position - point.position;
  distance = d.norm();
  return distance > 0 ? Eigen::Vector3d(d / distance) : point.normal();
}

Eigen::Vector3d localLightRadiance(const ViewTexel& texel, const SurfacePoint& point, const PreparedLocalLight& light) {
  double distance = 0;
  const Eigen::Vector3d l = directionToLight(point, light, distance);
  const Eigen::Vector3d f = btfValue(texel, point.worldToTile * l);
  if (!light.point) return f.cwiseProduct(light.power);
  if (!(distance > 0)) return Eigen::Vector3d::Zero();
  return f.cwiseProduct(light.power) / (distance * distance);
}

Eigen::Vector3d directionalRadiance(const ViewTexel& texel, const SurfacePoint& point, const DirectionalLight& light) {
  return btfValue(texel, point.worldToTile * light.direction).cwiseProduct(light.irradiance);
}

void shEnvironmentVector(const PreparedShEnvironment& env, const Eigen::Matrix3d& worldToFrame, int lightBands,
                         double* out) {
  const int ke = env.bands * env.bands, kl = lightBands * lightBands;
  BTF_DCHECK(env.autocorrelation.rows() >= std::max(ke, kl));
  // r = D(W) c_e: the environment in the frame (rotation.h semantics, R = W).
  Eigen::MatrixXd r = env.coefficients;
  applyShRotation(shRotation(env.bands, worldToFrame), env.bands, r);
  // out_ch,i = Σ_j A[i][j] r_j,ch  (A: k_l × k_e block).
  for (int ch = 0; ch < 3; ++ch)
    for (int i = 0; i < kl; ++i) {
      double sum = 0;
      for (int j = 0; j < ke; ++j) sum += env.autocorrelation(i, j) * r(j, ch);
      out[ch * kl + i] = sum;
    }
}

Eigen::Vector3d shEnvironmentRadiance(const ViewTexel& texel, const SurfacePoint& point,
                                      const PreparedShEnvironment& env) {
  if (!texel.visible) return Eigen::Vector3d::Zero();
  const int kl = texel.lightBands * texel.lightBands;
  std::array<double, 3 * kMaxShadingCoefficients> a{};
  shEnvironmentVector(env, point.worldToTile, texel.lightBands, a.data());
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int ch = 0; ch < 3; ++ch)
    for (int i = 0; i < kl; ++i) out[ch] += texel.c[idx(ch * kl + i)] * a[idx(ch * kl + i)];
  return out;
}

Eigen::Vector3d shEnvironmentRadianceFromVertex(const ViewTexel& texel, const float* interpolated, int frameTurns) {
  if (!texel.visible) return Eigen::Vector3d::Zero();
  const int bands = texel.lightBands, kl = bands * bands;
  // Z(−frameTurns): per band l and m > 0 the pair (y_{l,m}, y_{l,−m}) turns by
  // m·(−frameTurns)·90°; entries are 0/±1 (shRotationZQuarterTurns).
  const Eigen::MatrixXd turn = shRotationZQuarterTurns(bands, -frameTurns);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int ch = 0; ch < 3; ++ch)
    for (int i = 0; i < kl; ++i) {
      double a = 0;
      for (int j = 0; j < kl; ++j)
        if (turn(i, j) != 0) a += turn(i, j) * static_cast<double>(interpolated[j * 3 + ch]);
      out[ch] += texel.c[idx(ch * kl + i)] * a;
    }
  return out;
}

Eigen::Matrix3d vertexChartFrame(const RenderVertex& vertex) {
  Eigen::Vector3f t(vertex.tangent[0], vertex.tangent[1], vertex.tangent[2]);
  Eigen::Vector3f b(vertex.bitangent[0], vertex.bitangent[1], vertex.bitangent[2]);
  Eigen::Vector3f n(vertex.normal[0], vertex.normal[1], vertex.normal[2]);
  n.normalize();
  t = t - n * n.dot(t);
  if (t.squaredNorm() < 1e-20f) t = b.cross(n);
  t.normalize();
  b = n.cross(t);
  Eigen::Matrix3d frame;
  frame.row(0) = t.cast<double>().transpose();
  frame.row(1) = b.cast<double>().transpose();
  frame.row(2) = n.cast<double>().transpose();
  return frame;
}

}  // namespace btf::engine
