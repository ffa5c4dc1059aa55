// Instance transforms shared by the shaders and the CPU side: unit quaternions (x, y, z, w).
#ifndef BOXCAST_TRANSFORM_H
#define BOXCAST_TRANSFORM_H

#include "glsl_cpp.h"

BC_BEGIN

// v rotated by the unit quaternion q (the two-cross-product form).
BC_INLINE vec3 rotateByQuat(vec4 q, vec3 v) {
  vec3 u = vec3(q.x, q.y, q.z);
  vec3 t = 2.0f * cross(u, v);
  return v + q.w * t + cross(u, t);
}

BC_INLINE vec4 conjugateQuat(vec4 q) { return vec4(-q.x, -q.y, -q.z, q.w); }

// World point to the box coordinates of an instance: [0,1]^3 inside its box.
BC_INLINE vec3 worldToBox(vec3 p, vec3 position, vec4 rotation, vec3 scale, vec3 box_min,
                          vec3 box_size) {
  vec3 model = rotateByQuat(conjugateQuat(rotation), p - position) / scale;
  return (model - box_min) / box_size;
}

// A world direction in the box coordinates of an instance (worldToBox's linear part). Taken as
// worldToBox(eye + d) - worldToBox(eye) it loses the digits eye + d rounds off: a pixel's ray
// from an eye thousands of units away would point a pixel astray.
BC_INLINE vec3 directionToBox(vec3 d, vec4 rotation, vec3 scale, vec3 box_size) {
  return rotateByQuat(conjugateQuat(rotation), d) / scale / box_size;
}

// Model-space normal to world space under rotation and non-uniform scale (inverse transpose).
BC_INLINE vec3 normalToWorld(vec3 n, vec4 rotation, vec3 scale) {
  return normalize(rotateByQuat(rotation, n / scale));
}

BC_END

#endif
