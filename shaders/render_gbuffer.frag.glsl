#version 460
// Raster pass of the Vulkan renderer, fragment side (see
// render_gbuffer.vert.glsl): one RGBA32_UINT texel per pixel,
//   x = triangle + 1 (0: no surface), y, z = bit patterns of the float
//   barycentrics b1, b2, w = object index,
// and depth from the fixed-function depth test (closest surface wins).

layout(location = 0) in vec2 barycentric;
layout(location = 1) flat in uint triangle;
layout(location = 2) flat in uint object;

layout(location = 0) out uvec4 gbuffer;

void main() {
  gbuffer = uvec4(triangle + 1u, floatBitsToUint(barycentric.x), floatBitsToUint(barycentric.y), object);
}
