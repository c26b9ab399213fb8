// Hard cases of the SH fit (issue "Foundation"): CLS stays bounded where least
// squares blows up, degenerate inputs stay finite, and λ is the smallest that
// satisfies ‖c‖² <= E.
#include "engine/sh/basis.h"
#include "engine/sh/fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace btf::engine {
namespace {

// n points of a Fibonacci spiral on the cap θ <= maxThetaDeg (evenly spread).
std::vector<Eigen::Vector3d> fibonacciCap(int n, double maxThetaDeg) {
  std::vector<Eigen::Vector3d> dirs;
  const double zMin = std::cos(maxThetaDeg * std::numbers::pi / 180);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (1 - zMin) * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

// Solid angles of an evenly spread cap sampling.
std::vector<double> capWeights(int n, double maxThetaDeg) {
  const double area = 2 * std::numbers::pi * (1 - std::cos(maxThetaDeg * std::numbers::pi / 180));
  return std::vector<double>(static_cast<std::size_t>(n), area / n);
}

// A glossy lobe plus a diffuse term: not band-limited, like a real ABRDF slice.
double lobe(const Eigen::Vector3d& s) {
  const Eigen::Vector3d h = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  return 0.2 * s.z() + std::pow(std::max(0.0, s.dot(h)), 30.0);
}

struct Fit {
  Eigen::VectorXd c;
  double energy = 0;
};

Fit fitOne(const ShFitter<double>& fitter, const std::vector<Eigen::Vector3d>& dirs,
           const std::vector<double>& weights, double scale = 1) {
  Eigen::VectorXd f(static_cast<Eigen::Index>(dirs.size()));
  Fit out;
  for (std::size_t s = 0; s < dirs.size(); ++s) {
    f(static_cast<Eigen::Index>(s)) = scale * lobe(dirs[s]);
    out.energy += weights[s] * f(static_cast<Eigen::Index>(s)) * f(static_cast<Eigen::Index>(s));
  }
  out.c.resize(fitter.coefficients());
  fitter.fit(f.data(), 1, out.c.data());
  return out;
}

TEST(ShFit, ClsBoundedWhereLeastSquaresBlowsUpOnTheHemisphere) {
  const auto dirs = fibonacciCap(81, 90);
  const auto weights = capWeights(81, 90);
  double lsNorm8 = 0, clsNorm8 = 0;
  for (int bands = 5; bands <= 8; ++bands) {
    const ShFitter<double> cls(bands, dirs, weights, FitMode::Cls);
    const ShFitter<double> ls(bands, dirs, weights, FitMode::LeastSquares);
    const Fit a = fitOne(cls, dirs, weights);
    const Fit b = fitOne(ls, dirs, weights);
    EXPECT_LE(a.c.squaredNorm(), a.energy * (1 + 1e-6)) << bands << " bands";
    // Reconstruction anywhere on the sphere stays finite and bounded.
    for (const auto& s : fibonacciCap(500, 180)) {
      const double value = evalSh(bands, s).dot(a.c);
      ASSERT_TRUE(std::isfinite(value));
      EXPECT_LT(std::abs(value), 10.0);
    }
    if (bands == 8) {
      lsNorm8 = b.c.squaredNorm() / b.energy;
      clsNorm8 = a.c.squaredNorm() / a.energy;
    }
  }
  // 64 coefficients from 81 hemisphere samples: the lower hemisphere is free,
  // so least squares puts huge energy there.
  EXPECT_GT(lsNorm8, 100 * clsNorm8) << "LS ‖c‖²/E = " << lsNorm8 << ", CLS = " << clsNorm8;
}

TEST(ShFit, NearSingularCapIsReportedAndClsStaysBounded) {
  const auto dirs = fibonacciCap(60, 30);
  const auto weights = capWeights(60, 30);
  const ShFitter<double> ls(5, dirs, weights, FitMode::LeastSquares);
  EXPECT_TRUE(ls.conditioning().illConditioned) << ls.conditioning().describe();
  const ShFitter<double> cls(5, dirs, weights, FitMode::Cls);
  const Fit a = fitOne(cls, dirs, weights);
  EXPECT_TRUE(a.c.allFinite());
  EXPECT_LE(a.c.squaredNorm(), a.energy * (1 + 1e-6));
}

TEST(ShFit, FewerSamplesThanCoefficients) {
  const auto dirs = fibonacciCap(10, 80);
  const auto weights = capWeights(10, 80);
  const ShFitter<double> ls(5, dirs, weights, FitMode::LeastSquares);
  EXPECT_LT(ls.conditioning().rank, 25);
  EXPECT_TRUE(ls.conditioning().illConditioned);
  EXPECT_NE(ls.conditioning().describe().find("rank"), std::string::npos);
  const ShFitter<double> cls(5, dirs, weights, FitMode::Cls);
  const Fit a = fitOne(cls, dirs, weights);
  const Fit b = fitOne(ls, dirs, weights);
  EXPECT_TRUE(a.c.allFinite());
  EXPECT_TRUE(b.c.allFinite());  // minimum-norm, not garbage
  EXPECT_LE(a.c.squaredNorm(), a.energy * (1 + 1e-6));
}

TEST(ShFit, ZeroTexelGivesZeroCoefficients) {
  const auto dirs = fibonacciCap(81, 90);
  for (FitMode mode : {FitMode::Cls, FitMode::LeastSquares}) {
    const ShFitter<float> fitter(6, dirs, {}, mode);
    std::vector<float> f(81, 0.0f), c(36, 1.0f);
    FitStats stats;
    fitter.fit(f.data(), 1, c.data(), &stats);
    for (float v : c) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(stats.functions, 1u);
  }
}

TEST(ShFit, HdrValuesScaleLinearly) {
  const auto dirs = fibonacciCap(81, 90);
  const auto weights = capWeights(81, 90);
  const ShFitter<double> cls(6, dirs, weights, FitMode::Cls);
  const Fit unit = fitOne(cls, dirs, weights, 1);
  const Fit hdr = fitOne(cls, dirs, weights, 1e5);
  ASSERT_TRUE(hdr.c.allFinite());
  EXPECT_LE((hdr.c - 1e5 * unit.c).norm(), 1e-8 * hdr.c.norm());
  EXPECT_LE(hdr.c.squaredNorm(), hdr.energy * (1 + 1e-6));
}

TEST(ShFit, GrazingDirections) {
  auto dirs = fibonacciCap(60, 80);
  for (int i = 0; i < 24; ++i)
    dirs.push_back(directionFromAngles(89.9 * std::numbers::pi / 180, 2 * std::numbers::pi * i / 24));
  const std::vector<double> weights(dirs.size(), 2 * std::numbers::pi / static_cast<double>(dirs.size()));
  for (FitMode mode : {FitMode::Cls, FitMode::LeastSquares}) {
    const ShFitter<double> fitter(8, dirs, weights, mode);
    const Fit a = fitOne(fitter, dirs, weights);
    EXPECT_TRUE(a.c.allFinite());
  }
}

TEST(ShFit, LeastSquaresRecoversABandLimitedFunction) {
  const auto dirs = fibonacciCap(400, 180);  // whole sphere, well conditioned
  const ShFitter<double> ls(6, dirs, {}, FitMode::LeastSquares);
  EXPECT_FALSE(ls.conditioning().illConditioned);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd truth(36);
  for (auto& v : truth) v = normal(rng);
  Eigen::VectorXd f(400);
  for (int s = 0; s < 400; ++s) f(s) = evalSh(6, dirs[static_cast<std::size_t>(s)]).dot(truth);
  Eigen::VectorXd c(36);
  ls.fit(f.data(), 1, c.data());
  EXPECT_LE((c - truth).norm(), 1e-9 * truth.norm());
}

TEST(ShFit, LambdaIsTheSmallestFeasible) {
  const auto dirs = fibonacciCap(81, 90);
  const ShFitter<double> cls(8, dirs, capWeights(81, 90), FitMode::Cls);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const auto& lam = cls.eigenvalues();
  auto norm2 = [&](const std::vector<double>& b, double lambda) {
    double g = 0;
    for (int i = 0; i < 64; ++i)
      if (lam(i) > 0) g += b[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)] / ((lam(i) + lambda) * (lam(i) + lambda));
    return g;
  };
  int constrained = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> b(64);
    for (auto& v : b) v = normal(rng);
    const double energy = std::exp(normal(rng)) * 0.1;
    const double lambda = cls.solveLambda(b.data(), energy);
    ASSERT_GE(lambda, 0);
    EXPECT_LE(norm2(b, lambda), energy * (1 + 1e-9));
    if (lambda > 0) {
      ++constrained;
      EXPECT_GT(norm2(b, lambda * (1 - 1e-4)), energy) << "λ is not the smallest";
    }
  }
  EXPECT_GT(constrained, 100);
}

