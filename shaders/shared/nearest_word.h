// The nearest-hit word of an impostor's hit (docs/DESIGN.md, "True depth without gl_FragDepth"), shared by
// the shader and the C++ tests. Needs 64-bit integers (GL_EXT_shader_explicit_arithmetic_types_int64).
#ifndef BOXCAST_NEAREST_WORD_H
#define BOXCAST_NEAREST_WORD_H

#include "glsl_cpp.h"

BC_BEGIN

// The reversed-Z depth's bits above the RGBA8 colour, so that atomicMax keeps the nearest hit and
// its colour. The bits of a finite depth >= 0 order like the depth, but those of a NaN
// (0x7fc00000 and up), of +inf and of any negative depth (sign bit set) are above every valid
// depth's: such a depth gives 0, which never wins. The test is on the bits, so no compiler
// assumption that floats are never NaN can remove it.
BC_INLINE uint64_t nearestHitWord(float depth, uint color_rgba8) {
  uint bits = floatBitsToUint(depth);
  if (bits >= 0x7f800000u) return uint64_t(0);
  return (uint64_t(bits) << 32) | uint64_t(color_rgba8);
}

BC_END

#endif
