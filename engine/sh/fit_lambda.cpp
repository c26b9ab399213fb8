#include "engine/sh/fit_lambda.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__AVX__)
#include <immintrin.h>
#endif

// The eight-double vectors below are passed by value between functions of
// this file only (all inlined), so the ABI note GCC gives for 64-byte vectors
// without AVX-512 does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace btf::engine {
namespace {

constexpr int kLanes = kSecularLanes;
constexpr int kMaxSteps = 40;       // measured: 1..3 on UBO2003 at 5 bands; beyond this, bisection
constexpr double kGridDecades = 7;  // the geometric grid spans [1e-7, 1]·Λmax
// Largest |u| = |Δλ|/(Λᵢ+λ) for which 1 − u + u² stands in for 1/(1+u): the
// relative error u³ stays below 1e-9, far under float rounding.
constexpr double kSeriesLimit = 1e-3;
// Halley steps are taken while they are at most twice the Newton step.
constexpr double kHalleyMinDenominator = 0.5;
// Reciprocals per division in the steps (see there).
constexpr int kReciprocalGroup = 4;

// kSecularLanes values of T as one GCC vector (one AVX register of floats;
// plain SSE or scalar code where the target lacks AVX): arithmetic, compares
// (lanes of −1/0 in M) and `mask ? a : b` blends all stay in registers.
template <typename T>
struct Simd;
template <>
struct Simd<float> {
  typedef float V __attribute__((vector_size(kLanes * sizeof(float))));
  typedef std::int32_t M __attribute__((vector_size(kLanes * sizeof(float))));
};
template <>
struct Simd<double> {
  typedef double V __attribute__((vector_size(kLanes * sizeof(double))));
  typedef std::int64_t M __attribute__((vector_size(kLanes * sizeof(double))));
};

template <typename V, typename T>
V load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename V, typename T>
void store(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
template <typename M>
bool any(const M& m) {
  for (int lane = 0; lane < kLanes; ++lane)
    if (m[lane]) return true;
  return false;
}

// √x correctly rounded. Eigen's float packet sqrt (EIGEN_FAST_MATH) uses the
// CPU's approximate rsqrt, whose bits differ between vendors; the IEEE
// instructions (sqrtps, and every scalar sqrt) are exact on every x86 CPU.
inline Simd<float>::V exactSqrt(Simd<float>::V x) {
#if defined(__AVX__)
  static_assert(kLanes == 8);
  return reinterpret_cast<Simd<float>::V>(_mm256_sqrt_ps(reinterpret_cast<__m256>(x)));
#else
  for (int lane = 0; lane < kLanes; ++lane) x[lane] = std::sqrt(x[lane]);
  return x;
#endif
}
inline Simd<double>::V exactSqrt(Simd<double>::V x) {
  for (int lane = 0; lane < kLanes; ++lane) x[lane] = std::sqrt(x[lane]);
  return x;
}

}  // namespace

template <typename T>
SecularSolver<T>::SecularSolver(const Eigen::VectorXd& lambda) {
  const Eigen::Index k = lambda.size();
  if (k > kMaxCoefficients) fail("secular solver: {} coefficients, at most {} supported", k, kMaxCoefficients);
  lamSafeD_ = (lambda.array() > 0).select(lambda, 1.0);
  lamSafe_ = lamSafeD_.cast<T>();
  invLambda_ = (lambda.array() > 0).select(lambda.array().inverse(), 0.0).matrix().cast<T>();
  const double largest = lambda.size() > 0 && lambda.maxCoeff() > 0 ? lambda.maxCoeff() : 1.0;
  Eigen::MatrixXd grid(kGridPoints, k);
  for (int p = 0; p < kGridPoints; ++p) {
    const double lp = p == 0 ? 0.0 : largest * std::pow(10.0, -kGridDecades + kGridDecades * (p - 1) / (kGridPoints - 2));
    gridLambda_[p] = static_cast<T>(lp);
    for (Eigen::Index i = 0; i < k; ++i)
      grid(p, i) = lambda(i) > 0 ? 1 / ((lambda(i) + lp) * (lambda(i) + lp)) : 0.0;
  }
  grid_ = grid.cast<T>();
}

template <typename T>
void SecularSolver<T>::solve(const T* rhs, const double* energy, int lanes, T* scaled, std::int64_t stride,
                             T* lambdaOut, double* norm2Out) const {
  using V = typename Simd<T>::V;
  using M = typename Simd<T>::M;
  const int k = coefficients();
  constexpr T kInf = std::numeric_limits<T>::infinity();
  const V zero = {}, one = zero + T(1);
  alignas(64) T bb[kMaxCoefficients * kLanes];   // b'ᵢ²
  alignas(64) T inv[kMaxCoefficients * kLanes];  // 1/(Λᵢ+λ) at each lane's last evaluation
  V target, live;  // live: 1 where E > 0, else 0 (c = 0)
  for (int lane = 0; lane < kLanes; ++lane) {
    const bool used = lane < lanes && energy[lane] > 0;
    target[lane] = used ? static_cast<T>(energy[lane] * (1 - kTargetShrink)) : kInf;
    live[lane] = used ? T(1) : T(0);
  }

  // g on the grid, eight points at a time so the sums stay in registers.
  static_assert(kGridPoints % 8 == 0);
  for (int i = 0; i < k; ++i) {
    const V b = load<V>(rhs + i * kLanes);
    store(bb + i * kLanes, b * b);
  }
  V grid[kGridPoints];
  for (int p0 = 0; p0 < kGridPoints; p0 += 8) {
    V sum[8];
    for (V& x : sum) x = zero;
    for (int i = 0; i < k; ++i) {
      const V x = load<V>(bb + i * kLanes);
      const T* phi = grid_.data() + i * kGridPoints + p0;
      for (int q = 0; q < 8; ++q) sum[q] += phi[q] * x;
    }
    for (int q = 0; q < 8; ++q) grid[p0 + q] = sum[q];
  }
  // Bracket: g decreases along the grid, so the count of grid points above
  // the target is the index of the first feasible one.
  V above = zero;
  for (const V& g : grid) above += g > target ? one : zero;
  V bracket = above < T(1) ? one : above;
  bracket = bracket > T(kGridPoints - 1) ? zero + T(kGridPoints - 1) : bracket;
  V la = zero, lb = zero, ga = grid[0], gb = grid[1];
  for (int p = 1; p < kGridPoints; ++p) {
    const M at = bracket == T(p);
    la = at ? zero + gridLambda_[p - 1] : la;
    lb = at ? zero + gridLambda_[p] : lb;
    ga = at ? grid[p - 1] : ga;
    gb = at ? grid[p] : gb;
  }
  // Start inside the bracket where h = 1/√g, nearly linear, meets the target.
  const V ha = one / exactSqrt(ga), hb = one / exactSqrt(gb), ht = one / exactSqrt(target);
  V theta = (ht - ha) / (hb - ha);
  theta = theta > T(1) ? one : theta;
  theta = hb > ha && theta > T(0) ? theta : zero;
  const V start = above == T(kGridPoints) ? zero + gridLambda_[kGridPoints - 1] : la + (lb - la) * theta;
  M active = live != T(0) && above > T(0), bad = active != active;
  V lambda = active ? start : zero;

  // Lanes that never step keep λ = 0: their reciprocals are 1/Λᵢ.
  for (int i = 0; i < k; ++i) store(inv + i * kLanes, zero + invLambda_[i]);
  V evaluated = zero;  // the λ of each lane's stored reciprocals
  const T tolerance = static_cast<T>(kStepTolerance);
  for (int step = 0; step < kMaxSteps && any(active); ++step) {
    // g, s = −g'/2 and q = g''/6 from one set of reciprocals; reciprocals are
    // kept for the lanes still stepping.
    V g = zero, s = zero, q = zero;
    auto accumulate = [&](int i, const V& r) {
      store(inv + i * kLanes, active ? r : load<V>(inv + i * kLanes));
      const V t = load<V>(bb + i * kLanes) * (r * r);
      const V t3 = t * r;
      g += t;
      s += t3;
      q += t3 * r;
    };
    // 1/(λ + Λᵢ) kReciprocalGroup at a time from one division (the
    // reciprocal of their product, then prefix products): divisions bound
    // this loop, multiplications are ~10× cheaper. With Λᵢ + λ in
    // [1e-7, ~2]·Λmax, a product of four stays a normal float, and each
    // reciprocal is within a few ulp.
    int i = 0;
    for (; i + kReciprocalGroup <= k; i += kReciprocalGroup) {
      V d[kReciprocalGroup], prefix[kReciprocalGroup];
      for (int j = 0; j < kReciprocalGroup; ++j) {
        d[j] = lambda + lamSafe_[i + j];
        prefix[j] = j == 0 ? d[j] : prefix[j - 1] * d[j];
      }
      V rest = one / prefix[kReciprocalGroup - 1];
      V r[kReciprocalGroup];
      for (int j = kReciprocalGroup - 1; j > 0; --j) {
        r[j] = rest * prefix[j - 1];
        rest *= d[j];
      }
      r[0] = rest;
      for (int j = 0; j < kReciprocalGroup; ++j) accumulate(i + j, r[j]);
    }
    for (; i < k; ++i) accumulate(i, one / (lambda + lamSafe_[i]));
    // h = 1/√g: h' = s/g^{3/2}, h''/h' = −3(q/s − s/g). Newton step on h,
    // with Halley's curvature correction while it is moderate.
    const V excess = exactSqrt(g / target) - T(1);
    const V newton = excess * g / s;
    const V denominator = T(1) - T(1.5) * newton * (q / s - s / g);
    const V next = lambda + (denominator > T(kHalleyMinDenominator) ? newton / denominator : newton);
    const V size = excess < T(0) ? -excess : excess;
    const M broken = !(s > T(0)) || !(size < kInf) || !(next < kInf);
    evaluated = active ? lambda : evaluated;
    const M go = active && !broken;
    lambda = go ? (next > T(0) ? next : zero) : lambda;
    bad = bad || (active && broken);
    // A step from |excess| <= τ leaves ~τ³: done.
    active = go && size > tolerance;
  }

  // c' = b'/(Λ+λ) from the stored reciprocals r at λ − Δ: r(1 − u + u²), u = Δr.
  // Lanes with E <= 0 get c' = 0 (live = 0, Δ = 0).
  const V delta = (lambda - evaluated) * live;
  V norm2 = zero, series = zero;
  for (int i = 0; i < k; ++i) {
    const V r = load<V>(inv + i * kLanes);
    const V u = delta * r;
    const V c = (load<V>(rhs + i * kLanes) * live) * r * (T(1) + u * (u - T(1)));
    store(scaled + i * stride, c);
    norm2 += c * c;
    const V size = u < T(0) ? -u : u;
    series = size > series ? size : series;
  }
  for (int lane = 0; lane < lanes; ++lane) {
    double norm = norm2[lane], l = live[lane] != 0 ? static_cast<double>(lambda[lane]) : kInf;
    const double e = energy[lane];
    if (e > 0 && !(series[lane] <= T(kSeriesLimit)) && !bad[lane] && !active[lane]) {
      // A long last step: divide.
      norm = 0;
      for (int i = 0; i < k; ++i) {
        const T c = rhs[i * kLanes + lane] / (lambda[lane] + lamSafe_[i]);
        scaled[i * stride + lane] = c;
        norm += static_cast<double>(c) * c;
      }
    }
    if (e > 0 && (bad[lane] || active[lane] || norm > e)) {
      // No convergence, or rounding left the column outside: bisection in double.
      l = bisectLambda(bb + lane, kLanes, e);
      norm = 0;
      for (int i = 0; i < k; ++i) {
        const double x = invLambda_[i] != 0 ? static_cast<double>(rhs[i * kLanes + lane]) / (lamSafeD_(i) + l) : 0.0;
        scaled[i * stride + lane] = static_cast<T>(x);
        norm += x * x;
      }
    }
    lambdaOut[lane] = static_cast<T>(l);
    norm2Out[lane] = norm;
  }
}

template <typename T>
double SecularSolver<T>::bisectLambda(const T* bb, std::int64_t stride, double energy) const {
  const int k = coefficients();
  const double target = energy * (1 - kTargetShrink);
  auto norm2 = [&](double lambda) {
    double g = 0;
    for (int i = 0; i < k; ++i) {
      const double inv = 1 / (lamSafeD_(i) + lambda);
      g += static_cast<double>(bb[i * stride]) * inv * inv;
    }
    return g;
  };
  if (norm2(0) <= target) return 0;
  double b2 = 0;
  for (int i = 0; i < k; ++i) b2 += static_cast<double>(bb[i * stride]);
  double lo = 0, hi = std::sqrt(b2 / target);  // g(λ) <= ‖b'‖²/λ²
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15 * hi; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (norm2(mid) > target ? lo : hi) = mid;
  }
  return hi;
}

template class SecularSolver<float>;
template class SecularSolver<double>;

}  // namespace btf::engine
