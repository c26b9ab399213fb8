// SH rotations: group properties, agreement of the three constructions, and
// the semantics g(s) = f(Rᵀ s) checked both pointwise and by re-projection.
#include "engine/sh/rotation.h"

#include "engine/sh/basis.h"
#include "engine/sh/hemisphere.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace btf::engine {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kBands = kMaxShBands;  // the hardest case for the recurrence

Eigen::Matrix3d axisAngle(const Eigen::Vector3d& axis, double angleRad) {
  return Eigen::AngleAxisd(angleRad, axis.normalized()).toRotationMatrix();
}

// Uniformly distributed rotations from normalised Gaussian quaternions.
std::vector<Eigen::Matrix3d> randomRotations(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < count; ++i) {
    Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    out.push_back(q.normalized().toRotationMatrix());
  }
  return out;
}

std::vector<Eigen::Vector3d> randomDirections(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) out.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
  return out;
}

Eigen::VectorXd randomCoefficients(int bands, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd c(shCount(bands));
  for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = uniform(rng);
  return c;
}

double maxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// The rotations the orthogonality test covers: special cases first.
std::vector<Eigen::Matrix3d> testRotations() {
  std::vector<Eigen::Matrix3d> out = {
      Eigen::Matrix3d::Identity(),
      axisAngle({1, 0, 0}, kPi),
      axisAngle({0, 1, 0}, kPi),
      axisAngle({0, 0, 1}, kPi),
      axisAngle({1, 1, 1}, kPi),
      axisAngle({1, -2, 0.5}, 1e-9),
      axisAngle({0, 0, 1}, 1e-9),
      axisAngle({1, 0, 0}, -1e-9),
  };
  for (const Eigen::Matrix3d& r : randomRotations(50, 11)) out.push_back(r);
  return out;
}

TEST(ShRotation, OrthogonalAndBlockDiagonalAtTheHighestBand) {
  const int k = shCount(kBands);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(k, k);
  int index = 0;
  for (const Eigen::Matrix3d& r : testRotations()) {
    const Eigen::MatrixXd d = shRotation(kBands, r);
    ASSERT_EQ(d.rows(), k);
    ASSERT_EQ(d.cols(), k);
    ASSERT_TRUE(d.allFinite());
    EXPECT_LT(maxAbs(d.transpose() * d - identity), 1e-12) << "rotation #" << index;
    EXPECT_LT(maxAbs(d * d.transpose() - identity), 1e-12) << "rotation #" << index;
    // Rotations never mix bands: everything off the diagonal blocks is 0.
    for (int l = 0; l < kBands; ++l) {
      const int begin = l * l, size = 2 * l + 1;
      EXPECT_EQ(d.block(begin, 0, size, begin).cwiseAbs().sum(), 0.0);
      EXPECT_EQ(d.block(begin, begin + size, size, k - begin - size).cwiseAbs().sum(), 0.0);
    }
    ++index;
  }
}

TEST(ShRotation, IdentityAndTinyAnglesAreNearlyIdentity) {
  const int k = shCount(kBands);
  EXPECT_LT(maxAbs(shRotation(kBands, Eigen::Matrix3d::Identity()) - Eigen::MatrixXd::Identity(k, k)), 1e-14);
  // First order in the angle: entries move by at most ~l·angle.
  const Eigen::MatrixXd tiny = shRotation(kBands, axisAngle({0.3, -1, 2}, 1e-9));
  EXPECT_LT(maxAbs(tiny - Eigen::MatrixXd::Identity(k, k)), 1e-9 * kBands);
}

TEST(ShRotation, BandOneIsTheRotationInYzxOrder) {
  for (const Eigen::Matrix3d& r : randomRotations(5, 12)) {
    const Eigen::MatrixXd d = shRotation(2, r);
    const int axis[3] = {1, 2, 0};  // m = −1, 0, 1 ↔ y, z, x
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_EQ(d(1 + i, 1 + j), r(axis[i], axis[j]));
    }
  }
}

