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
  lambdaSafe_ = (lambda.array() > 0).select(lambda, 1.0);
  lambdaSafeF_ = lambdaSafe_.cast<float>();
  invLambda2_ = (lambda.array() > 0).select(lambda.array().square().inverse(), 0.0);
  lambdaSafeF_ = lambdaSafe_.cast<float>();
  weights_.resize(static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t s = 0; s < dirs.size(); ++s) {
    const double w = solidAngles.empty() ? 2 * std::numbers::pi / static_cast<double>(dirs.size()) : solidAngles[s];
    if (!(w >= 0) || !std::isfinite(w)) fail("solid angle {} of direction {} is not a finite value >= 0", w, s);
    weights_(static_cast<Eigen::Index>(s)) = static_cast<Scalar>(w);
  }
}

namespace {

// The λ search runs in two phases. A coarse phase in single precision, 8
// columns at a time (the per-term loop runs over lanes, which the compiler
// turns into SIMD), finds λ to about 1e-4; one Newton step in double then
// polishes it (quadratic convergence). Because h(λ) = 1/√g(λ) is
// nearly linear, Newton converges fast from either side; the polish runs until
// the result is feasible, g(λ) <= E. Every lane does exactly the arithmetic
// of a lone column, so results do not depend on how columns are grouped.
constexpr int kLanes = 16;  // two AVX2 registers of floats: enough independent chains (measured: 8 and 32 are slower)
constexpr int kMaxCoarse = 40;          // measured: 7..13 on UBO2003 at 3..8 bands
constexpr float kCoarseTolerance = 3e-5f;

struct LambdaTables {
  int k;
  const double* lamSafe;
  const float* lamSafeF;
  const double* invLam2;
};
// Aim a hair inside the constraint so rounding in the caller's precision
// cannot push ‖c‖² above E.
constexpr double kTargetShrink = 1e-6;

// g(λ) and s(λ) = -g'(λ)/2 in double for one column (bb strided).
void gradient(int k, const double* lamSafe, const double* bb, int stride, double lambda, double& g, double& s) {
  g = s = 0;
  for (int i = 0; i < k; ++i) {
    const double inv = 1 / (lamSafe[i] + lambda);
    const double t = bb[i * stride] * inv * inv;
    g += t;
    s += t * inv;
  }
}

// The smallest λ with g(λ) <= target by bisection on [lo, ‖b'‖/√target]: the
// fallback when Newton did not converge.
double bisectLambda(int k, const double* lamSafe, const double* bb, int stride, double target, double lo) {
  double b2 = 0;
  for (int i = 0; i < k; ++i) b2 += bb[i * stride];
  double hi = std::sqrt(b2 / target);  // g(λ) <= ‖b'‖²/λ²
  lo = std::min(lo, hi);
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15 * hi; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    double g, s;
    gradient(k, lamSafe, bb, stride, mid, g, s);
    (g > target ? lo : hi) = mid;
  }
  return hi;
}

