#include "core/volume_sphere.h"

#include <algorithm>
#include <cmath>

namespace boxcast {

VolumeSphere boxVolumeSphere(const Box& box) { return {box.centre(), 0.5f * box.diagonal()}; }

VolumeSphere planarVolumeSphere(const PlanarLayers& layers, const Box& box, const TileGrid* tiles) {
  const int r = layers.resolution, pairs = layers.layer_count / 2;
  if (r <= 0 || pairs <= 0 || layers.depth.size() < layers.texelCount() * size_t(layers.layer_count))
    return boxVolumeSphere(box);
  if (tiles && (tiles->tile_resolution <= 0 || tiles->pitch() <= 0)) return boxVolumeSphere(box);
  // Texel i's coordinate across its frame's tile (the whole texture when still), 0..1.
  const float tile_texels = tiles ? float(tiles->tile_resolution) : float(r);
  auto across = [&](int i) {
    if (!tiles) return (float(i) + 0.5f) / float(r);
    const int inside = i % tiles->pitch() - tiles->gutter;
    return std::clamp((float(inside) + 0.5f) / tile_texels, 0.0f, 1.0f);
  };
  // The points' bounds first, whose centre the sphere takes; then the farthest point from it.
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  auto eachPoint = [&](auto&& visit) {
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i)
        for (int k = 0; k < pairs; ++k) {
          const float entry = layers.depth[layers.index(i, j, 2 * k)];
          const float exit = layers.depth[layers.index(i, j, 2 * k + 1)];
          if (!(entry <= exit)) continue;  // an empty pair, stored inverted
          const glm::vec2 uv(across(i), across(j));
          for (float d : {entry, exit}) visit(box.min + fromLayerSpace(glm::vec3(uv, d), layers.axis) * box.size());
        }
  };
  eachPoint([&](const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  });
  if (!(lo.x <= hi.x)) return {box.centre(), 0.0f};
  VolumeSphere s{0.5f * (lo + hi), 0.0f};
  eachPoint([&](const glm::vec3& p) { s.radius = std::max(s.radius, glm::length(p - s.centre)); });
  // Two texels across u and v, in model units.
  const glm::vec3 texel = fromLayerSpace(glm::vec3(1.0f, 1.0f, 0.0f), layers.axis) * box.size() / tile_texels;
  s.radius += 2.0f * glm::length(texel);
  return s;
}

VolumeSphere cubeVolumeSphere(const CubeLayers& cube) {
  float farthest = 0.0f;
  for (const PlanarLayers& face : cube.faces)
    for (size_t t = 0; t + 1 < face.depth.size(); t += 2)
      if (face.depth[t] <= face.depth[t + 1]) farthest = std::max(farthest, face.depth[t + 1]);
  // Layers are distances in units of the cube's radius (cube_raycast.h); a thousandth more keeps a
  // hit on the farthest texel inside for the shader's rounding.
  return {cube.centre, farthest * cube.radius * 1.001f};
}

}  // namespace boxcast
