#include "engine/sh/fit.h"

#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace btf::engine {
namespace {

// Columns per task: large enough for efficient GEMMs, small enough to stay in
// cache. Fixed (not derived from the thread count) so results are identical
// for any number of threads.
constexpr std::int64_t kBlockColumns = 1024;

}  // namespace

const char* fitModeName(FitMode mode) { return mode == FitMode::Cls ? "cls" : "ls"; }

FitMode parseFitMode(const std::string& text) {
  if (text == "cls") return FitMode::Cls;
  if (text == "ls") return FitMode::LeastSquares;
  fail("--fit: unknown fit '{}' (use cls or ls)", text);
}

std::string FitConditioning::describe() const {
  if (rank < coefficients)
    return fmt::format("rank {} of {} coefficients (fewer independent samples than coefficients)", rank,
                       coefficients);
  return fmt::format("condition number {:.3g}{}", conditionNumber, illConditioned ? " (ill-conditioned)" : "");
}

void FitStats::merge(const FitStats& other) {
  functions += other.functions;
  constrained += other.constrained;
  maxNormRatio = std::max(maxNormRatio, other.maxNormRatio);
  maxNorm2 = std::max(maxNorm2, other.maxNorm2);
  sumNorm2 += other.sumNorm2;
}

template <typename Scalar>
ShFitter<Scalar>::ShFitter(int bands, std::span<const Eigen::Vector3d> dirs,
                           std::span<const double> solidAngles, FitMode mode)
    : bands_(bands), mode_(mode) {
  if (bands < 1 || bands > kMaxShBands) fail("SH bands must be in 1..{}, got {}", kMaxShBands, bands);
  if (dirs.empty()) fail("cannot fit SH to an empty direction set");
  if (!solidAngles.empty() && solidAngles.size() != dirs.size())
    fail("{} solid angles given for {} directions", solidAngles.size(), dirs.size());
  const int k = shCount(bands);
  const Eigen::MatrixXd y = shBasisMatrix(bands, dirs);
  const Eigen::MatrixXd a = y.transpose() * y;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(a);
  if (eigen.info() != Eigen::Success) fail("eigen-decomposition of the SH Gram matrix failed");

  Eigen::VectorXd lambda = eigen.eigenvalues();
  const double largest = lambda.maxCoeff();
  Eigen::MatrixXd projection = (y * eigen.eigenvectors()).transpose();
  conditioning_.coefficients = k;
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < k; ++i) {
    if (lambda(i) <= kRankTolerance * largest) {
      lambda(i) = 0;
      projection.row(i).setZero();  // b'_i of a null direction is zero in exact arithmetic
    } else {
      ++conditioning_.rank;
      smallest = std::min(smallest, lambda(i));
    }
  }
  conditioning_.conditionNumber =
      conditioning_.rank < k ? std::numeric_limits<double>::infinity() : largest / smallest;
  conditioning_.illConditioned = conditioning_.rank < k || conditioning_.conditionNumber > kIllConditioned;

  projection_ = projection.cast<Scalar>();
  eigenvalues_ = lambda.cast<Scalar>();
  eigenvectors_ = eigen.eigenvectors().cast<Scalar>();
  lambda_ = lambda;
  weights_.resize(static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t s = 0; s < dirs.size(); ++s) {
    const double w = solidAngles.empty() ? 2 * std::numbers::pi / static_cast<double>(dirs.size()) : solidAngles[s];
    if (!(w >= 0) || !std::isfinite(w)) fail("solid angle {} of direction {} is not a finite value >= 0", w, s);
    weights_(static_cast<Eigen::Index>(s)) = static_cast<Scalar>(w);
  }
}

