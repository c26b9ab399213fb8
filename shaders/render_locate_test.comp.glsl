#version 460
// Test kernel for tests/gpu/render_surface_gpu_test.cpp: runs the GLSL mirror
// of RenderSurface::locate (render_surface.glsl) on a list of (triangle, b1,
// b2) queries and writes every field of the result, so the test can compare
// them with the CPU's locate() one by one.
#extension GL_GOOGLE_include_directive : require

#define RS_BINDING_VERTICES 1
#define RS_BINDING_INDICES 2
#define RS_BINDING_TRIANGLES 3
#define RS_BINDING_CELL_TABLE 4
#define RS_BINDING_CELLS 5
#include "render_surface.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform Constants {
  uint count;  // queries
  uint tileSize;
  uint tilesPerCell;
  uint pad0;
} pc;

// Per query: triangle, b1 bits, b2 bits, 0.
layout(set = 0, binding = 0, std430) readonly buffer Queries { uvec4 queries[]; };
// Per query 20 words: cell, tileId, texelX, texelY, frameTurns, then as float
// bits position, tileX, tileY, normal (3 each), 3 × 0.
layout(set = 0, binding = 6, std430) writeonly buffer Results { uint results[]; };

void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= pc.count) return;
  const uvec4 in_ = queries[q];
  const SurfacePoint p = rsLocate(int(in_.x), uintBitsToFloat(in_.y), uintBitsToFloat(in_.z), int(pc.tileSize),
                                  int(pc.tilesPerCell));
  const uint o = 20u * q;
  results[o] = uint(p.cell);
  results[o + 1u] = uint(p.tileId);
  results[o + 2u] = uint(p.texelX);
  results[o + 3u] = uint(p.texelY);
  results[o + 4u] = uint(p.frameTurns);
  const vec3 v[4] = vec3[4](p.position, p.tileX, p.tileY, p.normal);
  for (uint k = 0u; k < 4u; ++k)
    for (uint c = 0u; c < 3u; ++c) results[o + 5u + 3u * k + c] = floatBitsToUint(v[k][c]);
  for (uint k = 17u; k < 20u; ++k) results[o + k] = 0u;
}
