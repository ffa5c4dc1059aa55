// How light meets an object's surface and crosses its volume: what the effects `reflection`,
// `refraction` and `absorption` read (a scene pack's "material", docs/COMMANDS.md "Scene files"). The CPU ray
// tracer (raytrace/) is its first reader; the impostor effects will read the same fields.
#pragma once

#include <optional>

#include <glm/glm.hpp>

namespace boxcast {

struct Material {
  // Index of refraction of the volume (the outside is vacuum, 1): Snell's law at entry and exit.
  float ior = 1.5f;
  // Beer-Lambert: light of channel c travelling a distance d (world units) inside keeps
  // exp(-absorption_density * (1 - absorption_colour[c]) * d). The colour is the tint the volume
  // lets through (white: clear); the density is per world unit.
  glm::vec3 absorption_colour{1.0f};
  float absorption_density = 0.0f;
  // Reflectance at normal incidence (Schlick's F0); none: the dielectric's ((ior - 1) / (ior + 1))^2.
  std::optional<float> reflectivity;

  float normalReflectance() const {
    const float r = (ior - 1.0f) / (ior + 1.0f);
    return reflectivity.value_or(r * r);
  }
};

}  // namespace boxcast