template <typename Scalar>
double ShFitter<Scalar>::solveLambda(const double* rotatedRhs, double energy) const {
  if (mode_ == FitMode::LeastSquares) return 0;
  if (!(energy > 0)) return std::numeric_limits<double>::infinity();  // f = 0: c = 0
  const int k = coefficients();
  const double* lam = lambda_.data();
  double norm2 = 0;  // ‖c(0)‖², null directions excluded (minimum-norm solution)
  for (int i = 0; i < k; ++i)
    if (lam[i] > 0) norm2 += rotatedRhs[i] * rotatedRhs[i] / (lam[i] * lam[i]);
  if (norm2 <= energy) return 0;

  // Aim a hair inside the constraint so rounding in the caller's precision
  // cannot push ‖c‖² above E.
  const double target = energy * (1 - 1e-7);
  // Null directions (Λᵢ = 0) never contribute: their b'ᵢ is zero by construction.
  double lambda = 0;
  double g = norm2;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double s = 0;  // -g'(λ)/2
    for (int i = 0; i < k; ++i) {
      const double d = lam[i] + lambda;
      if (lam[i] > 0) s += rotatedRhs[i] * rotatedRhs[i] / (d * d * d);
    }
    const double excess = std::sqrt(g / target) - 1;
    if (std::abs(excess) <= 1e-12 || s <= 0) break;
    lambda += excess * g / s;
    g = 0;
    for (int i = 0; i < k; ++i) {
      const double d = lam[i] + lambda;
      if (lam[i] > 0) g += rotatedRhs[i] * rotatedRhs[i] / (d * d);
    }
  }
  if (g > energy) {
    // Newton stalled (rounding, or the iteration cap): bisect up to λ = ‖b'‖/√E, where ‖c‖² <= ‖b'‖²/λ² <= E holds.
    double b2 = 0;
    for (int i = 0; i < k; ++i)
      if (lam[i] > 0) b2 += rotatedRhs[i] * rotatedRhs[i];
    double lo = lambda, hi = std::sqrt(b2 / target);
    for (int iteration = 0; iteration < 200 && hi - lo > 1e-15 * hi; ++iteration) {
      const double mid = 0.5 * (lo + hi);
      double gm = 0;
      for (int i = 0; i < k; ++i) {
        const double d = lam[i] + mid;
        if (lam[i] > 0) gm += rotatedRhs[i] * rotatedRhs[i] / (d * d);
      }
      (gm > target ? lo : hi) = mid;
    }
    lambda = hi;
  }
  return lambda;
}

template <typename Scalar>
void ShFitter<Scalar>::fitBlock(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats) const {
  const Eigen::Index m = samples();
  const Eigen::Index k = coefficients();
  const Eigen::Map<const Matrix> f(input, m, n);
  Eigen::Map<Matrix> c(output, k, n);
  Matrix rotated(k, n);
  rotated.noalias() = projection_ * f;

  std::vector<double> rhs(static_cast<std::size_t>(k));
  for (std::int64_t j = 0; j < n; ++j) {
    double energy = 0;
    const Scalar* column = input + j * m;
    for (Eigen::Index s = 0; s < m; ++s) {
      const double v = column[s];
      energy += static_cast<double>(weights_(s)) * v * v;
    }
    for (Eigen::Index i = 0; i < k; ++i) rhs[static_cast<std::size_t>(i)] = rotated(i, j);
    const double lambda = solveLambda(rhs.data(), energy);
    double norm2 = 0;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double d = lambda_(i) + lambda;
      const double value = lambda_(i) > 0 && d > 0 && std::isfinite(d) ? rhs[static_cast<std::size_t>(i)] / d : 0.0;
      rotated(i, j) = static_cast<Scalar>(value);
      norm2 += value * value;
    }
    ++stats.functions;
    if (lambda > 0) ++stats.constrained;
    stats.maxNorm2 = std::max(stats.maxNorm2, norm2);
    stats.sumNorm2 += norm2;
    if (energy > 0) stats.maxNormRatio = std::max(stats.maxNormRatio, norm2 / energy);
  }
  c.noalias() = eigenvectors_ * rotated;
}

template <typename Scalar>
void ShFitter<Scalar>::fit(const Scalar* input, std::int64_t n, Scalar* output, FitStats* stats) const {
  if (n <= 0) return;
  const std::int64_t m = samples();
  const std::int64_t k = coefficients();
  const std::int64_t blocks = (n + kBlockColumns - 1) / kBlockColumns;
  std::vector<FitStats> blockStats(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::int64_t j0 = b * kBlockColumns;
    const std::int64_t count = std::min(kBlockColumns, n - j0);
    fitBlock(input + j0 * m, count, output + j0 * k, blockStats[static_cast<std::size_t>(b)]);
  }
  if (stats)
    for (const FitStats& s : blockStats) stats->merge(s);
}

template class ShFitter<float>;
template class ShFitter<double>;

}  // namespace btf::engine
