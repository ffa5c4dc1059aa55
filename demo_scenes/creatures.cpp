#include "demo_scenes/creatures.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace boxcast {
namespace {

constexpr float kPi = 3.14159265358979f;

// Rings at u = 1/rings .. (rings-1)/rings of the points section(u, theta), theta around the ring
// counter-clockwise seen from the u = 1 end; poles at section(0, .) and section(1, .).
TriangleMesh loft(int rings, int segments, const std::function<glm::vec3(float u, float theta)>& section,
                  const std::function<glm::vec3(float u)>& colour) {
  TriangleMesh mesh;
  mesh.positions.push_back(section(0.0f, 0.0f));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s)
      mesh.positions.push_back(section(float(r) / float(rings), 2.0f * kPi * float(s) / float(segments)));
  const uint32_t last = uint32_t(mesh.positions.size());
  mesh.positions.push_back(section(1.0f, 0.0f));
  auto at = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) mesh.triangles.emplace_back(0u, at(1, s + 1), at(1, s));
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      mesh.triangles.emplace_back(at(r, s), at(r, s + 1), at(r + 1, s + 1));
      mesh.triangles.emplace_back(at(r, s), at(r + 1, s + 1), at(r + 1, s));
    }
  for (int s = 0; s < segments; ++s) mesh.triangles.emplace_back(last, at(rings - 1, s), at(rings - 1, s + 1));
  computeCornerNormals(mesh);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) mesh.corner_colors.push_back(colour(mesh.positions[t[k]].y));
  return mesh;
}

float smoothBump(float x, float centre, float half_width) {
  const float d = std::abs(x - centre) / half_width;
  return d >= 1.0f ? 0.0f : 0.5f * (1.0f + std::cos(kPi * d));
}

}  // namespace

TriangleMesh makeFish(int kind) {
  const float depth = kind == 1 ? 0.13f : 0.1f;  // half height of the body
  const glm::vec3 back = kind == 1 ? glm::vec3(0.75f, 0.45f, 0.2f) : glm::vec3(0.25f, 0.4f, 0.55f);
  const glm::vec3 belly = kind == 1 ? glm::vec3(0.95f, 0.85f, 0.6f) : glm::vec3(0.85f, 0.88f, 0.9f);
  // u runs from the snout (x = +0.5) to the tail (x = -0.5).
  auto section = [=](float u, float theta) {
    const float body = std::pow(std::max(std::sin(kPi * std::min(u / 0.85f, 1.0f)), 0.0f), 0.6f);
    const float peduncle = 0.12f * smoothBump(u, 0.85f, 0.1f);
    const float tail = u > 0.8f ? (u - 0.8f) / 0.2f : 0.0f;  // the tail fin grows to the end
    const float height = std::max({depth * body, depth * peduncle, 0.95f * depth * std::sqrt(tail)});
    const float width = std::max(0.085f * body, 0.012f * (u > 0.8f && u < 1.0f ? 1.0f : 0.0f));
    // Pectoral fins: the section reaches out sideways behind the head.
    const float c = std::cos(theta), sn = std::sin(theta);
    const float fin = 0.06f * smoothBump(u, 0.33f, 0.1f) * std::pow(std::abs(sn), 8.0f);
    const float end = u <= 0.0f || u >= 1.0f ? 0.0f : 1.0f;  // the poles
    // Swept towards -x, so the section turns the other way round to keep the winding outward.
    return glm::vec3(0.5f - u, end * height * c, -end * (width + fin) * sn);
  };
  auto colour = [=](float y) { return glm::mix(belly, back, std::clamp(0.5f + 4.0f * y, 0.0f, 1.0f)); };
  return loft(64, 32, section, colour);
}

TriangleMesh makeBird() {
  // u runs from the left wing tip (z = -0.5) to the right one (z = +0.5); the section is in x-y.
  auto section = [](float u, float theta) {
    const float z = u - 0.5f;
    const float body = smoothBump(z, 0.0f, 0.12f);
    const float wing = std::sqrt(std::max(0.0f, 1.0f - std::pow(std::abs(z) / 0.5f, 2.0f)));
    const float chord = 0.07f * wing + 0.2f * body;      // half length along x
    const float thickness = 0.012f * wing + 0.06f * body;  // half height
    const float forward = 0.04f * body;                   // the head leads the wings
    const float end = u <= 0.0f || u >= 1.0f ? 0.0f : 1.0f;
    return glm::vec3(end * (forward + chord * std::cos(theta)), end * thickness * std::sin(theta), z);
  };
  auto colour = [](float y) { return glm::mix(glm::vec3(0.9f), glm::vec3(0.35f, 0.35f, 0.4f), std::clamp(0.5f + 8.0f * y, 0.0f, 1.0f)); };
  return loft(64, 24, section, colour);
}

}  // namespace boxcast
