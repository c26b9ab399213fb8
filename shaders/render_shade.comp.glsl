#version 460
// Shading pass of the Vulkan renderer (compute/gpu_renderer.h; paper §4.2,
// DESIGN.md "Rendering"): per G-buffer pixel of one object, the surface point
// (render_surface.glsl = RenderSurface::locate), the BTFel of its tile texel,
// c(v) = C y(v), then the sum of
//   local and sampled lights   f(l, v) · I / d² or f(l, v) · E, times the
//                              light's visibility bit (Embree shadow rays on
//                              the host) when it casts shadows;
//   SH environments            c(v)ᵀ A D(W) c_e per pixel (sh_rotation.glsl),
//                              or c(v)ᵀ Rz(−frameTurns) a per vertex
//                              (engine/render/scene_data.h).
// Linear RGB, 3 floats per pixel, row-major from the top row; pixels of other
// objects are left as they are (one dispatch per object).
#extension GL_GOOGLE_include_directive : require
#include "sh_basis.glsl"

#define RS_BINDING_VERTICES 1
#define RS_BINDING_INDICES 2
#define RS_BINDING_TRIANGLES 3
#define RS_BINDING_CELL_TABLE 4
#define RS_BINDING_CELLS 5
#include "render_surface.glsl"
#define BTF_BINDING_VALUES 6
#define BTF_BINDING_INDICES 7
#define BTF_BINDING_QUANT 8
#include "btf_shading.glsl"
#define SHR_BINDING_TABLE 12
#include "sh_rotation.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(push_constant) uniform Constants {
  uint width, height, object, tileSize;
  uint tilesPerCell, lightBands, viewBands, indexBytes;
  uint lightCount, envCount, visibilityWords, pad0;
  vec4 eye;  // world camera position (xyz)
} pc;

// uvec4 per pixel: triangle + 1 (0 = empty), b1 bits, b2 bits, object.
layout(set = 0, binding = 0, std430) readonly buffer GBuffer { uvec4 gbuffer[]; };
// 8 floats per light: position (point) or unit direction towards the light
// (directional) xyz, 1 = point / 0 = directional, power rgb (I or E), shadow
// bit index (< 0: no shadows).
layout(set = 0, binding = 9, std430) readonly buffer Lights { float lights[]; };
// 8 uints per SH environment: bands, coefficient offset, A offset, A stride,
// mode (0 per pixel, 1 per vertex), per-vertex offset, 0, 0.
layout(set = 0, binding = 10, std430) readonly buffer EnvHeaders { uint envHeaders[]; };
// c_e (k_e × 3, world) and the autocorrelation matrices (row-major, stride).
layout(set = 0, binding = 11, std430) readonly buffer EnvData { float envData[]; };
// Per-vertex a_v = A D(W_chart) c_e of this object: vertices × k_l × 3 per environment.
layout(set = 0, binding = 13, std430) readonly buffer PerVertex { float perVertex[]; };
layout(set = 0, binding = 14, std430) readonly buffer Visibility { uint visibility[]; };
layout(set = 0, binding = 15, std430) buffer Radiance { float radiance[]; };

bool visible(uint pixel, int bit) {
  if (bit < 0) return true;
  const uint word = visibility[pixel * pc.visibilityWords + uint(bit) / 32u];
  return ((word >> (uint(bit) % 32u)) & 1u) != 0u;
}

vec3 shEnvironmentPerPixel(uint e, SurfacePoint sp, int kl) {
  const int bands = int(envHeaders[8u * e]);
  const int coeffOffset = int(envHeaders[8u * e + 1u]);
  const int aOffset = int(envHeaders[8u * e + 2u]), aStride = int(envHeaders[8u * e + 3u]);
  const int ke = bands * bands;
  for (int j = 0; j < ke; ++j) {
    const int o = coeffOffset + 3 * j;
    shrWorld[j] = vec3(envData[o], envData[o + 1], envData[o + 2]);
  }
  shRotateToTile(bands, sp.tileX, sp.tileY, sp.normal);
  vec3 sum = vec3(0.0);
  for (int i = 0; i < kl; ++i) {
    vec3 arc = vec3(0.0);  // (A D c_e)[i]
    for (int j = 0; j < ke; ++j) arc += envData[aOffset + i * aStride + j] * shrTile[j];
    sum += btfCv[i] * arc;
  }
  return sum;
}

