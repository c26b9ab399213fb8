#version 460
// Raster pass of the Vulkan renderer (compute/gpu_renderer.h; paper §4.2,
// DESIGN.md "Rendering"): the G-buffer of one dressed object. Vertices are
// pulled from the RenderSurface arrays (engine/render/render_surface.h) as
// uploaded, so the draw is non-indexed: vertex i of the draw is corner i % 3 of
// triangle i / 3, whose corner barycentrics (1 − b1 − b2, b1, b2) = (1,0,0),
// (0,1,0), (0,0,1) are interpolated perspective-correctly — exactly Embree's
// (u, v) of the same surface point, which the shading pass hands to the
// mirror of RenderSurface::locate (shaders/render_surface.glsl).
//
// viewProjection is CameraView::viewProjection (engine/render/camera.h):
// Vulkan clip space, y down, depth 0..1, so the viewport needs no flip.

layout(push_constant) uniform Constants {
  mat4 viewProjection;  // world (file units) → clip, column-major
  uint object;          // scene object index, written to the G-buffer
  uint pad0, pad1, pad2;
} pc;

// RenderVertex: 14 floats (position 0..2, uv 3..4, tangent, bitangent, normal).
layout(set = 0, binding = 0, std430) readonly buffer Vertices { float vertices[]; };
layout(set = 0, binding = 1, std430) readonly buffer Indices { uint indices[]; };

layout(location = 0) out vec2 barycentric;  // (b1, b2)
layout(location = 1) flat out uint triangle;
layout(location = 2) flat out uint object;

void main() {
  const uint corner = uint(gl_VertexIndex) % 3u;
  const uint v = indices[gl_VertexIndex];
  const vec3 p = vec3(vertices[14u * v], vertices[14u * v + 1u], vertices[14u * v + 2u]);
  gl_Position = pc.viewProjection * vec4(p, 1.0);
  barycentric = vec2(corner == 1u ? 1.0 : 0.0, corner == 2u ? 1.0 : 0.0);
  triangle = uint(gl_VertexIndex) / 3u;
  object = pc.object;
}
