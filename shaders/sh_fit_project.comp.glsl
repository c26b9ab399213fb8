#version 460
// SH fit, step 1 of 2: the rotated right-hand sides B' = P·F and the sample
// energies E_j = Σ_i w_i F_ij² (engine/sh/fit.h; paper appendix).
//
// P = QᵀYᵀ is k × M (k <= 64), F is M × n (one column per spherical
// function), both column-major. This is the bulk of the fit (2kM flops per
// function), so it is a tiled GEMM: a workgroup owns 64 columns and all k
// rows, walks the M samples 16 at a time through shared memory, and each
// invocation accumulates a 4×4 block of B' in registers. Reading F once per
// tile also gives the energy almost for free.
#extension GL_GOOGLE_include_directive : require
// [[unroll]] on the register-block loops: with constant indices acc[][] stays
// in registers instead of becoming an indexed (spilled) array.
#extension GL_EXT_control_flow_attributes : require
#include "shared_layout.h"

layout(local_size_x = BTF_SH_FIT_PROJECT_LOCAL_X, local_size_y = BTF_SH_FIT_PROJECT_LOCAL_Y) in;

layout(push_constant) uniform Constants { ShFitProjectConstants pc; };

layout(set = 0, binding = 0, std430) readonly buffer Projection { float projection[]; };  // k × M
layout(set = 0, binding = 1, std430) readonly buffer Weights { float weights[]; };        // M, steradians
layout(set = 0, binding = 2, std430) readonly buffer Samples { float samples[]; };        // M × n
layout(set = 0, binding = 3, std430) writeonly buffer Rotated { float rotated[]; };       // k × n
layout(set = 0, binding = 4, std430) writeonly buffer Energy { float energy[]; };         // n

const uint kLocalX = BTF_SH_FIT_PROJECT_LOCAL_X;
const uint kLocalY = BTF_SH_FIT_PROJECT_LOCAL_Y;
const uint kInvocations = kLocalX * kLocalY;
const uint kDepth = BTF_SH_FIT_TILE_DEPTH;
const uint kRows = BTF_SH_FIT_MAX_COEFFS;
const uint kColumns = BTF_SH_FIT_TILE_COLUMNS;
const uint kRowsPerThread = BTF_SH_FIT_ROWS_PER_THREAD;
const uint kColumnsPerThread = BTF_SH_FIT_COLUMNS_PER_THREAD;

shared float tileP[kDepth][kRows];     // P(row, i0 + depth)
shared float tileF[kDepth][kColumns];  // F(i0 + depth, column0 + column)

void main() {
  const uint k = pc.coefficients;
  const uint m = pc.samples;
  const uint n = pc.columns;
  const uint tx = gl_LocalInvocationID.x;
  const uint ty = gl_LocalInvocationID.y;
  const uint t = gl_LocalInvocationIndex;
  const uint column0 = gl_WorkGroupID.x * kColumns;

  float acc[kRowsPerThread][kColumnsPerThread];
  [[unroll]] for (uint a = 0; a < kRowsPerThread; ++a)
    [[unroll]] for (uint b = 0; b < kColumnsPerThread; ++b) acc[a][b] = 0.0;
  float columnEnergy = 0.0;

  for (uint i0 = 0; i0 < m; i0 += kDepth) {
    // Cooperative loads, zero-padded past the matrix edges. F is read with
    // the sample index fastest (contiguous within a column).
    for (uint e = t; e < kDepth * kColumns; e += kInvocations) {
      const uint i = e % kDepth, c = e / kDepth;
      const uint gi = i0 + i, gc = column0 + c;
      tileF[i][c] = (gi < m && gc < n) ? samples[gc * m + gi] : 0.0;
    }
    for (uint e = t; e < kDepth * kRows; e += kInvocations) {
      const uint r = e % kRows, i = e / kRows;
      const uint gi = i0 + i;
      tileP[i][r] = (r < k && gi < m) ? projection[gi * k + r] : 0.0;
    }
    barrier();

    if (t < kColumns) {
      for (uint i = 0; i < kDepth; ++i) {
        const float w = i0 + i < m ? weights[i0 + i] : 0.0;
        const float v = tileF[i][t];
        columnEnergy += w * v * v;
      }
    }
    [[unroll]] for (uint i = 0; i < kDepth; ++i) {
      float f[kColumnsPerThread];
      [[unroll]] for (uint b = 0; b < kColumnsPerThread; ++b) f[b] = tileF[i][tx + b * kLocalX];
      [[unroll]] for (uint a = 0; a < kRowsPerThread; ++a) {
        if (a * kLocalY < k) {  // uniform: skips row blocks beyond k
          const float p = tileP[i][ty + a * kLocalY];
          [[unroll]] for (uint b = 0; b < kColumnsPerThread; ++b) acc[a][b] += p * f[b];
        }
      }
    }
    barrier();
  }

  [[unroll]] for (uint a = 0; a < kRowsPerThread; ++a) {
    const uint r = ty + a * kLocalY;
    [[unroll]] for (uint b = 0; b < kColumnsPerThread; ++b) {
      const uint c = column0 + tx + b * kLocalX;
      if (r < k && c < n) rotated[c * k + r] = acc[a][b];
    }
  }
  if (t < kColumns && column0 + t < n) energy[column0 + t] = columnEnergy;
}
