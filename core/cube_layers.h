// Cube-map spherical depth layers (Risser, "True Impostors", the cube-map variant of the layered
// volume): from a centre point, rays leave through the texels of six faces and each texel stores
// the distances, normalised by the bounding radius, at which its ray crosses the surface.
//
// Faces are in Vulkan/OpenGL cube order +X, -X, +Y, -Y, +Z, -Z with the OpenGL face (s, t)
// convention; shaders/shared/cube_raycast.h maps directions to (face, uv) and back. Texel (i, j) of
// a face is centred at uv ((i+0.5)/R, (j+0.5)/R).
//
// Layers are (entry, exit) pairs of radial distance r / radius in [0,1], exactly like the planar
// pairs (planar_layers.h): inside when entry_k <= r <= exit_k; empty pairs inverted, mirrored next
// to covered texels of the same face. When the centre lies inside the mesh the first pair starts
// at 0 (the ray begins inside); when it lies outside (the hole of a torus) the first crossing is an
// entry. The inside test is therefore right in both cases.
#pragma once

#include <array>

#include "core/planar_layers.h"

namespace boxcast {

inline constexpr int kCubeFaces = 6;

struct CubeLayers {
  glm::vec3 centre{0.0f};  // model units: where every bake ray starts
  float radius = 1.0f;     // model units: distance from centre to the farthest box corner
  int resolution = 0;      // texels along each side of each face
  int layer_count = 4;     // depth layers per texel (even); 4 = one RGBA texel
  // faces[f] in face order; each face's `axis` is unused. All faces share resolution/layer_count.
  std::array<PlanarLayers, kCubeFaces> faces;
};

}  // namespace boxcast