TEST(ShFit, FloatAgreesWithDoubleAndIsDeterministic) {
  const auto dirs = fibonacciCap(81, 88);
  const auto weights = capWeights(81, 88);
  const ShFitter<float> single(5, dirs, weights, FitMode::Cls);
  const ShFitter<double> reference(5, dirs, weights, FitMode::Cls);
  const int n = 3000;  // several blocks, the last one partial
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(0, 1);
  std::vector<float> f(81 * n);
  for (int j = 0; j < n; ++j) {
    const float gain = uniform(rng);
    for (int s = 0; s < 81; ++s)
      f[static_cast<std::size_t>(j * 81 + s)] = gain * static_cast<float>(lobe(dirs[static_cast<std::size_t>(s)])) + 0.01f * uniform(rng);
  }
  std::vector<float> c1(25 * n), c2(25 * n);
  FitStats stats;
  single.fit(f.data(), n, c1.data(), &stats);
  single.fit(f.data(), n, c2.data());
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(stats.functions, static_cast<std::uint64_t>(n));
  EXPECT_LE(stats.maxNormRatio, 1 + 1e-6);
  const std::vector<double> fd(f.begin(), f.end());
  std::vector<double> cd(25 * n);
  reference.fit(fd.data(), n, cd.data());
  double maxAbs = 0, maxDiff = 0;
  for (std::size_t i = 0; i < cd.size(); ++i) {
    maxAbs = std::max(maxAbs, std::abs(cd[i]));
    maxDiff = std::max(maxDiff, std::abs(cd[i] - c1[i]));
  }
  EXPECT_LE(maxDiff, 1e-5 * maxAbs);
}