TEST(ShRotation, QuarterTurnAboutZMovesTheXLobeToY) {
  // f = y_{1,1} ∝ x has its lobe at +x; turned by +90° about z it must point
  // at +y, i.e. become y_{1,−1}, in all three constructions.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4);
  c(shIndex(1, 1)) = 1.0;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(4);
  expected(shIndex(1, -1)) = 1.0;
  EXPECT_LT(maxAbs(shRotation(2, rotationZ(kPi / 2)) * c - expected), 1e-15);
  EXPECT_EQ(shRotationZ(2, kPi / 2) * c, expected);
  EXPECT_EQ(shRotationZQuarterTurns(2, 1) * c, expected);
}

TEST(ShRotation, RotationAboutZMatchesTheExactZRotation) {
  for (double angle : {0.0, 1e-9, 0.1, 1.0, kPi / 3, 2.5, -2.0, 7.0, -13.4}) {
    const Eigen::MatrixXd general = shRotation(kBands, rotationZ(angle));
    const Eigen::MatrixXd exact = shRotationZ(kBands, angle);
    EXPECT_LT(maxAbs(general - exact), 1e-12) << "angle=" << angle;
  }
}

TEST(ShRotation, QuarterTurnsAreExact) {
  const int k = shCount(kBands);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(k, k);
  for (int q = -5; q <= 9; ++q) {
    const Eigen::MatrixXd d = shRotationZQuarterTurns(kBands, q);
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      const double v = d.data()[i];
      ASSERT_TRUE(v == 0.0 || v == 1.0 || v == -1.0) << "q=" << q << " entry " << i << " = " << v;
    }
    // Group structure holds bit for bit: integer arithmetic in disguise.
    EXPECT_EQ(d * shRotationZQuarterTurns(kBands, 4 - (q % 4)), identity) << "q=" << q;
    EXPECT_EQ(d, shRotationZQuarterTurns(kBands, q + 4));
    EXPECT_EQ(d.transpose(), shRotationZQuarterTurns(kBands, -q));
    // A quarter-turn multiple passed in radians snaps to the same matrix.
    EXPECT_EQ(shRotationZ(kBands, q * (kPi / 2)), d) << "q=" << q;
    // And the general recurrence agrees to rounding.
    EXPECT_LT(maxAbs(shRotation(kBands, rotationZ(q * (kPi / 2))) - d), 1e-12) << "q=" << q;
  }
  EXPECT_EQ(shRotationZQuarterTurns(kBands, 0), identity);
  const Eigen::MatrixXd turn = shRotationZQuarterTurns(kBands, 1);
  EXPECT_EQ(turn * turn * turn * turn, identity);
}

TEST(ShRotation, CompositionIsMatrixProduct) {
  const std::vector<Eigen::Matrix3d> rotations = randomRotations(20, 13);
  for (std::size_t i = 0; i + 1 < rotations.size(); i += 2) {
    const Eigen::Matrix3d& r1 = rotations[i];
    const Eigen::Matrix3d& r2 = rotations[i + 1];
    const Eigen::MatrixXd lhs = shRotation(kBands, r1 * r2);
    const Eigen::MatrixXd rhs = shRotation(kBands, r1) * shRotation(kBands, r2);
    EXPECT_LT(maxAbs(lhs - rhs), 1e-12) << "pair " << i / 2;
    EXPECT_LT(maxAbs(shRotation(kBands, r1.transpose()) - shRotation(kBands, r1).transpose()), 1e-12);
  }
}

TEST(ShRotation, RotatedFunctionMatchesPointwise) {
  // g(s) = f(Rᵀ s) for the coefficients D(R)·c, at random directions.
  const Eigen::VectorXd c = randomCoefficients(kBands, 14);
  const std::vector<Eigen::Vector3d> dirs = randomDirections(100, 15);
  for (const Eigen::Matrix3d& r : randomRotations(10, 16)) {
    const Eigen::VectorXd rotated = shRotation(kBands, r) * c;
    for (const Eigen::Vector3d& s : dirs) {
      const double g = evalSh(kBands, s).dot(rotated);
      const double fAtPreimage = evalSh(kBands, r.transpose() * s).dot(c);
      EXPECT_NEAR(g, fAtPreimage, 1e-11);
    }
  }
}

