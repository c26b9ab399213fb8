// SH rotation matrices.
//
// The full rotation follows
//   J. Ivanic, K. Ruedenberg, "Rotation Matrices for Real Spherical Harmonics.
//   Direct Determination by Recursion", J. Phys. Chem. 100(15):6342–6347, 1996,
// with the corrections of
//   J. Ivanic, K. Ruedenberg, "Additions and Corrections", J. Phys. Chem. A
//   102(45):9099–9100, 1998
// (the corrected recurrence tables). In the V term for m < 0 the second
// product carries √(1 + δ_{m,−1}); reading it as √(1 − δ_{m,−1}) breaks the
// group property, which rotation_test checks (D(R1·R2) = D(R1)·D(R2)). The
// recurrence is written for real SH without the Condon–Shortley phase, ordered
// (y, z, x) in band 1, which is exactly the basis of basis.h, so band 1 is the
// 3×3 rotation with its rows and columns permuted and no sign changes. Each
// band l is built from band l−1 and band 1 only (O(l²) per band, O(bands³) in
// all), and it stays orthogonal to rounding up to bands = 16 (tested at 1e-12).
//
// The z rotations are written directly: a rotation about z by φ shifts the
// azimuth, so each pair (cos mφ', sin mφ') of band l turns by mφ.
#include "engine/sh/rotation.h"

#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <utility>

