#version 460
// Resolves the nearest-hit buffer after the impostor pass: every pixel's depth goes to a buffer
// that is then copied into the depth target; an impostor's colour (non-zero colour word) goes into
// the colour target, which otherwise keeps the meshes or the clear colour (runtime/nearest_hit.h).
// (The depth update between batches is shaders/nearest_depth.frag, drawn in the render pass.)
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "bindings.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = BC_NEAREST_BUFFER) readonly buffer NearestBlock { uint64_t nearest[]; };
layout(set = 0, binding = BC_NEAREST_COLOR, rgba8) uniform writeonly image2D color_target;
layout(std430, set = 0, binding = BC_NEAREST_DEPTH_OUT) writeonly buffer DepthBlock { float depth_out[]; };
layout(push_constant) uniform Size { uvec2 size; };

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= size.x || p.y >= size.y) return;
  uint i = p.y * size.x + p.x;
  uint64_t v = nearest[i];
  depth_out[i] = uintBitsToFloat(uint(v >> 32));
  uint color = uint(v & 0xffffffffUL);
  if (color != 0u) imageStore(color_target, ivec2(p), unpackUnorm4x8(color));
}
