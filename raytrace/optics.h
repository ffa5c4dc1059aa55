// The optics the ray tracer applies at a surface and inside a volume, as free functions so that
// tests can hold each to its formula: mirror reflection, Snell refraction with total internal
// reflection, Schlick's Fresnel approximation (Schlick, "An Inexpensive BRDF Model for
// Physically-based Rendering", 1994) and Beer-Lambert attenuation.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "core/material.h"

namespace boxcast {

// d reflected about the unit normal n (either side): d - 2 (d.n) n.
inline glm::vec3 reflectDirection(glm::vec3 d, glm::vec3 n) { return d - 2.0f * glm::dot(d, n) * n; }

// d (unit) refracted through a surface of unit normal n facing against d (dot(d, n) <= 0), from a
// medium of index n1 into one of index n2 (eta = n1 / n2). False on total internal reflection.
inline bool refractDirection(glm::vec3 d, glm::vec3 n, float eta, glm::vec3& out) {
  const float cos_i = -glm::dot(d, n);
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t > 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  out = glm::normalize(eta * d + (eta * cos_i - cos_t) * n);
  return true;
}

// Schlick's reflectance for the cosine of the angle on the optically thinner side (the incident
// angle entering a denser medium, the transmitted angle leaving it).
inline float schlickReflectance(float cos_theta, float f0) {
  const float m = 1.0f - std::clamp(cos_theta, 0.0f, 1.0f);
  return f0 + (1.0f - f0) * (m * m) * (m * m) * m;
}

// The fraction of each channel that survives `distance` inside the material.
inline glm::vec3 beerLambert(const Material& m, float distance) {
  return glm::exp(-m.absorption_density * (glm::vec3(1.0f) - m.absorption_colour) * distance);
}

}  // namespace boxcast
