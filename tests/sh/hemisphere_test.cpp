// Hemisphere quadratures and the hemispherical autocorrelation A: exactness,
// structure (symmetry, parity, complement) and an independent dense rule.
#include "engine/sh/hemisphere.h"

#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

constexpr double kPi = std::numbers::pi;

// (l, m) of a flat SH index.
void bandAndOrder(int index, int& l, int& m) {
  l = static_cast<int>(std::sqrt(static_cast<double>(index)));
  m = index - l * (l + 1);
}

// Sign of y_i under z → −z: y_{l,m}(x, y, −z) = (−1)^{l+m} y_{l,m}(x, y, z).
int zParity(int index) {
  int l = 0, m = 0;
  bandAndOrder(index, l, m);
  return (l + m) % 2 == 0 ? 1 : -1;
}

DirectionalQuadrature mirroredInZ(DirectionalQuadrature rule) {
  for (Eigen::Vector3d& d : rule.directions) d.z() = -d.z();
  return rule;
}

// A rule unrelated to the one under test: Gauss–Legendre in θ on [0, π/2]
// with the sin θ Jacobian, and unshifted azimuths. Integrands are smooth
// trigonometric polynomials of θ, so its error decays geometrically.
DirectionalQuadrature denseThetaRule(int thetaNodes, int phiNodes) {
  const GaussLegendre theta = gaussLegendre(thetaNodes, 0.0, 0.5 * kPi);
  DirectionalQuadrature out;
  for (std::size_t i = 0; i < theta.nodes.size(); ++i) {
    for (int j = 0; j < phiNodes; ++j) {
      out.directions.push_back(directionFromAngles(theta.nodes[i], 2.0 * kPi * j / phiNodes));
      out.weights.push_back(theta.weights[i] * std::sin(theta.nodes[i]) * 2.0 * kPi / phiNodes);
    }
  }
  return out;
}

TEST(GaussLegendre, ExactForPolynomialsUpToDegreeTwoNMinusOne) {
  for (int n : {1, 2, 3, 8, 17, 40}) {
    const GaussLegendre rule = gaussLegendre(n, 0.0, 1.0);
    ASSERT_EQ(rule.nodes.size(), static_cast<std::size_t>(n));
    for (std::size_t i = 0; i + 1 < rule.nodes.size(); ++i) EXPECT_LT(rule.nodes[i], rule.nodes[i + 1]);
    EXPECT_GT(rule.nodes.front(), 0.0);
    EXPECT_LT(rule.nodes.back(), 1.0);
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double sum = 0.0;
      for (std::size_t i = 0; i < rule.nodes.size(); ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], degree);
      EXPECT_NEAR(sum, 1.0 / (degree + 1.0), 1e-14) << "n=" << n << " degree=" << degree;
    }
  }
}

TEST(GaussLegendre, SymmetricOnASymmetricInterval) {
  const GaussLegendre rule = gaussLegendre(9, -1.0, 1.0);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_NEAR(rule.nodes[i], -rule.nodes[8 - i], 1e-15);
    EXPECT_NEAR(rule.weights[i], rule.weights[8 - i], 1e-15);
  }
  EXPECT_EQ(rule.nodes[4], 0.0);
  EXPECT_THROW(gaussLegendre(0, 0.0, 1.0), Error);
  EXPECT_THROW(gaussLegendre(3, 1.0, 1.0), Error);
}

TEST(HemisphereQuadrature, CoversTheUpperHemisphereWithItsSolidAngle) {
  const HemisphereQuadrature rule = hemisphereQuadrature(7, 13);
  ASSERT_EQ(rule.size(), 7 * 13);
  EXPECT_NEAR(rule.totalWeight(), 2.0 * kPi, 1e-13);
  for (int s = 0; s < rule.size(); ++s) {
    const Eigen::Vector3d& d = rule.directions[static_cast<std::size_t>(s)];
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    EXPECT_GT(d.z(), 0.0);
    EXPECT_GT(rule.weights[static_cast<std::size_t>(s)], 0.0);
  }
  EXPECT_NEAR(sphereQuadrature(5, 11).totalWeight(), 4.0 * kPi, 1e-13);
  EXPECT_THROW(hemisphereQuadrature(0, 3), Error);
  EXPECT_THROW(sphereQuadrature(3, 0), Error);
}

TEST(HemisphereQuadrature, IntegratesCosinePowersExactly) {
  // ∫_H cos^n θ dω = 2π/(n+1): the irradiance-style integrals energy
  // estimates need.
  const HemisphereQuadrature rule = hemisphereQuadratureForBands(8);
  for (int n = 0; n <= 15; ++n) {
    double sum = 0.0;
    for (int s = 0; s < rule.size(); ++s) {
      sum += rule.weights[static_cast<std::size_t>(s)] * std::pow(rule.directions[static_cast<std::size_t>(s)].z(), n);
    }
    EXPECT_NEAR(sum, 2.0 * kPi / (n + 1.0), 1e-13) << "n=" << n;
  }
}

