// Per-pixel SH rotation of an environment into the tile frame (paper §4.2:
// p = c(v)ᵀ A R c_e with R the analytic SH rotation), exact up to float
// rounding and equal to engine::shRotation (Ivanic–Ruedenberg) of the same
// matrix: the rotation W (world → tile) is split into z-y-z Euler angles,
//   W = Rz(α) Ry(β) Rz(γ),   Ry(β) = Rx(−90°) Rz(β) Rx(90°),
// so, with the homomorphism D(R1 R2) = D(R1) D(R2) of engine/sh/rotation.h,
//   D(W) = Z(α) X₊ᵀ Z(β) X₊ Z(γ),   X₊ = D(Rx(90°)) (X₊ᵀ = D(Rx(−90°))),
// where the Z are exact cos/sin(mφ) rotations (shRotateZ of sh_basis.glsl)
// and X₊ is a constant block-diagonal matrix the host computes once with
// engine::shRotation (compute/gpu_render_data.h, shRotationTable). Cost per
// pixel: two dense products of Σ(2l+1)² and three z-rotations.
// Near the poles (sin β < 1e-4) α and γ are not separable and only α + γ is
// used: the rotation error is then O(β) ≤ 1e-4.
//
// Table layout (floats): per band l = 0..7 the (2l+1)² block of X₊, row-major,
// at offset l(4l² − 1)/3.
// The includer defines SHR_BINDING_TABLE (set 0) and includes sh_basis.glsl first.
#ifndef SH_ROTATION_GLSL
#define SH_ROTATION_GLSL

layout(set = 0, binding = SHR_BINDING_TABLE, std430) readonly buffer ShRotationTable { float shrTable[]; };

// Per-invocation arrays (globals, never copied into calls): the caller fills
// shrWorld with c_e (world, RGB per SH index); shRotateToTile writes shrTile.
vec3 shrWorld[SH_MAX_COEFFS];
vec3 shrTile[SH_MAX_COEFFS];

// shrTile ← Z(angle) shrTile (g(s) = f(Rz(angle)ᵀ s), as shRotateZ).
void shrRotateZ(int bands, float angle) {
  const float c1 = cos(angle), s1 = sin(angle);
  float cm = 1.0, sm = 0.0;
  for (int m = 1; m < bands; ++m) {
    const float t = cm * c1 - sm * s1;
    sm = sm * c1 + cm * s1;
    cm = t;
    for (int l = m; l < bands; ++l) {
      const int ic = shIndex(l, m), is = shIndex(l, -m);
      const vec3 a = shrTile[ic], b = shrTile[is];
      shrTile[ic] = a * cm - b * sm;
      shrTile[is] = a * sm + b * cm;
    }
  }
}

// shrTile ← X₊ shrTile, or X₊ᵀ shrTile when transposed.
void shrApplyX(int bands, bool transposed) {
  vec3 band[2 * SH_MAX_BANDS - 1];
  for (int l = 1; l < bands; ++l) {
    const int n = 2 * l + 1, first = l * l, offset = l * (4 * l * l - 1) / 3;
    for (int r = 0; r < n; ++r) {
      vec3 sum = vec3(0.0);
      for (int k = 0; k < n; ++k)
        sum += shrTable[offset + (transposed ? k * n + r : r * n + k)] * shrTile[first + k];
      band[r] = sum;
    }
    for (int r = 0; r < n; ++r) shrTile[first + r] = band[r];
  }
}

// shrTile[j] = (D(W) c_e)[j] for j < bands² (0 beyond), c_e = shrWorld, W
// with rows tileX, tileY, normal (world → tile, orthonormal).
void shRotateToTile(int bands, vec3 tileX, vec3 tileY, vec3 normal) {
  bands = clamp(bands, 0, SH_MAX_BANDS);
  for (int i = 0; i < SH_MAX_COEFFS; ++i) shrTile[i] = i < bands * bands ? shrWorld[i] : vec3(0.0);
  // W[i][j] = row i, component j.
  const float w22 = clamp(normal.z, -1.0, 1.0);
  const float sinBeta = length(vec2(normal.x, normal.y));
  const float beta = atan(sinBeta, w22);
  float alpha, gamma;
  if (sinBeta > 1e-4) {
    alpha = atan(tileY.z, tileX.z);
    gamma = atan(normal.y, -normal.x);
  } else if (w22 > 0.0) {  // W ≈ Rz(α + γ)
    alpha = atan(tileY.x - tileX.y, tileX.x + tileY.y);
    gamma = 0.0;
  } else {  // W ≈ Rz(α) Ry(π)
    alpha = atan(-(tileY.x + tileX.y), tileY.y - tileX.x);
    gamma = 0.0;
  }
  shrRotateZ(bands, gamma);
  shrApplyX(bands, false);
  shrRotateZ(bands, beta);
  shrApplyX(bands, true);
  shrRotateZ(bands, alpha);
}

#endif  // SH_ROTATION_GLSL
