#pragma once
// The per-function λ of the CLS fit (paper appendix; Wong et al.), batched.
//
// In the eigenbasis of A = YᵀY = Q Λ Qᵀ, with b' = Qᵀb, the fit c(λ) has
// g(λ) = ‖c(λ)‖² = Σ b'ᵢ²/(Λᵢ+λ)², monotone decreasing; CLS wants the smallest
// λ >= 0 with g(λ) <= E. Every evaluation of g costs k divisions per function,
// so the number of evaluations is the cost. Three ideas keep it at about two:
//  - A grid of g at fixed λ_p (λ = 0 and geometric points relative to Λmax),
//    G_p = Σᵢ Φ_pi b'ᵢ² with Φ_pi = 1/(Λᵢ+λ_p)², needs no division. It brackets
//    λ*, and interpolating h = 1/√g linearly across the bracket starts close
//    to the root.
//  - Halley steps on h(λ) = 1/√g(λ) (Newton on h: Moré & Sorensen 1983). The
//    reciprocals 1/(Λᵢ+λ) of an evaluation give g, g' and g'' for a few more
//    multiply-adds, and the cubic step leaves ~τ³ from |√(g/E)−1| <= τ.
//  - No final division pass: the coefficients c'ᵢ = b'ᵢ/(Λᵢ+λ) at the last
//    step's λ come from the reciprocals of the evaluation before it,
//    1/(d+Δ) = (1/d)(1 − u + u² − …) with u = Δ/d, |u| <~ τ, so the error is
//    O(τ³) (a lane whose |u| is larger gets true divisions).
// The target is E(1−δ), a hair inside the constraint, so rounding in the
// working precision T cannot push ‖c‖² above E; the solver checks ‖c‖² <= E
// with the coefficients it returns and falls back to bisection in double
// (bisectLambda) in the rare case it does not hold. Every lane does exactly
// the arithmetic of a lone function, so results do not depend on grouping.
#include <Eigen/Core>

#include <cstdint>

namespace btf::engine {

// Functions solved together: one AVX2 register of floats.
inline constexpr int kSecularLanes = 8;

template <typename T>
class SecularSolver {
public:
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  static constexpr int kGridPoints = 16;         // λ = 0, then 15 points from 1e-7·Λmax to Λmax
  static constexpr int kMaxCoefficients = 256;  // 16 bands
  // Relative target margin δ and step stopping threshold τ of the precision.
  static constexpr double kTargetShrink = sizeof(T) == sizeof(float) ? 4e-6 : 1e-6;
  static constexpr double kStepTolerance = sizeof(T) == sizeof(float) ? 1e-4 : 1e-6;

  // lambda: Λ (k <= kMaxCoefficients eigenvalues), exact zeros for null
  // directions (whose b'ᵢ the caller keeps at zero).
  explicit SecularSolver(const Eigen::VectorXd& lambda);
  SecularSolver() = default;  // empty (k = 0) until assigned

  int coefficients() const { return static_cast<int>(lamSafe_.size()); }
  // Φ, kGridPoints × k (row 0: 1/Λᵢ², 0 for null directions).
  const Matrix& grid() const { return grid_; }
  // Λᵢ with null directions replaced by 1 (their b'ᵢ is 0), and 1/Λᵢ (0 for null).
  const T* lamSafe() const { return lamSafe_.data(); }
  const T* invLambda() const { return invLambda_.data(); }

  // CLS for kSecularLanes functions; lanes [lanes, kSecularLanes) are ignored.
  // rhs: b'ᵢ of function `lane` at rhs[i * kSecularLanes + lane] (0 for null
  // directions), finite; energy: E per lane. Writes, per lane < lanes:
  // λ (0: unconstrained; +∞: E <= 0, i.e. c = 0), c'ᵢ = b'ᵢ/(Λᵢ+λ) at
  // scaled[i * stride + lane] (all kSecularLanes entries of each run are
  // written: pad the destination), and ‖c'‖² (norm2, computed from the
  // written c'). ‖c'‖² <= E holds for every lane with E > 0.
  void solve(const T* rhs, const double* energy, int lanes, T* scaled, std::int64_t stride, T* lambda,
             double* norm2) const;

  // The smallest λ with g(λ) <= E(1−δ) by bisection in double; bb (b'ᵢ²) strided.
  double bisectLambda(const T* bb, std::int64_t stride, double energy) const;

private:
  Eigen::Matrix<T, Eigen::Dynamic, 1> lamSafe_, invLambda_;
  Eigen::VectorXd lamSafeD_;
  Matrix grid_;
  T gridLambda_[kGridPoints] = {};
};

extern template class SecularSolver<float>;
extern template class SecularSolver<double>;

}  // namespace btf::engine