// a_tile = Z(−frameTurns) a: per (m, −m) pair the exact quarter-turn rotation
// of shRotateZQuarterTurns (sh_basis.glsl), on RGB triples.
vec3 shVertexA[SH_MAX_COEFFS];

vec3 shEnvironmentPerVertex(uint e, int t, float b1, float b2, int frameTurns, int lightBands) {
  const int offset = int(envHeaders[8u * e + 5u]);
  const int kl = lightBands * lightBands;
  const uint va = rsIndices[3 * t], vb = rsIndices[3 * t + 1], vc = rsIndices[3 * t + 2];
  const float w1 = b1, w2 = b2;
  precise float w0 = 1.0 - w1 - w2;
  for (int i = 0; i < kl; ++i) {
    vec3 a;
    for (int ch = 0; ch < 3; ++ch) {
      const int k = 3 * i + ch;
      a[ch] = w0 * perVertex[offset + int(va) * 3 * kl + k] + w1 * perVertex[offset + int(vb) * 3 * kl + k] +
              w2 * perVertex[offset + int(vc) * 3 * kl + k];
    }
    shVertexA[i] = a;
  }
  const int q = ((-frameTurns % 4) + 4) % 4;
  for (int m = 1; m < lightBands; ++m) {
    const int r = (m * q) % 4;  // mα = r·90°
    const float cm = r == 0 ? 1.0 : (r == 2 ? -1.0 : 0.0);
    const float sm = r == 1 ? 1.0 : (r == 3 ? -1.0 : 0.0);
    for (int l = m; l < lightBands; ++l) {
      const int ic = shIndex(l, m), is = shIndex(l, -m);
      const vec3 a = shVertexA[ic], b = shVertexA[is];
      shVertexA[ic] = a * cm - b * sm;
      shVertexA[is] = a * sm + b * cm;
    }
  }
  vec3 sum = vec3(0.0);
  for (int i = 0; i < kl; ++i) sum += btfCv[i] * shVertexA[i];
  return sum;
}

void main() {
  btfStageQuantization(int(pc.lightBands * pc.lightBands), int(pc.viewBands * pc.viewBands), gl_LocalInvocationIndex,
                       gl_WorkGroupSize.x * gl_WorkGroupSize.y);
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= pc.width || xy.y >= pc.height) return;
  const uint pixel = xy.y * pc.width + xy.x;
  const uvec4 g = gbuffer[pixel];
  if (g.x == 0u || g.w != pc.object) return;
  const int t = int(g.x - 1u);
  const float b1 = uintBitsToFloat(g.y), b2 = uintBitsToFloat(g.z);
  const SurfacePoint sp = rsLocate(t, b1, b2, int(pc.tileSize), int(pc.tilesPerCell));
  const vec3 toEye = pc.eye.xyz - sp.position;
  const vec3 view = rsToTile(sp, toEye / length(toEye));
  vec3 total = vec3(0.0);
  if (view.z > 0.0) {
    const int lightBands = int(pc.lightBands), viewBands = int(pc.viewBands);
    const int kl = lightBands * lightBands, kv = viewBands * viewBands;
    shEval(viewBands, view, btfY);
    btfViewCoefficients(btfEntry(sp.tileId, sp.texelX, sp.texelY, int(pc.tileSize), pc.indexBytes), kl, kv);
    for (uint i = 0u; i < pc.lightCount; ++i) {
      const uint o = 8u * i;
      const int bit = int(lights[o + 7u]);
      if (!visible(pixel, bit)) continue;
      const vec3 a = vec3(lights[o], lights[o + 1u], lights[o + 2u]);
      const vec3 power = vec3(lights[o + 4u], lights[o + 5u], lights[o + 6u]);
      if (lights[o + 3u] > 0.5) {
        const vec3 d = a - sp.position;
        const float d2 = dot(d, d);
        if (d2 > 0.0) total += btfLightTerm(lightBands, rsToTile(sp, d / sqrt(d2))) * power / d2;
      } else {
        total += btfLightTerm(lightBands, rsToTile(sp, a)) * power;
      }
    }
    for (uint e = 0u; e < pc.envCount; ++e) {
      if (envHeaders[8u * e + 4u] == 0u) total += shEnvironmentPerPixel(e, sp, kl);
      else total += shEnvironmentPerVertex(e, t, b1, b2, sp.frameTurns, lightBands);
    }
  }
  radiance[3u * pixel] = total.r;
  radiance[3u * pixel + 1u] = total.g;
  radiance[3u * pixel + 2u] = total.b;
}