TEST(ShFit, SequentialFitGivesTheSameBytesForSplitsAtLaneGroups) {
  const auto dirs = fibonacciCap(81, 88);
  const auto weights = capWeights(81, 88);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(0, 1);
  const int n = 2504;  // blocks of 1024, and pieces that split them
  std::vector<float> f(81 * n);
  for (int j = 0; j < n; ++j) {
    const float gain = j % 13 == 0 ? 0.0f : uniform(rng);  // some all-zero columns
    for (int s = 0; s < 81; ++s)
      f[static_cast<std::size_t>(j * 81 + s)] = gain * static_cast<float>(lobe(dirs[static_cast<std::size_t>(s)])) + 0.01f * gain * uniform(rng);
  }
  for (FitMode mode : {FitMode::Cls, FitMode::LeastSquares}) {
    const ShFitter<float> fitter(5, dirs, weights, mode);
    std::vector<float> whole(25 * n), pieces(25 * n);
    FitStats wholeStats, pieceStats;
    fitter.fit(f.data(), n, whole.data(), &wholeStats);
    std::vector<float> scratch;
    // Pieces of whole lane groups (Eigen's products take other paths for
    // single columns and odd remainders).
    for (int j0 = 0, piece = 8; j0 < n; j0 += piece, piece = piece * 3 + 8) {
      const int count = std::min(piece, n - j0);
      fitter.fitSequential(f.data() + j0 * 81, count, pieces.data() + j0 * 25, pieceStats, scratch);
    }
    EXPECT_EQ(whole, pieces) << fitModeName(mode);
    EXPECT_EQ(wholeStats.functions, pieceStats.functions);
    EXPECT_EQ(wholeStats.constrained, pieceStats.constrained);
    EXPECT_EQ(wholeStats.maxNorm2, pieceStats.maxNorm2);
  }
}

}  // namespace
}  // namespace btf::engine
