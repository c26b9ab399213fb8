#version 460
// SH fit, step 2 of 2: per function, the CLS multiplier λ and the
// coefficients c = Q·(b'/(Λ+λ)) (engine/sh/fit.h; paper appendix).
//
// One invocation per column. The λ rule is ShFitter::solveLambda
// (engine/sh/fit.cpp) in single precision: λ = 0 for least squares or when
// ‖c(0)‖² <= E; c = 0 when E <= 0; otherwise Newton on 1/‖c(λ)‖ from λ = 0
// towards the target E·(1 − 1e-7) (concave, so the iterates stay below the
// root), with bisection as the fallback if it stalls or ends on the wrong
// side through rounding. Eigenvalues
// equal to 0 are null directions: c'_i = 0 (minimum-norm solution).
// Sums use c'_i = b'_i/d_i first, so nothing like b'²/d³ under- or overflows
// when Λ_i is tiny.
#extension GL_GOOGLE_include_directive : require
#include "shared_layout.h"

layout(local_size_x = BTF_SH_FIT_SOLVE_LOCAL_X) in;

layout(push_constant) uniform Constants { ShFitSolveConstants pc; };

layout(set = 0, binding = 0, std430) readonly buffer Eigenvalues { float eigenvalues[]; };    // Λ, k
layout(set = 0, binding = 1, std430) readonly buffer Eigenvectors { float eigenvectors[]; };  // Q, k × k
layout(set = 0, binding = 2, std430) readonly buffer Rotated { float rotated[]; };            // B', k × n
layout(set = 0, binding = 3, std430) readonly buffer Energy { float energy[]; };              // E, n
layout(set = 0, binding = 4, std430) writeonly buffer Coefficients { float coefficients[]; }; // C, k × n

const uint kLocal = BTF_SH_FIT_SOLVE_LOCAL_X;
// Newton stops when ‖c‖/√target − 1 falls to this: a few float ulps, where
// the next step would change c by less than rounding does.
const float kExcessTolerance = 4e-7;
// As the CPU (engine/sh/fit.cpp): Newton steps before falling back to bisection.
const int kMaxNewton = 40;

// Column t of the workgroup's b' (then c'); indexed dynamically, which would
// spill a private array on GPUs. Each invocation touches only its own column,
// so no barriers are needed.
shared float rhs[BTF_SH_FIT_MAX_COEFFS][kLocal];

// ‖c(λ)‖² over the non-null directions.
float normSquared(uint t, uint k, float lambda) {
  float g = 0.0;
  for (uint i = 0; i < k; ++i) {
    const float d = eigenvalues[i] + lambda;
    if (eigenvalues[i] > 0.0 && d > 0.0) {
      const float c = rhs[i][t] / d;
      g += c * c;
    }
  }
  return g;
}

// λ >= 0, or −1 for "c = 0" (the CPU returns +∞ there).
float solveLambda(uint t, uint k, float e) {
  if (pc.leastSquares != 0u) return 0.0;
  if (!(e > 0.0)) return -1.0;  // f = 0: c = 0
  const float norm2 = normSquared(t, k, 0.0);
  if (norm2 <= e) return 0.0;

  const float target = e * (1.0 - 1e-7);
  float lambda = 0.0;
  float g = norm2;
  bool converged = false;
  for (int iteration = 0; iteration < kMaxNewton; ++iteration) {
    float s = 0.0;  // −g'(λ)/2 = Σ c_i²/d_i
    for (uint i = 0; i < k; ++i) {
      const float d = eigenvalues[i] + lambda;
      if (eigenvalues[i] > 0.0 && d > 0.0) {
        const float c = rhs[i][t] / d;
        s += c * c / d;
      }
    }
    const float excess = sqrt(g / target) - 1.0;
    if (abs(excess) <= kExcessTolerance || s <= 0.0) {
      converged = true;
      break;
    }
    lambda += excess * g / s;
    g = normSquared(t, k, lambda);
  }
  // Converged on the wrong side (rounding): bisect above λ; not converged:
  // bisect from 0. Up to λ = ‖b'‖/√target, where ‖c‖² <= ‖b'‖²/λ² <= E holds.
  if (!converged || g > e) {
    float b2 = 0.0;
    for (uint i = 0; i < k; ++i)
      if (eigenvalues[i] > 0.0) b2 += rhs[i][t] * rhs[i][t];
    float hi = sqrt(b2 / target);
    float lo = min(converged ? lambda : 0.0, hi);
    for (int iteration = 0; iteration < 100 && hi - lo > 1e-7 * hi; ++iteration) {
      const float mid = 0.5 * (lo + hi);
      if (normSquared(t, k, mid) > target) lo = mid;
      else hi = mid;
    }
    lambda = hi;
  }
  return lambda;
}

void main() {
  const uint k = pc.coefficients;
  const uint j = gl_GlobalInvocationID.x;
  const uint t = gl_LocalInvocationID.x;
  if (j >= pc.columns) return;

  for (uint i = 0; i < k; ++i) rhs[i][t] = rotated[j * k + i];
  const float lambda = solveLambda(t, k, energy[j]);
  for (uint i = 0; i < k; ++i) {
    const float d = eigenvalues[i] + lambda;
    rhs[i][t] = (lambda >= 0.0 && eigenvalues[i] > 0.0 && d > 0.0 && !isinf(d)) ? rhs[i][t] / d : 0.0;
  }
  // C = Q·c': every invocation reads the same Q entry at once (a broadcast).
  for (uint r = 0; r < k; ++r) {
    float sum = 0.0;
    for (uint i = 0; i < k; ++i) sum += eigenvectors[i * k + r] * rhs[i][t];
    coefficients[j * k + r] = sum;
  }
}
