// evalSh against closed forms, an independent trigonometric reference and
// its own orthonormality. Convention of basis.h: no Condon–Shortley phase,
// index l(l+1)+m, y_{1,-1} ∝ y, y_{1,0} ∝ z, y_{1,1} ∝ x.
#include "engine/sh/basis.h"
#include "engine/sh/hemisphere.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace btf::engine {
namespace {

constexpr double kPi = std::numbers::pi;

// The 16 functions of bands 0..3 written out in Cartesian form (unit x, y, z).
std::array<double, 16> closedFormSh(const Eigen::Vector3d& d) {
  const double x = d.x(), y = d.y(), z = d.z();
  return {
      0.5 * std::sqrt(1.0 / kPi),                                 // (0, 0)
      std::sqrt(3.0 / (4.0 * kPi)) * y,                           // (1,-1)
      std::sqrt(3.0 / (4.0 * kPi)) * z,                           // (1, 0)
      std::sqrt(3.0 / (4.0 * kPi)) * x,                           // (1, 1)
      0.5 * std::sqrt(15.0 / kPi) * x * y,                        // (2,-2)
      0.5 * std::sqrt(15.0 / kPi) * y * z,                        // (2,-1)
      0.25 * std::sqrt(5.0 / kPi) * (3.0 * z * z - 1.0),          // (2, 0)
      0.5 * std::sqrt(15.0 / kPi) * x * z,                        // (2, 1)
      0.25 * std::sqrt(15.0 / kPi) * (x * x - y * y),             // (2, 2)
      0.25 * std::sqrt(35.0 / (2.0 * kPi)) * y * (3.0 * x * x - y * y),  // (3,-3)
      0.5 * std::sqrt(105.0 / kPi) * x * y * z,                   // (3,-2)
      0.25 * std::sqrt(21.0 / (2.0 * kPi)) * y * (5.0 * z * z - 1.0),    // (3,-1)
      0.25 * std::sqrt(7.0 / kPi) * (5.0 * z * z * z - 3.0 * z),  // (3, 0)
      0.25 * std::sqrt(21.0 / (2.0 * kPi)) * x * (5.0 * z * z - 1.0),    // (3, 1)
      0.25 * std::sqrt(105.0 / kPi) * z * (x * x - y * y),        // (3, 2)
      0.25 * std::sqrt(35.0 / (2.0 * kPi)) * x * (x * x - 3.0 * y * y),  // (3, 3)
  };
}

// Independent reference by trigonometry: std::assoc_legendre has no
// Condon–Shortley phase (C++17 [sf.cmath.assoc_legendre]), as basis.h wants.
double trigReferenceSh(int l, int m, double theta, double phi) {
  const int am = std::abs(m);
  const double ratio = std::exp(std::lgamma(l - am + 1.0) - std::lgamma(l + am + 1.0));
  const double k = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi) * ratio);
  const double p = std::assoc_legendre(static_cast<unsigned>(l), static_cast<unsigned>(am), std::cos(theta));
  if (m == 0) return k * p;
  const double trig = m > 0 ? std::cos(am * phi) : std::sin(am * phi);
  return std::numbers::sqrt2 * k * p * trig;
}

std::vector<Eigen::Vector3d> randomDirections(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> dirs;
  while (static_cast<int>(dirs.size()) < count) {
    const Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
    if (v.norm() > 1e-3) dirs.push_back(v.normalized());
  }
  return dirs;
}

TEST(ShBasis, IndexAndCount) {
  EXPECT_EQ(shCount(4), 16);
  EXPECT_EQ(shIndex(0, 0), 0);
  EXPECT_EQ(shIndex(1, -1), 1);
  EXPECT_EQ(shIndex(1, 1), 3);
  EXPECT_EQ(shIndex(3, 3), 15);
  EXPECT_EQ(shIndex(kMaxShBands - 1, kMaxShBands - 1), shCount(kMaxShBands) - 1);
}

TEST(ShBasis, MatchesClosedFormsForBandsZeroToThree) {
  std::vector<Eigen::Vector3d> dirs = randomDirections(200, 1);
  // Axes and octant diagonals, where sign mistakes show first.
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                   Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, -1),
                                   Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d(-1, 2, -3).normalized()}) {
    dirs.push_back(d);
  }
  for (const Eigen::Vector3d& d : dirs) {
    const Eigen::VectorXd y = evalSh(4, d);
    const std::array<double, 16> expected = closedFormSh(d);
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(y(i), expected[static_cast<std::size_t>(i)], 1e-12) << "i=" << i;
  }
}

TEST(ShBasis, LowerBandCountsArePrefixes) {
  for (const Eigen::Vector3d& d : randomDirections(20, 2)) {
    const Eigen::VectorXd full = evalSh(kMaxShBands, d);
    for (int bands = 1; bands < kMaxShBands; ++bands) {
      const Eigen::VectorXd part = evalSh(bands, d);
      EXPECT_EQ(part, full.head(shCount(bands))) << "bands=" << bands;
    }
  }
}

