#pragma once
// The shading arithmetic of one pixel, shared by the CPU reference renderer
// and mirrored line by line by the Vulkan shaders (paper §4.2, DESIGN.md
// "Rendering"). Plain loops over fixed-size arrays, so a GLSL port is a
// transliteration. All directions are unit vectors; "tile" directions are in
// the tile frame of the surface point (z = normal, render_surface.h).
//
// The math, once:
//   C_ch        texel coefficients of channel ch, k_l × k_v (row-major, j_l major:
//               TileLibrary::texelCoefficients, layer order of shbtf.h), dequantized
//   v_t = W v   view direction (surface → eye) in the tile frame, W = worldToTile
//   c(v)_ch,i = Σ_j C_ch[i][j] y_j(v_t)                   (ViewTexel; 0 when v_t.z ≤ 0)
//   f(l, v)_ch = Σ_i y_i(l_t) c(v)_ch,i                   (btfValue; 0 when l_t.z ≤ 0;
//                                                          includes the cosine)
//   point:       L_o = f(l, v) · I / d²,  l = (p_light − p)/d
//   directional: L_o = f(l, v) · E
//   SH env:      L_o,ch = Σ_i c(v)_ch,i · (A D(W) c_e,ch)_i     (A: k_l × k_e block, scene_data.h)
//   per-vertex:  L_o,ch = Σ_i c(v)_ch,i · (Z(−frameTurns) a_ch)_i, a = Σ_corners b_k a_k
//   sampled:     L_o = Σ_i V_i f(l_i, v) E_i
// Shadow rays start at p + ε n with ε = kShadowBias × the scene's bounding
// radius (n the interpolated normal, on the side of the light: a light below
// the horizon contributes 0 anyway), tMin 0, tMax the light distance − ε for
// point lights, ∞ for directional ones.
#include "engine/render/render_surface.h"
#include "engine/render/scene_data.h"
#include "engine/synth/btftiles_file.h"

#include <Eigen/Core>

#include <array>

namespace btf::engine {

inline constexpr int kMaxShadingBands = 8;  // k ≤ 64 per direction
inline constexpr int kMaxShadingCoefficients = kMaxShadingBands * kMaxShadingBands;
inline constexpr double kShadowBias = 1e-4;  // × scene bounding radius

// c(v) of one texel for one view direction: the light-side coefficients of
// the BTF slice at that view, per channel.
struct ViewTexel {
  int lightBands = 0;  // k_l = lightBands²
  bool visible = false;  // view above the tile horizon (else every term is 0)
  std::array<double, 3 * kMaxShadingCoefficients> c{};  // [channel·k_l + i]
  double at(int channel, int i) const { return c[static_cast<std::size_t>(channel * lightBands * lightBands + i)]; }
};

// Dequantizes the point's texel and contracts it with y(W·toEye).
// Preconditions: toEye unit (world), tiles.lightBands(), viewBands() ≤ kMaxShadingBands,
// point.tileId / texel in range of `tiles`.
ViewTexel viewTexel(const TileLibrary& tiles, const SurfacePoint& point, const Eigen::Vector3d& toEye);

// f(l, v) per channel for a unit tile-frame light direction; 0 below the horizon.
Eigen::Vector3d btfValue(const ViewTexel& texel, const Eigen::Vector3d& lightTile);

// Unshadowed radiance of a point/directional light (visibility is the caller's).
Eigen::Vector3d localLightRadiance(const ViewTexel& texel, const SurfacePoint& point, const PreparedLocalLight& light);
// Unit world direction towards the light and its distance (∞ for directional).
Eigen::Vector3d directionToLight(const SurfacePoint& point, const PreparedLocalLight& light, double& distance);

// Unshadowed radiance of one sampled directional light (world direction).
Eigen::Vector3d directionalRadiance(const ViewTexel& texel, const SurfacePoint& point, const DirectionalLight& light);

// A D(W) c_e for the point's frame: k_l × 3 values [channel·k_l + i] into out.
void shEnvironmentVector(const PreparedShEnvironment& env, const Eigen::Matrix3d& worldToFrame, int lightBands,
                         double* out);
// Frequency-domain environment radiance, per-pixel rotation.
Eigen::Vector3d shEnvironmentRadiance(const ViewTexel& texel, const SurfacePoint& point,
                                      const PreparedShEnvironment& env);
// Per-vertex variant: `interpolated` is the barycentric mix of the corners'
// a_v (k_l × 3, layout of PreparedShEnvironment::perVertex), turned into the
// tile frame here by −frameTurns quarter turns about the normal.
Eigen::Vector3d shEnvironmentRadianceFromVertex(const ViewTexel& texel, const float* interpolated, int frameTurns);

// World → chart frame of a render vertex (rows: orthonormalised tangent,
// bitangent, normal; the same Gram–Schmidt as RenderSurface::locate).
Eigen::Matrix3d vertexChartFrame(const RenderVertex& vertex);

}  // namespace btf::engine
