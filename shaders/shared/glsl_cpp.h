// The common subset of GLSL and C++/GLM: headers under shaders/shared are compiled both into the
// SPIR-V and into the CPU reference, so tests fire rays through exactly the code the GPU runs.
// The shim maps the few differences; shared code uses only these macros beyond plain GLSL.
#ifndef BOXCAST_GLSL_CPP_H
#define BOXCAST_GLSL_CPP_H

#ifdef __cplusplus
#include <cstdint>

#include <glm/glm.hpp>
#define BC_BEGIN         \
  namespace boxcast::shader { \
  using namespace glm;
#define BC_END }
#define BC_INLINE inline
#define BC_CONST constexpr
#define BC_OUT(T) T&
#define BC_INOUT(T) T&
#else
#define BC_BEGIN
#define BC_END
#define BC_INLINE
#define BC_CONST const
#define BC_OUT(T) out T
#define BC_INOUT(T) inout T
#endif

#endif
