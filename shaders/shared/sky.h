// The procedural sky (raytrace/environment.h, ProceduralSky): what a ray that leaves the scene sees
// when the scene names no environment image. One definition for the ray tracer and for the impostor
// effects that look past the volume (absorption), so that the two see the same light behind it.
#ifndef BOXCAST_SKY_H
#define BOXCAST_SKY_H

#include "glsl_cpp.h"

BC_BEGIN

// A horizon-to-zenith blue above, a darker ground below, continuous at the horizon; d any length
// (world, +y up).
BC_INLINE vec3 proceduralSkyRadiance(vec3 d) {
  vec3 horizon = vec3(0.75f, 0.8f, 0.85f);
  vec3 zenith = vec3(0.2f, 0.4f, 0.8f);
  vec3 ground = vec3(0.3f, 0.27f, 0.24f);
  float up = normalize(d).y;
  if (up >= 0.0f) return mix(horizon, zenith, sqrt(up));
  return mix(horizon, ground, sqrt(-up));
}

BC_END

#endif
