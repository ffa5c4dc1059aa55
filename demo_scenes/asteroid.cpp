// Asteroid mesh: icosphere by midpoint subdivision of an icosahedron (vertices shared through an
// edge-midpoint cache), displaced radially by fractal gradient noise (Perlin, "Improving Noise",
// SIGGRAPH 2002: quintic fade, 12 edge gradients, hashed lattice instead of a permutation table)
// plus bowl-and-rim craters built with polynomial smooth min/max (Quilez, "smooth minimum").
//
// Why it cannot self-intersect: vertex i sits at r_i * d_i with r_i > 0 and d_i the icosphere
// direction, so each triangle's central projection is its spherical triangle, and those tile the
// sphere once. det[v0, v1, v2] = r0 r1 r2 det[d0, d1, d2] > 0 keeps every face wound outward.
#include "demo_scenes/asteroid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace boxcast {
namespace {

constexpr float kMaxDisplacement = 0.35f;  // fraction of the unit radius

uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

float uniform(uint64_t& state, float lo, float hi) {
  return lo + (hi - lo) * float(splitMix64(state) >> 40) * (1.0f / 16777216.0f);
}

// Integer hash of a lattice point (Wellons' lowbias32 finaliser).
uint32_t hashLattice(int x, int y, int z, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B9u ^ uint32_t(x) * 0x85EBCA6Bu ^ uint32_t(y) * 0xC2B2AE35u ^
               uint32_t(z) * 0x27D4EB2Fu;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

float latticeDot(int x, int y, int z, uint32_t seed, const glm::vec3& offset) {
  static constexpr float kGradients[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                                              {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                              {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  const float* g = kGradients[hashLattice(x, y, z, seed) % 12];
  return g[0] * offset.x + g[1] * offset.y + g[2] * offset.z;
}

// Gradient noise, roughly in [-1, 1], smooth (C2) everywhere.
float gradientNoise(const glm::vec3& p, uint32_t seed) {
  const glm::vec3 cell = glm::floor(p);
  const glm::vec3 f = p - cell;
  const glm::vec3 u = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
  const int x = int(cell.x), y = int(cell.y), z = int(cell.z);
  float corners[8];
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o(c & 1, (c >> 1) & 1, c >> 2);
    corners[c] = latticeDot(x + o.x, y + o.y, z + o.z, seed, f - glm::vec3(o));
  }
  const float x00 = glm::mix(corners[0], corners[1], u.x), x10 = glm::mix(corners[2], corners[3], u.x);
  const float x01 = glm::mix(corners[4], corners[5], u.x), x11 = glm::mix(corners[6], corners[7], u.x);
  return glm::mix(glm::mix(x00, x10, u.y), glm::mix(x01, x11, u.y), u.z);
}

// Fractal sum: each octave doubles the frequency and halves the amplitude.
float fractalNoise(const glm::vec3& p, int octaves, uint32_t seed) {
  float sum = 0.0f, amplitude = 1.0f, frequency = 1.0f;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * gradientNoise(p * frequency, seed + 7919u * uint32_t(o));
    amplitude *= 0.5f;
    frequency *= 2.0f;
  }
  return sum;
}

float smoothMin(float a, float b, float k) {
  const float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  return glm::mix(b, a, h) - k * h * (1.0f - h);
}

struct Crater {
  glm::vec3 centre;     // unit direction
  float angle;          // angular radius (rad)
  float depth;          // bowl depth (fraction of the unit radius)
};

// Profile over t = angle from centre / crater angle: parabolic bowl (t^2 - 1) with a flat floor,
// meeting a raised rim that fades out by t = 1 + rim width; zero outside.
float craterHeight(const Crater& crater, const glm::vec3& direction) {
  constexpr float kFloor = -0.6f, kRimWidth = 0.7f, kRimSteepness = 0.45f, kSmoothness = 0.15f;
  const float t = std::acos(std::clamp(glm::dot(direction, crater.centre), -1.0f, 1.0f)) /
                  crater.angle;
  const float cavity = t * t - 1.0f;
  const float rim_x = std::min(t - 1.0f - kRimWidth, 0.0f);
  const float rim = kRimSteepness * rim_x * rim_x;
  const float bowl = -smoothMin(-cavity, -kFloor, kSmoothness);  // smooth max with the floor
  return crater.depth * smoothMin(bowl, rim, kSmoothness);
}

struct Icosphere {
  std::vector<glm::vec3> directions;
  std::vector<glm::uvec3> triangles;
};

Icosphere makeIcosphere(int subdivisions) {
  const float g = (1.0f + std::sqrt(5.0f)) * 0.5f;  // golden ratio
  Icosphere sphere;
  sphere.directions = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                       {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (glm::vec3& d : sphere.directions) d = glm::normalize(d);
  sphere.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  std::unordered_map<uint64_t, uint32_t> midpoints;
  for (int s = 0; s < subdivisions; ++s) {
    midpoints.clear();
    midpoints.reserve(sphere.triangles.size() * 3 / 2);
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const uint64_t edge = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = midpoints.try_emplace(edge, uint32_t(sphere.directions.size()));
      if (inserted) {
        sphere.directions.push_back(
            glm::normalize(sphere.directions[a] + sphere.directions[b]));
      }
      return it->second;
    };
    std::vector<glm::uvec3> finer;
    finer.reserve(sphere.triangles.size() * 4);
    for (const glm::uvec3& t : sphere.triangles) {
      const uint32_t ab = midpoint(t.x, t.y), bc = midpoint(t.y, t.z), ca = midpoint(t.z, t.x);
      finer.insert(finer.end(), {{t.x, ab, ca}, {t.y, bc, ab}, {t.z, ca, bc}, {ab, bc, ca}});
    }
    sphere.triangles = std::move(finer);
  }
  return sphere;
}

}  // namespace

TriangleMesh makeAsteroid(uint32_t seed, int subdivisions) {
  Icosphere sphere = makeIcosphere(std::clamp(subdivisions, 0, 7));

  uint64_t state = 0xA57E401Dull ^ (uint64_t(seed) << 32);
  const uint32_t noise_seed = uint32_t(splitMix64(state));
  // A per-seed offset into the noise field, so seeds differ even where the lattice hashes repeat.
  const glm::vec3 offset(uniform(state, -50, 50), uniform(state, -50, 50), uniform(state, -50, 50));
  std::array<Crater, 4> craters;
  const int crater_count = 2 + int(splitMix64(state) % 3);
  for (int c = 0; c < crater_count; ++c) {
    const float z = uniform(state, -1, 1), phi = uniform(state, 0, 6.2831853f);
    const float ring = std::sqrt(1.0f - z * z);
    craters[c] = {glm::vec3(ring * std::cos(phi), z, ring * std::sin(phi)),
                  uniform(state, 0.25f, 0.6f), uniform(state, 0.12f, 0.2f)};
  }

  TriangleMesh mesh;
  mesh.positions.reserve(sphere.directions.size());
  for (const glm::vec3& d : sphere.directions) {
    // Large lumps give the potato shape, finer octaves the rock; amplitudes chosen so the sum
    // rarely nears the clamp.
    float displacement = 0.3f * fractalNoise(d * 1.1f + offset, 2, noise_seed) +
                         0.06f * fractalNoise(d * 3.5f + offset, 4, noise_seed ^ 0x5EEDu);
    for (int c = 0; c < crater_count; ++c) displacement += craterHeight(craters[c], d);
    // Soft clamp: smooth, odd, and strictly inside +-kMaxDisplacement.
    displacement = kMaxDisplacement * std::tanh(displacement / kMaxDisplacement);
    mesh.positions.push_back(d * (1.0f + displacement));
  }
  mesh.triangles = std::move(sphere.triangles);
  computeCornerNormals(mesh);
  return mesh;
}

}  // namespace boxcast
