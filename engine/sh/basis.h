#pragma once
// Real orthonormal spherical harmonics, bands 0..L-1 (k = L² functions).
//
// Convention (the same in shaders/sh_basis.glsl): no Condon–Shortley phase,
//   y_{l,0}  = K_l^0 P_l^0(cosθ)
//   y_{l,m}  = √2 K_l^m cos(mφ) P_l^m(cosθ)     m > 0
//   y_{l,-m} = √2 K_l^m sin(mφ) P_l^m(cosθ)     m > 0
// with K_l^m = sqrt((2l+1)/(4π) (l-m)!/(l+m)!), P_l^m without the (-1)^m factor.
// So y_{1,-1} = c·y, y_{1,0} = c·z, y_{1,1} = c·x with c = sqrt(3/(4π)), which is
// the basis the Ivanic–Ruedenberg rotation recurrence is written for.
// Index of (l, m): l(l+1)+m. Directions are in the local frame of DESIGN.md
// (z = normal, θ from +z, φ from +x).
#include <Eigen/Core>

#include <span>

namespace btf::engine {

inline constexpr int kMaxShBands = 16;

constexpr int shCount(int bands) { return bands * bands; }
constexpr int shIndex(int l, int m) { return l * (l + 1) + m; }

// Unit vector for polar angle θ (from +z) and azimuth φ (from +x), radians.
Eigen::Vector3d directionFromAngles(double thetaRad, double phiRad);

// Evaluates all k = bands² functions at `dir` (any non-zero vector; it is
// normalised) into out[0..k). Precondition: 1 <= bands <= kMaxShBands.
// Uses the Cartesian recurrences (no trigonometry, stable at the poles).
void evalSh(int bands, const Eigen::Vector3d& dir, double* out);
Eigen::VectorXd evalSh(int bands, const Eigen::Vector3d& dir);

// Matrix Y with Y(s, i) = y_i(dirs[s]): one row per direction.
Eigen::MatrixXd shBasisMatrix(int bands, std::span<const Eigen::Vector3d> dirs);

}  // namespace btf::engine