TEST(ShBasis, MatchesTrigonometricReferenceAtAllBands) {
  // Polar angles include 89.9° (grazing, the last ring before the horizon).
  // Not closer to the poles than 1°: there the reference, which gets sin θ as
  // √(1 − cos²θ) inside assoc_legendre, loses digits, not evalSh.
  for (double thetaDeg : {1.0, 30.0, 60.0, 89.9, 90.0, 120.0, 179.0}) {
    for (double phiDeg : {0.0, 17.0, 90.0, 200.0, 359.0}) {
      const double theta = thetaDeg * kPi / 180.0, phi = phiDeg * kPi / 180.0;
      const Eigen::VectorXd y = evalSh(kMaxShBands, directionFromAngles(theta, phi));
      for (int l = 0; l < kMaxShBands; ++l) {
        for (int m = -l; m <= l; ++m) {
          const double expected = trigReferenceSh(l, m, theta, phi);
          ASSERT_TRUE(std::isfinite(y(shIndex(l, m))));
          EXPECT_NEAR(y(shIndex(l, m)), expected, 1e-11 * std::max(1.0, std::abs(expected)))
              << "l=" << l << " m=" << m << " theta=" << thetaDeg << " phi=" << phiDeg;
        }
      }
    }
  }
}

TEST(ShBasis, PolesHaveOnlyZonalTerms) {
  for (double sign : {1.0, -1.0}) {
    const Eigen::VectorXd y = evalSh(kMaxShBands, Eigen::Vector3d(0, 0, sign));
    for (int l = 0; l < kMaxShBands; ++l) {
      const double zonal = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)) * std::pow(sign, l);
      for (int m = -l; m <= l; ++m) {
        const double value = y(shIndex(l, m));
        ASSERT_TRUE(std::isfinite(value));
        // Off-zonal terms carry sin^|m| θ = 0 exactly at the poles.
        EXPECT_NEAR(value, m == 0 ? zonal : 0.0, 1e-12) << "l=" << l << " m=" << m;
      }
    }
  }
}

TEST(ShBasis, ContinuousAtThePoles) {
  // Every y_{l,m} is a polynomial in (x, y, z) with coefficients below ~10 for
  // l < 16, so moving by δ = 1e-9 rad changes values by far less than 1e-6.
  for (double sign : {1.0, -1.0}) {
    const Eigen::VectorXd pole = evalSh(kMaxShBands, Eigen::Vector3d(0, 0, sign));
    for (double phiDeg : {0.0, 45.0, 123.0}) {
      const double theta = sign > 0 ? 1e-9 : kPi - 1e-9;
      const Eigen::VectorXd near = evalSh(kMaxShBands, directionFromAngles(theta, phiDeg * kPi / 180.0));
      ASSERT_TRUE(near.allFinite());
      EXPECT_LT((near - pole).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(ShBasis, ScaleOfTheDirectionDoesNotMatter) {
  for (const Eigen::Vector3d& d : randomDirections(50, 3)) {
    const Eigen::VectorXd unit = evalSh(kMaxShBands, d);
    for (double scale : {1e-6, 0.3, 7.0, 1e5}) {
      const Eigen::VectorXd scaled = evalSh(kMaxShBands, scale * d);
      EXPECT_LT((scaled - unit).cwiseAbs().maxCoeff(), 1e-13) << "scale=" << scale;
    }
  }
}

TEST(ShBasis, OrthonormalOnTheSphereForEveryBandCount) {
  for (int bands = 1; bands <= kMaxShBands; ++bands) {
    // Exact for products of two functions of bands < `bands` (hemisphere.h).
    const Eigen::MatrixXd gram = shGramMatrix(bands, sphereQuadratureForBands(bands));
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(shCount(bands), shCount(bands));
    EXPECT_LT((gram - identity).cwiseAbs().maxCoeff(), 1e-10) << "bands=" << bands;
  }
}

TEST(ShBasis, OrthonormalUnderAnIndependentDenseRule) {
  // Gauss–Legendre in θ (not z) with sin θ weights: a different rule whose
  // error for these smooth integrands is far below the tolerance.
  const int bands = kMaxShBands;
  const GaussLegendre thetaRule = gaussLegendre(48, 0.0, kPi);
  const int phiNodes = 40;
  DirectionalQuadrature dense;
  for (std::size_t i = 0; i < thetaRule.nodes.size(); ++i) {
    for (int j = 0; j < phiNodes; ++j) {
      const double phi = 2.0 * kPi * j / phiNodes;
      dense.directions.push_back(directionFromAngles(thetaRule.nodes[i], phi));
      dense.weights.push_back(thetaRule.weights[i] * std::sin(thetaRule.nodes[i]) * 2.0 * kPi / phiNodes);
    }
  }
  const Eigen::MatrixXd gram = shGramMatrix(bands, dense);
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(shCount(bands), shCount(bands))).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ShBasis, BasisMatrixRowsAreEvaluations) {
  const std::vector<Eigen::Vector3d> dirs = randomDirections(7, 4);
  const Eigen::MatrixXd y = shBasisMatrix(5, dirs);
  ASSERT_EQ(y.rows(), 7);
  ASSERT_EQ(y.cols(), 25);
  for (int s = 0; s < 7; ++s) EXPECT_EQ(Eigen::VectorXd(y.row(s).transpose()), evalSh(5, dirs[static_cast<std::size_t>(s)]));
}

TEST(ShBasis, RejectsBadInput) {
  double out[shCount(kMaxShBands)];
  EXPECT_THROW(evalSh(0, Eigen::Vector3d(0, 0, 1), out), Error);
  EXPECT_THROW(evalSh(kMaxShBands + 1, Eigen::Vector3d(0, 0, 1), out), Error);
  EXPECT_THROW(evalSh(4, Eigen::Vector3d(0, 0, 0), out), Error);
}

}  // namespace
}  // namespace btf::engine
