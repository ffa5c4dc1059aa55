#version 460
// The nearest-hit pass's depth update between two batches (runtime/nearest_hit.h), drawn as one
// full-screen triangle first thing in the next batch's rendering: each pixel's depth becomes the
// nearest hit so far, so the early depth test rejects what the next batch's front faces hide.
// Drawing it inside the render pass spares a compute dispatch and a buffer-to-image copy per
// batch (on lavapipe ~2 ms each at 640x480, most of the pass's cost on a dense block).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "bindings.h"
#include "gpu_types.h"

layout(std140, set = 0, binding = BC_BINDING_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = BC_BINDING_NEAREST_HIT) readonly buffer NearestBlock { uint64_t nearest[]; };

void main() {
  // The pixel's word, indexed as impostor.frag's pixelIndex(); depth bits in the high half.
  uint i = uint(gl_FragCoord.y) * uint(frame.viewport.x) + uint(gl_FragCoord.x);
  gl_FragDepth = uintBitsToFloat(uint(nearest[i] >> 32));
}
