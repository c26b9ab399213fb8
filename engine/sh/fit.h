#pragma once
// Fitting SH coefficients to hemispherical samples: constrained least squares
// (CLS, paper appendix; Wong et al.) and plain least squares as a baseline.
//
// For samples f (M values at directions s_1..s_M) and Y(s, i) = y_i(s_s):
//   c(λ) = (A + λI)⁻¹ b,  A = YᵀY,  b = Yᵀf,
// with the smallest λ >= 0 such that ‖c‖² <= E, E = ∫_H f² estimated from the
// samples with solid-angle weights. A = Q Λ Qᵀ is decomposed once per
// direction set; with b' = Qᵀb, ‖c(λ)‖² = Σ b'ᵢ²/(Λᵢ+λ)² is monotone in λ, so λ
// is found per function in O(k) a step (fit_lambda.h: a division-free grid of
// ‖c(λ)‖² brackets λ, then ~2 Halley steps on 1/‖c(λ)‖; Moré & Sorensen
// 1983). A block of functions is two matrix products (b' = QᵀYᵀf, c = Q c')
// around O(k) work per function, all in the precision of Scalar. Eigenvalues below kRankTolerance·Λmax are treated as exact zeros
// (their b'ᵢ is zero in exact arithmetic): the fit is then the minimum-norm
// solution.
#include "engine/sh/fit_lambda.h"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace btf::engine {

enum class FitMode { Cls, LeastSquares };
const char* fitModeName(FitMode mode);
FitMode parseFitMode(const std::string& text);  // "cls" | "ls"; throws btf::Error

// How well the direction set determines the coefficients.
struct FitConditioning {
  int rank = 0;                 // eigenvalues above tolerance
  int coefficients = 0;         // k
  double conditionNumber = 0;   // Λmax / Λmin (inf when rank < k)
  // True when least squares cannot be trusted here: rank < k, or the condition
  // number exceeds kIllConditioned. CLS stays bounded in both cases.
  bool illConditioned = false;
  std::string describe() const;
};

// Accumulated over fitted functions (merge() is associative and exact in the
// counts, so parallel accumulation is deterministic when merged in order).
struct FitStats {
  std::uint64_t functions = 0;
  std::uint64_t constrained = 0;   // functions with λ > 0
  double maxNormRatio = 0;         // max ‖c‖²/E over functions with E > 0
  double maxNorm2 = 0;             // max ‖c‖²
  double sumNorm2 = 0;             // Σ ‖c‖²
  void merge(const FitStats& other);
};

template <typename Scalar>
class ShFitter {
public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  static constexpr double kRankTolerance = 1e-10;
  static constexpr double kIllConditioned = 1e6;

  // dirs: the M sample directions (local frame). solidAngles: steradians per
  // sample (for E); empty means 2π/M each. Precondition: 1 <= bands <= 16.
  ShFitter(int bands, std::span<const Eigen::Vector3d> dirs, std::span<const double> solidAngles,
           FitMode mode);

  int bands() const { return bands_; }
  int coefficients() const { return bands_ * bands_; }
  int samples() const { return static_cast<int>(weights_.size()); }
  FitMode mode() const { return mode_; }
  const FitConditioning& conditioning() const { return conditioning_; }

  // Fits the n columns of `input` (M × n samples, column-major, leading
  // dimension M) into `output` (k × n coefficients, column-major). Runs in parallel over column
  // blocks; the result does not depend on the thread count.
  void fit(const Scalar* input, std::int64_t n, Scalar* output, FitStats* stats = nullptr) const;
  // The same fit on the calling thread only, for callers that parallelise
  // over their own tasks: the same bytes as fit() over the whole range when
  // the pieces are whole groups of kSecularLanes columns (the last may be
  // partial). `scratch` is grown as needed and can be reused across calls.
  // Accumulates into `stats`.
  void fitSequential(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats,
                     std::vector<Scalar>& scratch) const;

  // The pieces a GPU kernel needs to reproduce fit():
  const Matrix& projection() const { return projection_; }     // k × M, QᵀYᵀ (null rows zeroed)
  const Vector& eigenvalues() const { return eigenvalues_; }   // Λ, k (below tolerance: 0)
  const Matrix& eigenvectors() const { return eigenvectors_; } // Q, k × k
  const Vector& weights() const { return weights_; }           // M solid angles
  // Per-function λ given the rotated right-hand side b' (k) and the energy E.
  // Exposed for tests and as the reference of the GPU λ search.
  double solveLambda(const double* rotatedRhs, double energy) const;

private:
  struct Workspace;
  // `ahead`: the next block's input (ahead.size() Scalars), prefetched into
  // cache while this block's λ search runs (it does not touch memory).
  void fitBlock(const Scalar* input, std::int64_t n, Scalar* output, FitStats& stats, Workspace& work,
                std::span<const Scalar> ahead) const;

  int bands_;
  FitMode mode_;
  Eigen::VectorXd lambda_;   // Λ in double (0 for null directions)
  SecularSolver<Scalar> solver_;
  Matrix projection_;
  Vector eigenvalues_;
  Matrix eigenvectors_;
  Vector weights_;
  FitConditioning conditioning_;
};

// Statistics of a fit measured from its inputs and outputs alone (for
// backends that do not report them, e.g. the GPU): E from the samples, ‖c‖²
// from the coefficients; `constrained` counts functions at the bound
// (‖c‖² >= E(1 − 1e-5)).
FitStats measureFit(const ShFitter<float>& fitter, const float* input, std::int64_t n, const float* output);

extern template class ShFitter<float>;
extern template class ShFitter<double>;

}  // namespace btf::engine
