// Blinn-Phong, shared by the impostor and the polygon (ground-truth) shaders so that their
// images differ only where the geometry differs.
#ifndef BOXCAST_SHADING_H
#define BOXCAST_SHADING_H

#include "glsl_cpp.h"

BC_BEGIN

BC_CONST float kSpecularPower = 32.0f;
BC_CONST float kSpecularStrength = 0.25f;

// n: surface normal (any length), to_eye / to_light: unit vectors from the surface point.
// Two-sided: a normal facing away from the eye is flipped.
BC_INLINE vec3 shadeBlinnPhong(vec3 n, vec3 to_eye, vec3 to_light, vec3 albedo, vec3 light_color,
                               float ambient) {
  vec3 nn = normalize(n);
  if (dot(nn, to_eye) < 0.0f) nn = -nn;
  float diffuse = max(dot(nn, to_light), 0.0f);
  vec3 half_vector = normalize(to_light + to_eye);
  float specular = diffuse > 0.0f ? pow(max(dot(nn, half_vector), 0.0f), kSpecularPower) : 0.0f;
  return albedo * (vec3(ambient) + light_color * diffuse) + light_color * (kSpecularStrength * specular);
}

BC_END

#endif
