// GLSL mirror of RenderSurface::locate (engine/render/render_surface.h, .cpp):
// the same arithmetic, in the same order and in float, on the same arrays
// uploaded byte for byte, so the Vulkan renderer and the CPU reference see the
// same cell, tile texel and tile frame at a surface point. Keep the two in
// step: a change to locate() changes this file.
//
// The includer defines the binding numbers RS_BINDING_VERTICES, _INDICES,
// _TRIANGLES, _CELL_TABLE and _CELLS (set 0) before including this file.
// Include with GL_GOOGLE_include_directive; no main().
#ifndef RENDER_SURFACE_GLSL
#define RENDER_SURFACE_GLSL

// RenderVertex: position 0..2, uv 3..4, tangent 5..7, bitangent 8..10, normal 11..13.
layout(set = 0, binding = RS_BINDING_VERTICES, std430) readonly buffer RsVertices { float rsVertices[]; };
layout(set = 0, binding = RS_BINDING_INDICES, std430) readonly buffer RsIndices { uint rsIndices[]; };
// RenderTriangle: tableOffset, i0, j0, width, height, pad × 3.
layout(set = 0, binding = RS_BINDING_TRIANGLES, std430) readonly buffer RsTriangles { int rsTriangles[]; };
layout(set = 0, binding = RS_BINDING_CELL_TABLE, std430) readonly buffer RsCellTable { int rsCellTable[]; };
// RenderCell: origin 0..1, cu 2..3, cv 4..5, tileId 6, rotation 7, frameTurns 8, pad × 3.
layout(set = 0, binding = RS_BINDING_CELLS, std430) readonly buffer RsCells { int rsCells[]; };

struct SurfacePoint {
  int cell;
  int tileId;
  int texelX, texelY;  // tile texel, tile frame
  vec3 position;       // world
  vec3 tileX, tileY;   // rows of worldToTile: tile x̂, ŷ in world coordinates
  vec3 normal;         // tile n̂
  int frameTurns;      // of the cell (chart → tile quarter turns)
};

float rsLerp(uint a, uint b, uint c, uint k, float w0, float w1, float w2) {
  precise float r = w0 * rsVertices[14u * a + k] + w1 * rsVertices[14u * b + k] + w2 * rsVertices[14u * c + k];
  return r;
}

vec3 rsLerp3(uint a, uint b, uint c, uint k, float w0, float w1, float w2) {
  return vec3(rsLerp(a, b, c, k, w0, w1, w2), rsLerp(a, b, c, k + 1u, w0, w1, w2), rsLerp(a, b, c, k + 2u, w0, w1, w2));
}

// RenderSurface::cellAt.
int rsCellAt(int t, float u, float v) {
  const int o = 8 * t;
  const int tableOffset = rsTriangles[o], i0 = rsTriangles[o + 1], j0 = rsTriangles[o + 2];
  const int width = rsTriangles[o + 3], height = rsTriangles[o + 4];
  const int i = clamp(int(floor(u)) - i0, 0, width - 1);
  const int j = clamp(int(floor(v)) - j0, 0, height - 1);
  return rsCellTable[tableOffset + j * width + i];
}

int rsTexel(float x, float n, int tileSize) {
  precise float nx = n * x;
  precise float f = nx - floor(nx);
  precise float fw = f * float(tileSize);
  return clamp(int(floor(fw)), 0, tileSize - 1);
}

// tileTexelOfCellTexel (seam_metrics.h) = rotatedCoordinates(−rotation, w, w, cx, cy).
ivec2 rsTileTexelOfCellTexel(int tileSize, int rotation, int cx, int cy) {
  const int q = ((-rotation % 4) + 4) % 4;
  const int last = tileSize - 1;
  if (q == 0) return ivec2(cx, cy);
  if (q == 1) return ivec2(last - cy, cx);
  if (q == 2) return ivec2(last - cx, last - cy);
  return ivec2(cy, last - cx);
}

// RenderSurface::locate(t, b1, b2, tileSize), tilesPerCell repeats per cell side.
SurfacePoint rsLocate(int t, float b1, float b2, int tileSize, int tilesPerCell) {
  const uint a = rsIndices[3 * t], b = rsIndices[3 * t + 1], c = rsIndices[3 * t + 2];
  const float w1 = b1, w2 = b2;
  precise float w0 = 1.0 - w1 - w2;
  SurfacePoint p;
  const float u = rsLerp(a, b, c, 3u, w0, w1, w2), v = rsLerp(a, b, c, 4u, w0, w1, w2);
  p.position = rsLerp3(a, b, c, 0u, w0, w1, w2);
  vec3 tangent = rsLerp3(a, b, c, 5u, w0, w1, w2);
  vec3 bitangent = rsLerp3(a, b, c, 8u, w0, w1, w2);
  vec3 normal = rsLerp3(a, b, c, 11u, w0, w1, w2);
  p.cell = rsCellAt(t, u, v);
  const int o = 12 * p.cell;
  p.tileId = rsCells[o + 6];
  const int rotation = rsCells[o + 7], frameTurns = rsCells[o + 8];
  p.frameTurns = frameTurns;
  // Cell coordinates and texel.
  precise float du = u - float(rsCells[o]);
  precise float dv = v - float(rsCells[o + 1]);
  precise float s = du * float(rsCells[o + 2]) + dv * float(rsCells[o + 3]);
  precise float tt = du * float(rsCells[o + 4]) + dv * float(rsCells[o + 5]);
  const float n = float(tilesPerCell);
  const ivec2 texel = rsTileTexelOfCellTexel(tileSize, rotation, rsTexel(s, n, tileSize), rsTexel(tt, n, tileSize));
  p.texelX = texel.x;
  p.texelY = texel.y;
  // Tile frame.
  normal = normal / sqrt(dot(normal, normal));
  tangent = tangent - normal * dot(normal, tangent);
  if (dot(tangent, tangent) < 1e-20) tangent = cross(bitangent, normal);
  tangent = tangent / sqrt(dot(tangent, tangent));
  bitangent = cross(normal, tangent);
  const int k = frameTurns & 3;
  const float cs = k == 0 ? 1.0 : (k == 2 ? -1.0 : 0.0);
  const float sn = k == 1 ? 1.0 : (k == 3 ? -1.0 : 0.0);
  p.tileX = cs * tangent + sn * bitangent;
  p.tileY = -sn * tangent + cs * bitangent;
  p.normal = normal;
  return p;
}

// World direction → tile frame (worldToTile · d).
vec3 rsToTile(SurfacePoint p, vec3 d) { return vec3(dot(p.tileX, d), dot(p.tileY, d), dot(p.normal, d)); }

#endif  // RENDER_SURFACE_GLSL
