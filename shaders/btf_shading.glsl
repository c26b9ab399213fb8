// GLSL mirror of the shading of engine/render/btf_shading.h (paper §4.2,
// DESIGN.md "Rendering"): BTFel fetch and dequantization, c(v) = C y(v), and
// the light terms, with the conventions of engine/render/scene_data.h:
//
//   f(l, v) = y(l)ᵀ C y(v) per channel (C: k_l × k_v, layer order of shbtf.h,
//             layer = (channel · k_l + j_l) · k_v + j_v; l, v in the tile frame)
//   point:        L_o = f(l, v) · I / d²
//   directional:  L_o = f(l, v) · E
//   SH env:       L_o = c(v)ᵀ A_{k_l×k_e} D(W) c_e
//   f = 0 when l or v is below the tile horizon (z ≤ 0).
//
// The includer defines BTF_BINDING_VALUES, BTF_BINDING_INDICES and
// BTF_BINDING_QUANT (set 0) and includes sh_basis.glsl first.
#ifndef BTF_SHADING_GLSL
#define BTF_SHADING_GLSL

// The BTFel table in the GPU layout of compute/gpu_render_data.h: each
// (channel, j_l) row of k_v uint8 values padded to whole words, so a row
// starts on a word and is read 4 values at a time:
//   rowWords = ⌈k_v / 4⌉, entry e, row r = ch·k_l + j_l, word w:
//   btfValues[(e · 3 k_l + r) · rowWords + w] holds j_v = 4w .. 4w+3.
layout(set = 0, binding = BTF_BINDING_VALUES, std430) readonly buffer BtfValues { uint btfValues[]; };
// Index maps [tiles][w][w]: uint16 packed 2 per uint, or uint32.
layout(set = 0, binding = BTF_BINDING_INDICES, std430) readonly buffer BtfIndices { uint btfIndices[]; };
// Per padded layer (row r, j_v) scale, then offset, as vec4 per word
// (padding: 0, 0): scale at [r · rowWords + w], offset at [3 k_l rowWords + r · rowWords + w].
layout(set = 0, binding = BTF_BINDING_QUANT, std430) readonly buffer BtfQuant { vec4 btfQuant[]; };

uint btfEntry(int tile, int x, int y, int tileSize, uint indexBytes) {
  const uint i = (uint(tile) * uint(tileSize) + uint(y)) * uint(tileSize) + uint(x);
  if (indexBytes == 2u) return (btfIndices[i >> 1u] >> (16u * (i & 1u))) & 0xffffu;
  return btfIndices[i];
}

uint btfRowWords(int kv) { return uint(kv + 3) >> 2u; }

// Scale and offset, staged in shared memory once per workgroup when they fit
// (the same for every pixel, read for every value).
#define BTF_SHARED_WORDS 576
shared vec4 btfScaleShared[BTF_SHARED_WORDS];
shared vec4 btfOffsetShared[BTF_SHARED_WORDS];

// Every invocation of the workgroup calls this, in uniform control flow,
// before the first btfViewCoefficients. invocations: the workgroup size.
void btfStageQuantization(int kl, int kv, uint lane, uint invocations) {
  const uint words = 3u * uint(kl) * btfRowWords(kv);
  if (words > BTF_SHARED_WORDS) return;
  for (uint i = lane; i < words; i += invocations) {
    btfScaleShared[i] = btfQuant[i];
    btfOffsetShared[i] = btfQuant[words + i];
  }
  barrier();
}

// Per-invocation state shared by the functions below (globals, so the
// arrays are never copied into and out of calls).
vec3 btfCv[SH_MAX_COEFFS];  // c(v): per light-side SH index, RGB
float btfY[SH_MAX_COEFFS];  // scratch basis values (0 from bands² on: shEval)

// btfCv[j_l] = Σ_jv C[·][j_l][j_v] yView[j_v] per channel, C = offset + scale·q,
// for k_l = kl, k_v = kv; yView in btfY (shEval(viewBands, view, btfY) first).
void btfViewCoefficients(uint entry, int kl, int kv) {
  const uint rowWords = btfRowWords(kv), words = 3u * uint(kl) * rowWords;
  const bool staged = words <= BTF_SHARED_WORDS;
  vec4 y4[SH_MAX_COEFFS / 4];
  for (uint w = 0u; w < rowWords; ++w)
    y4[w] = vec4(btfY[4u * w], btfY[4u * w + 1u], btfY[4u * w + 2u], btfY[4u * w + 3u]);
  const uint base = entry * words;
  for (int ch = 0; ch < 3; ++ch)
    for (int jl = 0; jl < kl; ++jl) {
      const uint row = uint(ch * kl + jl) * rowWords;
      float sum = 0.0;
      for (uint w = 0u; w < rowWords; ++w) {
        const uint word = btfValues[base + row + w];
        const vec4 q = vec4(word & 0xffu, (word >> 8u) & 0xffu, (word >> 16u) & 0xffu, word >> 24u);
        const vec4 scale = staged ? btfScaleShared[row + w] : btfQuant[row + w];
        const vec4 offset = staged ? btfOffsetShared[row + w] : btfQuant[words + row + w];
        sum += dot(offset + scale * q, y4[w]);
      }
      btfCv[jl][ch] = sum;
    }
}

// f(l, v) per channel for a unit tile-frame light direction (0 below the
// horizon), from btfCv. Overwrites btfY.
vec3 btfLightTerm(int lightBands, vec3 lightTile) {
  if (lightTile.z <= 0.0) return vec3(0.0);
  shEval(lightBands, lightTile, btfY);
  const int kl = lightBands * lightBands;
  vec3 f = vec3(0.0);
  for (int j = 0; j < kl; ++j) f += btfY[j] * btfCv[j];
  return f;
}

#endif  // BTF_SHADING_GLSL
