// A light of some angular size, sampled at a fixed set of directions: what soft shadows average.
// The scene's light (runtime/camera.h, Light: angular_radius, shadow_samples) is a disc of that
// angular radius about its direction. The GPU's self-shadowing searches toward each sample and the
// CPU ray tracer casts a shadow ray along each, so both average the very same directions and the
// tracer stays the impostor's ground truth in the penumbra too.
#ifndef BOXCAST_LIGHT_DISC_H
#define BOXCAST_LIGHT_DISC_H

#include "glsl_cpp.h"

BC_BEGIN

// Sample k of n over the disc of angular radius `radius` (radians) about the unit direction l:
// Vogel's spiral, sample k at the radius of equal area sqrt((k + 1/2) / n) and k golden angles
// around, so n samples cover the disc evenly for any n, with no random numbers to match between
// the two sides. n = 1 is l itself.
BC_INLINE vec3 lightDiscSample(vec3 l, float radius, int k, int n) {
  if (n <= 1) return l;
  vec3 helper = abs(l.y) < 0.99f ? vec3(0.0f, 1.0f, 0.0f) : vec3(1.0f, 0.0f, 0.0f);
  vec3 t = normalize(cross(l, helper));
  vec3 b = cross(l, t);
  float off = radius * sqrt((float(k) + 0.5f) / float(n));
  float around = 2.39996323f * float(k);  // the golden angle, pi (3 - sqrt(5))
  return normalize(l * cos(off) + (t * cos(around) + b * sin(around)) * sin(off));
}

BC_END

#endif
