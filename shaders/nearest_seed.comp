#version 460
// Seeds the nearest-hit buffer with the polygon meshes' depth (colour word 0: "not an impostor"),
// so impostors behind a mesh skip their march and lose the atomicMax (runtime/nearest_hit.h).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "bindings.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = BC_NEAREST_BUFFER) writeonly buffer NearestBlock { uint64_t nearest[]; };
layout(set = 0, binding = BC_NEAREST_SCENE_DEPTH) uniform sampler2D scene_depth;
layout(push_constant) uniform Size { uvec2 size; };

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= size.x || p.y >= size.y) return;
  float depth = texelFetch(scene_depth, ivec2(p), 0).r;
  nearest[p.y * size.x + p.x] = uint64_t(floatBitsToUint(depth)) << 32;
}
