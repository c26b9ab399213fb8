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
constexpr std::int64_t kBlocksPerTask = 4;

// Workspace rows for a fit of n functions: whole lane groups, at most a block.
std::int64_t blockRows(std::int64_t n) {
  return std::min(kBlockColumns, (n + kSecularLanes - 1) / kSecularLanes * kSecularLanes);
}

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
  solver_ = SecularSolver<Scalar>(lambda);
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
  const int k = coefficients();
  const SecularSolver<double> solver(lambda_);
  constexpr int kLanes = kSecularLanes;
  std::vector<double> rhs(static_cast<std::size_t>(k) * kLanes), scaled(rhs.size());
  for (int i = 0; i < k; ++i)  // unused lanes repeat the column
    std::fill_n(rhs.begin() + i * kLanes, kLanes, lambda_(i) > 0 ? rotatedRhs[i] : 0.0);
  double energies[kLanes], lambdas[kLanes], norm2[kLanes];
  std::fill(energies, energies + kLanes, energy);
  solver.solve(rhs.data(), energies, 1, scaled.data(), kLanes, lambdas, norm2);
  return lambdas[0];
}

// Per-thread buffers of fitBlock, views of caller-owned scratch so that
// repeated fits reuse them.
template <typename Scalar>
struct ShFitter<Scalar>::Workspace {
  using Strided = Eigen::Map<Matrix, 0, Eigen::OuterStride<>>;
  // rows: a multiple of kSecularLanes, at least the block's column count.
  // scaled's columns are padded by a lane group: a power-of-two stride would
  // put a group's k runs into one L1 set.
  Workspace(std::int64_t rows, int k, std::vector<Scalar>& scratch)
      : functionMajor(reserve(scratch, rows, k), k, rows),
        scaled(scratch.data() + rows * k, rows, k, Eigen::OuterStride<>(rows + kSecularLanes)),
        energy(static_cast<std::size_t>(rows), 0.0) {}
  static Scalar* reserve(std::vector<Scalar>& scratch, std::int64_t rows, int k) {
    const auto size = static_cast<std::size_t>((2 * rows + kSecularLanes) * k);
    if (scratch.size() < size) scratch.resize(size);
    return scratch.data();
  }
  // b' = QᵀYᵀf, k × rows: the product runs with one column per function, so
  // each function's arithmetic does not depend on where it sits in the block
  // (the bytes do not depend on the blocking).
  Eigen::Map<Matrix> functionMajor;
  // c' = b'/(Λ+λ), rows × k: row j is function j, so the λ search writes
  // kSecularLanes functions' coefficient i as one contiguous run.
  Strided scaled;
  std::vector<double> energy;  // E
};