// λ for `lanes` columns (lanes <= kLanes; energy and lambda hold kLanes). bb:
// squared rotated right-hand sides, bb[i * kLanes + lane], zero for null
// directions; lamSafe: Λᵢ with null directions replaced by 1 (their bbᵢ is 0,
// so they never contribute); lamSafeF the same in float; invLam2: 1/Λᵢ², 0
// for null directions. Loops run over lanes innermost so they vectorize.
void solveLambdas(const LambdaTables& tables, const double* bb, const double* energy, int lanes, double* lambda) {
  const int k = tables.k;
  float bbn[kMaxShBands * kMaxShBands * kLanes];  // bb / E': the coarse phase solves g/E' = 1
  float lambdaF[kLanes] = {}, gf[kLanes], sf[kLanes];
  double target[kLanes] = {}, invTarget[kLanes] = {}, g[kLanes] = {}, s[kLanes];
  bool active[kLanes] = {}, open[kLanes] = {};
  for (int lane = 0; lane < kLanes; ++lane) lambda[lane] = 0;
  for (int i = 0; i < k; ++i)  // ‖c(0)‖², minimum-norm over the null directions
    for (int lane = 0; lane < kLanes; ++lane) g[lane] += bb[i * kLanes + lane] * tables.invLam2[i];
  int remaining = 0;
  for (int lane = 0; lane < lanes; ++lane) {
    if (!(energy[lane] > 0)) {
      lambda[lane] = std::numeric_limits<double>::infinity();  // f = 0: c = 0
      continue;
    }
    if (g[lane] <= energy[lane]) continue;
    active[lane] = true;
    target[lane] = energy[lane] * (1 - kTargetShrink);
    invTarget[lane] = 1 / target[lane];
    ++remaining;
  }
  if (remaining == 0) return;
  for (int i = 0; i < k; ++i)
    for (int lane = 0; lane < kLanes; ++lane)
      bbn[i * kLanes + lane] = static_cast<float>(bb[i * kLanes + lane] * invTarget[lane]);

  // Coarse phase, single precision.
  for (int lane = 0; lane < kLanes; ++lane) open[lane] = active[lane];
  for (int iteration = 0; iteration < kMaxCoarse && remaining > 0; ++iteration) {
    for (int lane = 0; lane < kLanes; ++lane) gf[lane] = sf[lane] = 0;
    for (int i = 0; i < k; ++i) {
      const float* b = bbn + i * kLanes;
      for (int lane = 0; lane < kLanes; ++lane) {
        const float inv = 1 / (tables.lamSafeF[i] + lambdaF[lane]);
        const float t = b[lane] * inv * inv;
        gf[lane] += t;
        sf[lane] += t * inv;
      }
    }
    for (int lane = 0; lane < lanes; ++lane) {
      if (!open[lane]) continue;
      const float excess = std::sqrt(gf[lane]) - 1;
      if (std::abs(excess) <= kCoarseTolerance || !(sf[lane] > 0)) {
        open[lane] = false;
        --remaining;
        continue;
      }
      lambdaF[lane] = std::max(0.0f, lambdaF[lane] + excess * gf[lane] / sf[lane]);
    }
  }

  // Polish, double precision: one Newton step (the coarse λ is within ~1e-4,
  // so this leaves ~1e-8). Callers check feasibility with the ‖c‖² they
  // compute anyway and fall back to bisection in the rare rounding case.
  for (int lane = 0; lane < kLanes; ++lane) {
    lambda[lane] = active[lane] ? lambdaF[lane] : 0.0;
    g[lane] = s[lane] = 0;
  }
  for (int i = 0; i < k; ++i) {
    const double* b = bb + i * kLanes;
    for (int lane = 0; lane < kLanes; ++lane) {
      const double inv = 1 / (tables.lamSafe[i] + lambda[lane]);
      const double t = b[lane] * inv * inv;
      g[lane] += t;
      s[lane] += t * inv;
    }
  }
  for (int lane = 0; lane < lanes; ++lane) {
    if (!active[lane]) continue;
    if (open[lane] || !(s[lane] > 0)) {  // coarse phase did not converge (never seen)
      lambda[lane] = bisectLambda(k, tables.lamSafe, bb + lane, kLanes, target[lane], 0);
      continue;
    }
    lambda[lane] = std::max(0.0, lambda[lane] + (std::sqrt(g[lane] * invTarget[lane]) - 1) * g[lane] / s[lane]);
  }
}

}  // namespace

template <typename Scalar>
double ShFitter<Scalar>::solveLambda(const double* rotatedRhs, double energy) const {
  if (mode_ == FitMode::LeastSquares) return 0;
  const int k = coefficients();
  std::vector<double> bb(static_cast<std::size_t>(k) * kLanes, 0.0);
  for (int i = 0; i < k; ++i)
    for (int lane = 0; lane < kLanes; ++lane)  // unused lanes repeat the column
      bb[static_cast<std::size_t>(i) * kLanes + lane] = lambda_(i) > 0 ? rotatedRhs[i] * rotatedRhs[i] : 0.0;
  double energies[kLanes], lambdas[kLanes];
  std::fill(energies, energies + kLanes, energy);
  solveLambdas(LambdaTables{k, lambdaSafe_.data(), lambdaSafeF_.data(), invLambda2_.data()}, bb.data(), energies, 1,
               lambdas);
  double g = 0, s = 0;
  if (std::isfinite(lambdas[0])) gradient(k, lambdaSafe_.data(), bb.data(), kLanes, lambdas[0], g, s);
  if (g > energy)  // rounding left it infeasible: bisection (as fitBlock does)
    return bisectLambda(k, lambdaSafe_.data(), bb.data(), kLanes, energy * (1 - kTargetShrink), 0);
  return lambdas[0];
}

