#include "demo_scenes/crystal.h"

#include <numbers>

#include "demo_scenes/split_mix.h"

namespace boxcast {

TriangleMesh makeCrystal(uint32_t seed) {
  SplitMix64 random{0xC2757A1ull + uint64_t(seed) * 0x9E3779B97F4A7C15ull};
  const float half_length = float(random.uniform(0.55, 0.8));
  TriangleMesh mesh;
  // 0: the bottom tip; 1..6 the bottom ring; 7..12 the top ring; 13 the top tip. The two rings
  // share their angles and radii, so each side is one flat quad.
  mesh.positions.push_back({0.0f, -half_length - float(random.uniform(0.2, 0.35)), 0.0f});
  float angle[6], radius[6];
  for (int i = 0; i < 6; ++i) {
    angle[i] = float((double(i) + random.uniform(-0.12, 0.12)) * std::numbers::pi / 3.0);
    radius[i] = float(random.uniform(0.3, 0.38));
  }
  for (const float y : {-half_length, half_length})
    for (int i = 0; i < 6; ++i) mesh.positions.push_back({radius[i] * std::cos(angle[i]), y, radius[i] * std::sin(angle[i])});
  mesh.positions.push_back({0.0f, half_length + float(random.uniform(0.25, 0.45)), 0.0f});
  const auto bottom = [](int i) { return uint32_t(1 + (i % 6)); };
  const auto top = [](int i) { return uint32_t(7 + (i % 6)); };
  // The ring's angles increase from +x towards +z: seen from above (+y) that is clockwise, so an
  // outward triangle on the top goes tip -> i + 1 -> i, and on a side bottom i -> top i -> top i + 1.
  for (int i = 0; i < 6; ++i) {
    mesh.triangles.push_back({0u, bottom(i), bottom(i + 1)});
    mesh.triangles.push_back({bottom(i), top(i), top(i + 1)});
    mesh.triangles.push_back({bottom(i), top(i + 1), bottom(i + 1)});
    mesh.triangles.push_back({13u, top(i + 1), top(i)});
  }
  // Neighbouring facets meet at 30 degrees and more: no smoothing across any of them.
  computeCornerNormals(mesh, 1.0f);
  return mesh;
}

}  // namespace boxcast