TEST(HemisphericalAutocorrelation, ClosedFormEntries) {
  const Eigen::MatrixXd a = hemisphericalAutocorrelation(3);
  ASSERT_EQ(a.rows(), 9);
  EXPECT_NEAR(a(0, 0), 0.5, 1e-15);
  // ∫_H (1/(2√π))·√(3/(4π)) z dω = √3/4.
  EXPECT_NEAR(a(0, shIndex(1, 0)), std::sqrt(3.0) / 4.0, 1e-15);
  // ∫_H √(3/(4π)) z · ¼√(5/π)(3z²−1) dω = √15/16.
  EXPECT_NEAR(a(shIndex(1, 0), shIndex(2, 0)), std::sqrt(15.0) / 16.0, 1e-15);
  // ∫_H √(3/(4π)) x · ½√(15/π) xz dω = (3√5/(4π)) · ∫_H x²z dω, and
  // ∫_H x²z dω = π · ∫_0^1 (1 − z²) z dz = π/4, so 3√5/16 (same for y, yz).
  EXPECT_NEAR(a(shIndex(1, 1), shIndex(2, 1)), 3.0 * std::sqrt(5.0) / 16.0, 1e-15);
  EXPECT_NEAR(a(shIndex(1, -1), shIndex(2, -1)), 3.0 * std::sqrt(5.0) / 16.0, 1e-15);
}

TEST(HemisphericalAutocorrelation, SymmetricPositiveSemidefiniteTraceHalfK) {
  for (int bands : {1, 2, 4, 8, kMaxShBands}) {
    const int k = shCount(bands);
    const Eigen::MatrixXd a = hemisphericalAutocorrelation(bands);
    ASSERT_EQ(a.rows(), k);
    ASSERT_EQ(a.cols(), k);
    EXPECT_EQ(a, a.transpose());
    EXPECT_NEAR(a.trace(), 0.5 * k, 1e-12) << "bands=" << bands;
    // A and I − A are both Gram matrices (upper and lower hemisphere), so
    // the spectrum lies in [0, 1].
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    EXPECT_GT(eigenvalues.minCoeff(), -1e-12) << "bands=" << bands;
    EXPECT_LT(eigenvalues.maxCoeff(), 1.0 + 1e-12) << "bands=" << bands;
  }
}

TEST(HemisphericalAutocorrelation, UpperPlusLowerIsIdentity) {
  for (int bands : {3, kMaxShBands}) {
    const int k = shCount(bands);
    const Eigen::MatrixXd upper = hemisphericalAutocorrelation(bands);
    const Eigen::MatrixXd lower = shGramMatrix(bands, mirroredInZ(hemisphereQuadratureForBands(bands)));
    EXPECT_LT((upper + lower - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-12) << "bands=" << bands;
  }
}

TEST(HemisphericalAutocorrelation, ParityRule) {
  const int bands = kMaxShBands;
  const Eigen::MatrixXd a = hemisphericalAutocorrelation(bands);
  for (int i = 0; i < shCount(bands); ++i) {
    for (int j = 0; j < shCount(bands); ++j) {
      int li = 0, mi = 0, lj = 0, mj = 0;
      bandAndOrder(i, li, mi);
      bandAndOrder(j, lj, mj);
      if (zParity(i) * zParity(j) == 1) {
        // Even under z → −z: half of the sphere integral δ_ij.
        EXPECT_NEAR(a(i, j), i == j ? 0.5 : 0.0, 1e-13) << "i=" << i << " j=" << j;
      } else if (mi != mj) {
        // Odd, but the azimuthal factors are orthogonal on [0, 2π).
        EXPECT_NEAR(a(i, j), 0.0, 1e-13) << "i=" << i << " j=" << j;
      }
    }
  }
  // The odd entries carry the hemisphere's information: they must not vanish.
  EXPECT_GT(std::abs(a(shIndex(0, 0), shIndex(1, 0))), 0.4);
}

TEST(HemisphericalAutocorrelation, MatchesAnIndependentDenseRule) {
  for (int bands : {4, kMaxShBands}) {
    const Eigen::MatrixXd exact = hemisphericalAutocorrelation(bands);
    const Eigen::MatrixXd dense = shGramMatrix(bands, denseThetaRule(64, 64));
    EXPECT_LT((exact - dense).cwiseAbs().maxCoeff(), 1e-9) << "bands=" << bands;
  }
}

TEST(HemisphericalAutocorrelation, MoreNodesChangeNothing) {
  // The rule is already exact: refining it changes only rounding.
  const int bands = 10;
  const Eigen::MatrixXd a = hemisphericalAutocorrelation(bands);
  const Eigen::MatrixXd refined = shGramMatrix(bands, hemisphereQuadrature(2 * bands + 3, 4 * bands + 1));
  EXPECT_LT((a - refined).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(HemisphericalAutocorrelation, RejectsBadBands) {
  EXPECT_THROW(hemisphericalAutocorrelation(0), Error);
  EXPECT_THROW(hemisphericalAutocorrelation(kMaxShBands + 1), Error);
}

}  // namespace
}  // namespace btf::engine
