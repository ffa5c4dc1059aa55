// Planar multi-layer heightfield (Policarpo & Oliveira, "Relief Mapping of Non-Height-Field
// Surface Details"; Risser, "Rendering 3D Volumes Using Per-Pixel Displacement Mapping").
//
// Rays are cast through the box along +axis. Texture coordinates (u, v) are the box coordinates of
// the two other axes in cyclic order: u = axis+1, v = axis+2 (mod 3); the depth is the box
// coordinate along the axis, in [0,1]. Texel (i, j) is centred at ((i+0.5)/R, (j+0.5)/R).
//
// Layers come in pairs (2k, 2k+1) = (entry, exit) depth of the k-th interval of the ray inside the
// mesh, near to far. A point at depth d is inside when entry_k <= d <= exit_k for some k. A pair
// with no interval is stored *inverted* (entry > exit): next to a covered texel it mirrors that
// texel's interval about its middle, so bilinear filtering closes the interval exactly half-way
// between the two texel centres (a clean silhouette instead of a smear to the far face); elsewhere
// it holds (1, 0). Either way the inside test fails for every d.
//
// The same grid type holds one face of a cube map (cube_layers.h; `axis` is then unused) and, for
// animations, a whole atlas of frame tiles (pack.h, TileGrid).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

inline constexpr uint8_t kCapFlag = 255;  // PlanarLayers::cap of a layer that is wholly a cap

// Box coordinates of layer-space point (u, v, depth) of a bake along `axis`: u and v are the two
// other axes in cyclic order (the shaders' fromLayerSpace, shaders/shared/raycast.h).
inline glm::vec3 fromLayerSpace(const glm::vec3& s, int axis) {
  if (axis == 0) return {s.z, s.x, s.y};
  if (axis == 1) return {s.y, s.z, s.x};
  return s;
}

struct PlanarLayers {
  int axis = 2;          // 0 = x, 1 = y, 2 = z: the direction the bake rays travel
  int resolution = 0;    // texels along u and along v
  int layer_count = 4;   // depth layers per texel, even; 4 fills one RGBA texture
  // depth[(j * resolution + i) * layer_count + l], box coordinate along the axis
  std::vector<float> depth;
  // normal[(j * resolution + i) * layer_count + l], unit model-space normal at that layer's
  // surface; (0,0,0) where a layer is empty and has no covered neighbour.
  std::vector<glm::vec3> normal;
  // albedo[(j * resolution + i) * layer_count + l], RGB in [0,1] at that layer's surface. Optional:
  // empty when the grid was made without colour (writePack then fills kDefaultAlbedo grey).
  std::vector<glm::vec3> albedo;
  // cap[(j * resolution + i) * layer_count + l]: how much of that layer's boundary lies on no mesh
  // surface (an open mesh's cap over a hole: baker/ray_scene.h), 0 (a surface) to kCapFlag (a cap);
  // in between at a hole's rim, the share of the texel's footprint that is cap. The runtime's search
  // passes through a boundary where the filtered flag is at least half (raycast.h, "Caps").
  // Empty where no layer is a cap (every closed mesh), and on the mip levels, which no search reads.
  std::vector<uint8_t> cap;
  // Mip levels 1, 2, ... (this object is level 0), built by buildLayerMips (layer_mips.h). Empty
  // until built; writePack builds them when missing and readPack always loads them.
  std::vector<PlanarLayers> mips;

  size_t index(int i, int j, int layer) const {
    return (static_cast<size_t>(j) * resolution + i) * layer_count + layer;
  }
  size_t texelCount() const { return static_cast<size_t>(resolution) * resolution; }
};

}  // namespace boxcast