namespace btf::engine {
namespace {

// A (2l+1)×(2l+1) block addressed by (m, m') in [−l, l]².
class BandBlock {
public:
  explicit BandBlock(int l) : l_(l), values_(Eigen::MatrixXd::Zero(2 * l + 1, 2 * l + 1)) {}
  double operator()(int m, int n) const { return values_(m + l_, n + l_); }
  double& operator()(int m, int n) { return values_(m + l_, n + l_); }
  const Eigen::MatrixXd& values() const { return values_; }

private:
  int l_;
  Eigen::MatrixXd values_;
};

// Kronecker delta as a double, for the recurrence coefficients.
double delta(int a, int b) { return a == b ? 1.0 : 0.0; }

// The P function of Ivanic–Ruedenberg (Table 2): couples band l−1 (prev) with
// band 1 (r1) to reach column b of band l. i ∈ {−1, 0, 1}, |a| <= l−1.
double termP(int i, int a, int b, int l, const BandBlock& r1, const BandBlock& prev) {
  if (b == l) return r1(i, 1) * prev(a, l - 1) - r1(i, -1) * prev(a, -l + 1);
  if (b == -l) return r1(i, 1) * prev(a, -l + 1) + r1(i, -1) * prev(a, l - 1);
  return r1(i, 0) * prev(a, b);
}

double termU(int m, int n, int l, const BandBlock& r1, const BandBlock& prev) {
  return termP(0, m, n, l, r1, prev);
}

double termV(int m, int n, int l, const BandBlock& r1, const BandBlock& prev) {
  if (m == 0) return termP(1, 1, n, l, r1, prev) + termP(-1, -1, n, l, r1, prev);
  if (m > 0) {
    return termP(1, m - 1, n, l, r1, prev) * std::sqrt(1.0 + delta(m, 1)) -
           termP(-1, -m + 1, n, l, r1, prev) * (1.0 - delta(m, 1));
  }
  // m < 0: √(1 + δ_{m,−1}) on the second product (see the file header).
  return termP(1, m + 1, n, l, r1, prev) * (1.0 - delta(m, -1)) +
         termP(-1, -m - 1, n, l, r1, prev) * std::sqrt(1.0 + delta(m, -1));
}

double termW(int m, int n, int l, const BandBlock& r1, const BandBlock& prev) {
  // Only called for 0 < |m| < l−1, where the coefficient w is non-zero.
  if (m > 0) return termP(1, m + 1, n, l, r1, prev) + termP(-1, -m - 1, n, l, r1, prev);
  return termP(1, m - 1, n, l, r1, prev) - termP(-1, -m + 1, n, l, r1, prev);
}

// Band l from band l−1 and band 1: R^l_{mm'} = u U + v V + w W (Table 1).
BandBlock nextBand(int l, const BandBlock& r1, const BandBlock& prev) {
  BandBlock out(l);
  for (int m = -l; m <= l; ++m) {
    const int am = std::abs(m);
    for (int n = -l; n <= l; ++n) {
      const double denominator =
          std::abs(n) == l ? (2.0 * l) * (2.0 * l - 1.0) : static_cast<double>((l + n) * (l - n));
      const double u = std::sqrt(static_cast<double>((l + m) * (l - m)) / denominator);
      const double v = 0.5 * std::sqrt((1.0 + delta(m, 0)) * (l + am - 1.0) * (l + am) / denominator) *
                       (1.0 - 2.0 * delta(m, 0));
      const double w =
          -0.5 * std::sqrt((l - am - 1.0) * (l - am) / denominator) * (1.0 - delta(m, 0));
      double value = 0.0;
      // The zero coefficients guard P terms that would read outside band l−1.
      if (u != 0.0) value += u * termU(m, n, l, r1, prev);
      if (v != 0.0) value += v * termV(m, n, l, r1, prev);
      if (w != 0.0) value += w * termW(m, n, l, r1, prev);
      out(m, n) = value;
    }
  }
  return out;
}

void checkBands(int bands) {
  if (bands < 1 || bands > kMaxShBands) {
    fail("SH rotation: bands = {} is outside 1..{}", bands, kMaxShBands);
  }
}

// The input if it is orthonormal to rounding; otherwise (within the accepted
// tolerance) the nearest rotation U·Vᵀ, so errors in the 3×3 input are not
// amplified band by band into a non-orthogonal SH matrix.
Eigen::Matrix3d validatedRotation(const Eigen::Matrix3d& rotation) {
  constexpr double kAcceptTolerance = 1e-6;
  constexpr double kExactTolerance = 1e-14;
  if (!rotation.allFinite()) fail("SH rotation: the 3x3 rotation has non-finite entries");
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm();
  if (error > kAcceptTolerance) {
    fail("SH rotation: the 3x3 matrix is not orthonormal (|R^T R - I| = {:.3g} > {:g}); pass a rotation",
         error, kAcceptTolerance);
  }
  if (rotation.determinant() <= 0.0) {
    fail("SH rotation: the 3x3 matrix has determinant {:.6g}; only proper rotations (det +1) are "
         "supported, reflections do not map the SH bands onto themselves without a parity sign",
         rotation.determinant());
  }
  if (error <= kExactTolerance) return rotation;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// cos(mθ), sin(mθ) for θ = quarterTurns·π/2, exactly.
void quarterTurnCosSin(long long mTimesTurns, double& c, double& s) {
  switch (((mTimesTurns % 4) + 4) % 4) {
    case 0: c = 1.0; s = 0.0; break;
    case 1: c = 0.0; s = 1.0; break;
    case 2: c = -1.0; s = 0.0; break;
    default: c = 0.0; s = -1.0; break;
  }
}

// Fills the (m, −m) pairs of a z rotation; cosSin(m, c, s) gives cos(mφ), sin(mφ).
template <typename CosSin>
Eigen::MatrixXd zRotation(int bands, CosSin cosSin) {
  const int k = shCount(bands);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(k, k);
  for (int l = 0; l < bands; ++l) {
    out(shIndex(l, 0), shIndex(l, 0)) = 1.0;
    for (int m = 1; m <= l; ++m) {
      double c = 0.0, s = 0.0;
      cosSin(m, c, s);
      const int ic = shIndex(l, m), is = shIndex(l, -m);
      // f = a cos mφ + b sin mφ; f(φ − α) = (a c − b s) cos mφ + (a s + b c) sin mφ.
      out(ic, ic) = c;
      out(ic, is) = -s;
      out(is, ic) = s;
      out(is, is) = c;
    }
  }
  return out;
}

}  // namespace

Eigen::Matrix3d rotationZ(double angleRad) {
  const double c = std::cos(angleRad), s = std::sin(angleRad);
  Eigen::Matrix3d r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

Eigen::MatrixXd shRotation(int bands, const Eigen::Matrix3d& rotation) {
  checkBands(bands);
  const Eigen::Matrix3d r = validatedRotation(rotation);
  const int k = shCount(bands);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(k, k);
  out(0, 0) = 1.0;
  if (bands == 1) return out;

  // Band 1 in the (y, z, x) order of m = −1, 0, 1. With y_1(s) = c·P s,
  // y_1(Rᵀ s) = (P R Pᵀ)ᵀ y_1(s), so g = f∘Rᵀ has coefficients (P R Pᵀ)·c.
  constexpr int kAxisOfM[3] = {1, 2, 0};
  BandBlock r1(1);
  for (int m = -1; m <= 1; ++m) {
    for (int n = -1; n <= 1; ++n) r1(m, n) = r(kAxisOfM[m + 1], kAxisOfM[n + 1]);
  }
  out.block(1, 1, 3, 3) = r1.values();

  BandBlock prev = r1;
  for (int l = 2; l < bands; ++l) {
    BandBlock current = nextBand(l, r1, prev);
    out.block(l * l, l * l, 2 * l + 1, 2 * l + 1) = current.values();
    prev = std::move(current);
  }
  return out;
}

Eigen::MatrixXd shRotationZQuarterTurns(int bands, int quarterTurns) {
  checkBands(bands);
  return zRotation(bands, [quarterTurns](int m, double& c, double& s) {
    quarterTurnCosSin(static_cast<long long>(m) * quarterTurns, c, s);
  });
}

Eigen::MatrixXd shRotationZ(int bands, double angleRad) {
  checkBands(bands);
  if (!std::isfinite(angleRad)) fail("SH z rotation: the angle {} is not finite", angleRad);
  // A multiple of π/2 given in radians is never exact in binary; snapping the
  // last few ulps lets tile code pass k·π/2 and still get exact 0/±1 entries.
  const double turns = angleRad / (0.5 * std::numbers::pi);
  const double nearest = std::round(turns);
  const double snap = 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(turns));
  if (std::abs(turns - nearest) <= snap && std::abs(nearest) < 1e9) {
    return shRotationZQuarterTurns(bands, static_cast<int>(std::fmod(nearest, 4.0)));
  }
  return zRotation(bands, [angleRad](int m, double& c, double& s) {
    c = std::cos(m * angleRad);
    s = std::sin(m * angleRad);
  });
}

void applyShRotation(const Eigen::MatrixXd& rotation, int bands, double* coeffs) {
  checkBands(bands);
  const int k = shCount(bands);
  BTF_CHECK(rotation.rows() == k && rotation.cols() == k);
  // Band 0 is the identity for every rotation.
  for (int l = 1; l < bands; ++l) {
    const int size = 2 * l + 1;
    Eigen::Map<Eigen::VectorXd> band(coeffs + l * l, size);
    const Eigen::VectorXd rotated = rotation.block(l * l, l * l, size, size) * band;
    band = rotated;
  }
}

void applyShRotation(const Eigen::MatrixXd& rotation, int bands, Eigen::Ref<Eigen::MatrixXd> coeffs) {
  checkBands(bands);
  const int k = shCount(bands);
  BTF_CHECK(rotation.rows() == k && rotation.cols() == k);
  BTF_CHECK(coeffs.rows() == k);
  for (int l = 1; l < bands; ++l) {
    const int size = 2 * l + 1;
    auto rows = coeffs.middleRows(l * l, size);
    const Eigen::MatrixXd rotated = rotation.block(l * l, l * l, size, size) * rows;
    rows = rotated;
  }
}

}  // namespace btf::engine