TEST(ShRotation, RotatingThenProjectingEqualsProjectingThenRotating) {
  for (int bands : {2, 5, 8, kBands}) {
    const Eigen::VectorXd c = randomCoefficients(bands, 17 + static_cast<unsigned>(bands));
    // f·y_i has bands < 2·bands − 1, so this rule integrates it exactly.
    const SphereQuadrature rule = sphereQuadratureForBands(bands);
    const Eigen::MatrixXd y = shBasisMatrix(bands, rule.directions);
    for (const Eigen::Matrix3d& r : randomRotations(5, 18)) {
      Eigen::VectorXd projected = Eigen::VectorXd::Zero(shCount(bands));
      for (int s = 0; s < rule.size(); ++s) {
        const auto index = static_cast<std::size_t>(s);
        const double g = evalSh(bands, r.transpose() * rule.directions[index]).dot(c);
        projected += rule.weights[index] * g * y.row(s).transpose();
      }
      EXPECT_LT(maxAbs(projected - shRotation(bands, r) * c), 1e-10) << "bands=" << bands;
    }
  }
}

TEST(ShRotation, ZRotationMatchesPointwise) {
  const Eigen::VectorXd c = randomCoefficients(kBands, 19);
  for (double angle : {0.3, -1.7, kPi / 2, kPi}) {
    const Eigen::VectorXd rotated = shRotationZ(kBands, angle) * c;
    const Eigen::Matrix3d r = rotationZ(angle);
    for (const Eigen::Vector3d& s : randomDirections(30, 20)) {
      EXPECT_NEAR(evalSh(kBands, s).dot(rotated), evalSh(kBands, r.transpose() * s).dot(c), 1e-11);
    }
  }
}

TEST(ShRotation, ApplyInPlaceMatchesTheDenseProduct) {
  const Eigen::MatrixXd d = shRotation(kBands, randomRotations(1, 21)[0]);
  Eigen::VectorXd c = randomCoefficients(kBands, 22);
  const Eigen::VectorXd expected = d * c;
  applyShRotation(d, kBands, c.data());
  EXPECT_LT(maxAbs(c - expected), 1e-13);

  Eigen::MatrixXd columns(shCount(kBands), 3);
  for (int j = 0; j < 3; ++j) columns.col(j) = randomCoefficients(kBands, 23 + static_cast<unsigned>(j));
  const Eigen::MatrixXd expectedColumns = d * columns;
  applyShRotation(d, kBands, columns);
  EXPECT_LT(maxAbs(columns - expectedColumns), 1e-13);
}

TEST(ShRotation, NearlyOrthonormalInputIsCleanedUp) {
  // Within tolerance but not orthonormal: the result must still be orthogonal.
  Eigen::Matrix3d r = randomRotations(1, 24)[0];
  r(0, 1) += 3e-7;
  const Eigen::MatrixXd d = shRotation(kBands, r);
  const int k = shCount(kBands);
  EXPECT_LT(maxAbs(d.transpose() * d - Eigen::MatrixXd::Identity(k, k)), 1e-12);
}

TEST(ShRotation, RejectsBadInput) {
  Eigen::Matrix3d scaled = 1.01 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(shRotation(4, scaled), Error);
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(2, 2) = -1.0;
  EXPECT_THROW(shRotation(4, mirror), Error);
  Eigen::Matrix3d notFinite = Eigen::Matrix3d::Identity();
  notFinite(0, 0) = std::nan("");
  EXPECT_THROW(shRotation(4, notFinite), Error);
  EXPECT_THROW(shRotation(0, Eigen::Matrix3d::Identity()), Error);
  EXPECT_THROW(shRotation(kMaxShBands + 1, Eigen::Matrix3d::Identity()), Error);
  EXPECT_THROW(shRotationZ(kMaxShBands + 1, 0.0), Error);
  EXPECT_THROW(shRotationZ(4, std::nan("")), Error);
  EXPECT_THROW(shRotationZQuarterTurns(0, 1), Error);
}

}  // namespace
}  // namespace btf::engine
