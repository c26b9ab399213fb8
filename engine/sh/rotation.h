#pragma once
// Rotation matrices for real spherical harmonics in the basis of basis.h
// (no Condon–Shortley phase, index l(l+1)+m, y_{1,-1} ∝ y, y_{1,0} ∝ z,
// y_{1,1} ∝ x).
//
// Semantics, the same for every function here: a rotation R (3×3, proper,
// acting on column vectors in the local frame of DESIGN.md) maps the SH
// coefficients c of a function f to the coefficients D·c of
//
//     g(s) = f(Rᵀ s),
//
// i.e. f rotated by R: the lobe that f has at direction a, g has at R·a.
// The matrix D is k×k (k = bands²), block diagonal with one orthogonal
// (2l+1)×(2l+1) block per band l, blocks at rows/columns l²..l²+2l.
// D(R1·R2) = D(R1)·D(R2), D(Rᵀ) = D(R)ᵀ.
//
// To express an environment given in world coordinates in a tile frame whose
// axes are the columns of F (world = F·local), use shRotation(bands, Fᵀ):
// env_local(s) = env_world(F s).
//
// Tile rotations by quarter turns about the normal (DESIGN.md, "Tiles and the
// canonical arrangement") use shRotationZQuarterTurns, whose entries are
// exactly 0 or ±1, so rotating a tile four times gives back the same bytes.
#include <Eigen/Core>

namespace btf::engine {

// Full SH rotation for a proper rotation matrix R (det +1), by the
// Ivanic–Ruedenberg recurrence. Preconditions: 1 <= bands <= kMaxShBands;
// ‖RᵀR − I‖_F <= 1e-6 and det R > 0, else btf::Error. Inputs that are
// orthonormal only to within that tolerance are replaced by the nearest
// rotation (polar decomposition), so the result is orthogonal to rounding.
Eigen::MatrixXd shRotation(int bands, const Eigen::Matrix3d& rotation);

// Exact rotation by angleRad (radians, counter-clockwise seen from +z, i.e.
// x towards y) about the z axis (the surface normal): cos/sin of mφ on each
// (m, −m) pair. Angles within a few ulps of a multiple of π/2 give exactly the
// matrix of shRotationZQuarterTurns. Precondition: 1 <= bands <= kMaxShBands.
Eigen::MatrixXd shRotationZ(int bands, double angleRad);

// Rotation by quarterTurns·90° about z (any integer, negative turns clockwise).
// Every entry is exactly 0, 1 or −1. Precondition: 1 <= bands <= kMaxShBands.
Eigen::MatrixXd shRotationZQuarterTurns(int bands, int quarterTurns);

// 3×3 rotation about z by angleRad (x towards y); the R that shRotationZ
// corresponds to.
Eigen::Matrix3d rotationZ(double angleRad);

// Applies an SH rotation D (from the functions above, k×k with k = bands²) in
// place to the k coefficients at `coeffs`, touching only its diagonal blocks:
// O(Σ(2l+1)²) = O(bands³) instead of O(bands⁴) for a dense product.
// Precondition: D is k×k; its off-diagonal blocks are ignored (they are zero).
void applyShRotation(const Eigen::MatrixXd& rotation, int bands, double* coeffs);

// Same for every column of `coeffs` (k × n): coeffs ← D·coeffs. A
// double-projected BTF texel C (k_l × k_v, f = y(l)ᵀ C y(v)) rotated in both
// light and view becomes D_l C D_vᵀ: apply D_l to the columns of C, then D_v
// to the columns of the transpose of the result.
void applyShRotation(const Eigen::MatrixXd& rotation, int bands, Eigen::Ref<Eigen::MatrixXd> coeffs);

}  // namespace btf::engine