template <typename Scalar>
void ShFitter<Scalar>::fitBlock(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats) const {
  const Eigen::Index m = samples();
  const int k = coefficients();
  const Eigen::Map<const Matrix> f(input, m, n);
  Eigen::Map<Matrix> c(output, k, n);
  Matrix rotated(k, n);
  rotated.noalias() = projection_ * f;

  std::vector<double> bb(static_cast<std::size_t>(k) * kLanes);
  double energy[kLanes] = {}, lambda[kLanes] = {}, inv[kLanes];
  const LambdaTables tables{k, lambdaSafe_.data(), lambdaSafeF_.data(), invLambda2_.data()};
  for (std::int64_t j0 = 0; j0 < n; j0 += kLanes) {
    const int lanes = static_cast<int>(std::min<std::int64_t>(kLanes, n - j0));
    // Unused lanes repeat the last column: they run along and are dropped.
    const Scalar* columns[kLanes];
    for (int lane = 0; lane < kLanes; ++lane) columns[lane] = input + (j0 + std::min(lane, lanes - 1)) * m;
    for (int lane = 0; lane < kLanes; ++lane) energy[lane] = 0;
    for (Eigen::Index s = 0; s < m; ++s) {
      const double w = weights_(s);
      for (int lane = 0; lane < kLanes; ++lane) {
        const double v = columns[lane][s];
        energy[lane] += w * v * v;
      }
    }
    for (int i = 0; i < k; ++i)
      for (int lane = 0; lane < kLanes; ++lane) {
        const double b = rotated(i, j0 + std::min(lane, lanes - 1));
        bb[static_cast<std::size_t>(i) * kLanes + lane] = invLambda2_(i) > 0 ? b * b : 0.0;
      }
    if (mode_ == FitMode::Cls)
      solveLambdas(tables, bb.data(), energy, lanes, lambda);
    else
      std::fill(lambda, lambda + kLanes, 0.0);
    // c' = b'/(Λ+λ); null directions get 0 (minimum norm); λ = ∞ (f = 0) gives 0.
    double norm2[kLanes] = {};
    for (int i = 0; i < k; ++i) {
      const double nonNull = invLambda2_(i) > 0 ? 1.0 : 0.0;
      for (int lane = 0; lane < kLanes; ++lane) {
        inv[lane] = nonNull / (lambdaSafe_(i) + lambda[lane]);
        const double b = bb[static_cast<std::size_t>(i) * kLanes + lane];
        norm2[lane] += b * inv[lane] * inv[lane];
      }
    }
    for (int lane = 0; lane < lanes; ++lane) {
      if (!(norm2[lane] > energy[lane]) || mode_ != FitMode::Cls) continue;
      // The polish left this column a rounding error outside: bisection.
      lambda[lane] = bisectLambda(k, lambdaSafe_.data(), bb.data() + lane, kLanes,
                                  energy[lane] * (1 - kTargetShrink), 0);
      norm2[lane] = 0;
      for (int i = 0; i < k; ++i) {
        const double x = invLambda2_(i) > 0 ? 1 / (lambdaSafe_(i) + lambda[lane]) : 0.0;
        norm2[lane] += bb[static_cast<std::size_t>(i) * kLanes + lane] * x * x;
      }
    }
    for (int i = 0; i < k; ++i) {
      const double nonNull = invLambda2_(i) > 0 ? 1.0 : 0.0;
      for (int lane = 0; lane < kLanes; ++lane) inv[lane] = nonNull / (lambdaSafe_(i) + lambda[lane]);
      for (int lane = 0; lane < lanes; ++lane)
        rotated(i, j0 + lane) = static_cast<Scalar>(static_cast<double>(rotated(i, j0 + lane)) * inv[lane]);
    }
    for (int lane = 0; lane < lanes; ++lane) {
      ++stats.functions;
      if (lambda[lane] > 0) ++stats.constrained;
      stats.maxNorm2 = std::max(stats.maxNorm2, norm2[lane]);
      stats.sumNorm2 += norm2[lane];
      if (energy[lane] > 0) stats.maxNormRatio = std::max(stats.maxNormRatio, norm2[lane] / energy[lane]);
    }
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

FitStats measureFit(const ShFitter<float>& fitter, const float* input, std::int64_t n, const float* output) {
  const int m = fitter.samples(), k = fitter.coefficients();
  FitStats stats;
  for (std::int64_t j = 0; j < n; ++j) {
    double energy = 0, norm2 = 0;
    for (int s = 0; s < m; ++s) energy += static_cast<double>(fitter.weights()(s)) * input[j * m + s] * input[j * m + s];
    for (int i = 0; i < k; ++i) norm2 += static_cast<double>(output[j * k + i]) * output[j * k + i];
    ++stats.functions;
    if (fitter.mode() == FitMode::Cls && energy > 0 && norm2 >= energy * (1 - 1e-5)) ++stats.constrained;
    stats.maxNorm2 = std::max(stats.maxNorm2, norm2);
    stats.sumNorm2 += norm2;
    if (energy > 0) stats.maxNormRatio = std::max(stats.maxNormRatio, norm2 / energy);
  }
  return stats;
}

template class ShFitter<float>;
template class ShFitter<double>;

}  // namespace btf::engine
