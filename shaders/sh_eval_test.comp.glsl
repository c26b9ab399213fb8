#version 460
// Test kernel: evaluates shaders/sh_basis.glsl at a buffer of directions, so
// tests/gpu can compare it with the CPU reference engine::evalSh.
#extension GL_GOOGLE_include_directive : require
#include "shared_layout.h"
#include "sh_basis.glsl"

layout(local_size_x = BTF_SH_EVAL_LOCAL_X) in;

layout(push_constant) uniform Constants { ShEvalTestConstants pc; };

layout(set = 0, binding = 0, std430) readonly buffer Directions { float directions[]; };  // xyz per direction
layout(set = 0, binding = 1, std430) writeonly buffer Values { float values[]; };         // bands² per direction

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (s >= pc.count) return;
  const vec3 dir = vec3(directions[3 * s], directions[3 * s + 1], directions[3 * s + 2]);
  float y[SH_MAX_COEFFS];
  shEval(int(pc.bands), dir, y);
  const uint k = pc.bands * pc.bands;
  for (uint i = 0; i < k; ++i) values[s * k + i] = y[i];
}