template <typename Scalar>
void ShFitter<Scalar>::fitBlock(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats,
                                Workspace& work, std::span<const Scalar> ahead) const {
  constexpr int kLanes = kSecularLanes;
  const Eigen::Index m = samples();
  const int k = coefficients();
  const bool cls = mode_ == FitMode::Cls;
  const Eigen::Map<const Matrix> f(input, m, n);
  Eigen::Map<Matrix> c(output, k, n);
  auto rotated = work.functionMajor.leftCols(n);
  rotated.noalias() = projection_ * f;
  // E in Scalar with SIMD partial sums: relative error ~1e-7 in float, far
  // inside the solver's target margin. Fixed-size partial sums reduce in a
  // fixed order, so E does not depend on the column's position.
  using Partial = Eigen::Array<Scalar, 8, 1>;
  const Eigen::Index body = m / 8 * 8;
  const Scalar* w = weights_.data();
  for (std::int64_t j = 0; j < n; ++j) {
    const Scalar* column = input + j * m;
    Partial sum = Partial::Zero();
    for (Eigen::Index s = 0; s < body; s += 8) {
      const Eigen::Map<const Partial> x(column + s);
      sum += Eigen::Map<const Partial>(w + s) * x * x;
    }
    Scalar e = sum.sum();
    for (Eigen::Index s = body; s < m; ++s) e += w[s] * column[s] * column[s];
    work.energy[static_cast<std::size_t>(j)] = e;
  }
  auto record = [&stats](double norm, double e, bool constrained) {
    ++stats.functions;
    if (constrained) ++stats.constrained;
    stats.maxNorm2 = std::max(stats.maxNorm2, norm);
    stats.sumNorm2 += norm;
    if (e > 0) stats.maxNormRatio = std::max(stats.maxNormRatio, norm / e);
  };
  if (!cls) {
    // c' = b'/Λ (0 for null directions), in place.
    const Eigen::Map<const Vector> invLambda(solver_.invLambda(), k);
    for (std::int64_t j = 0; j < n; ++j) {
      auto column = rotated.col(j);
      column.array() *= invLambda.array();
      record(static_cast<double>(column.squaredNorm()), work.energy[static_cast<std::size_t>(j)], false);
    }
    c.noalias() = eigenvectors_ * rotated;
    return;
  }

  // Spread the prefetches of the next block's input, and of this block's
  // output (for writing), over the lane groups, in bursts small enough for
  // the core's outstanding misses, so they overlap the λ search.
  constexpr std::int64_t kLine = 64 / sizeof(Scalar);
  const std::int64_t groups = (n + kLanes - 1) / kLanes, outputSize = n * k;
  const auto aheadSize = static_cast<std::int64_t>(ahead.size());
  const std::int64_t linesPerGroup = (aheadSize / kLine + groups) / groups;
  const std::int64_t outputLinesPerGroup = (outputSize / kLine + groups) / groups;
  std::int64_t prefetched = 0, prefetchedOutput = 0;
  auto prefetchInput = [&](std::int64_t lines) {
    for (std::int64_t l = 0; l < lines && prefetched < aheadSize; ++l, prefetched += kLine)
      __builtin_prefetch(ahead.data() + prefetched);
  };
  const std::int64_t stride = work.scaled.outerStride();
  alignas(64) Scalar rhs[SecularSolver<Scalar>::kMaxCoefficients * kLanes];
  for (std::int64_t j0 = 0; j0 < n; j0 += kLanes) {
    prefetchInput(linesPerGroup / 2);
    for (std::int64_t l = 0; l < outputLinesPerGroup && prefetchedOutput < outputSize; ++l, prefetchedOutput += kLine)
      __builtin_prefetch(output + prefetchedOutput, 1);
    const int lanes = static_cast<int>(std::min<std::int64_t>(kLanes, n - j0));
    // b' of the group, coefficient-major (unused lanes zero).
    const Scalar* column = work.functionMajor.data() + j0 * k;
    for (int lane = 0; lane < lanes; ++lane)
      for (int i = 0; i < k; ++i) rhs[i * kLanes + lane] = column[lane * k + i];
    for (int lane = lanes; lane < kLanes; ++lane)
      for (int i = 0; i < k; ++i) rhs[i * kLanes + lane] = 0;
    const double* energy = work.energy.data() + j0;
    Scalar lambda[kLanes];
    double norm2[kLanes];
    solver_.solve(rhs, energy, lanes, work.scaled.data() + j0, stride, lambda, norm2);
    prefetchInput(linesPerGroup - linesPerGroup / 2);
    for (int lane = 0; lane < lanes; ++lane) record(norm2[lane], energy[lane], lambda[lane] > 0);
  }
  c.noalias() = eigenvectors_ * work.scaled.topRows(n).transpose();
}

template <typename Scalar>
void ShFitter<Scalar>::fit(const Scalar* input, std::int64_t n, Scalar* output, FitStats* stats) const {
  if (n <= 0) return;
  const std::int64_t m = samples();
  const std::int64_t k = coefficients();
  const std::int64_t blocks = (n + kBlockColumns - 1) / kBlockColumns;
  std::vector<FitStats> blockStats(static_cast<std::size_t>(blocks));
#pragma omp parallel
  {
    std::vector<Scalar> scratch;
    Workspace work(blockRows(n), static_cast<int>(k), scratch);
    // Tasks of a few consecutive blocks, so that the block prefetched while
    // one is solved is mostly the one this thread takes next.
    const std::int64_t tasks = (blocks + kBlocksPerTask - 1) / kBlocksPerTask;
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t t = 0; t < tasks; ++t)
      for (std::int64_t b = t * kBlocksPerTask; b < std::min(blocks, (t + 1) * kBlocksPerTask); ++b) {
        const std::int64_t j0 = b * kBlockColumns;
        const std::int64_t count = std::min(kBlockColumns, n - j0);
        const std::int64_t next = std::min(kBlockColumns, std::max<std::int64_t>(0, n - j0 - count));
        fitBlock(input + j0 * m, count, output + j0 * k, blockStats[static_cast<std::size_t>(b)], work,
                 {input + (j0 + count) * m, static_cast<std::size_t>(next * m)});
      }
  }
  if (stats)
    for (const FitStats& s : blockStats) stats->merge(s);
}

template <typename Scalar>
void ShFitter<Scalar>::fitSequential(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats,
                                     std::vector<Scalar>& scratch) const {
  if (n <= 0) return;
  const std::int64_t m = samples();
  const std::int64_t k = coefficients();
  Workspace work(blockRows(n), static_cast<int>(k), scratch);
  for (std::int64_t j0 = 0; j0 < n; j0 += kBlockColumns) {
    const std::int64_t count = std::min(kBlockColumns, n - j0);
    const std::int64_t next = std::min(kBlockColumns, std::max<std::int64_t>(0, n - j0 - count));
    FitStats blockStats;
    fitBlock(input + j0 * m, count, output + j0 * k, blockStats, work,
             {input + (j0 + count) * m, static_cast<std::size_t>(next * m)});
    stats.merge(blockStats);
  }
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
