// SplitMix64 (Steele, Lea & Flood, "Fast Splittable Pseudorandom Number Generators", 2014): the
// simulations' random numbers, the same on every standard library, unlike the <random>
// distributions, so a seed fixes a scene everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/glm.hpp>

namespace boxcast {

struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1p-53; }
  glm::dvec3 unitVector() {  // uniform on the sphere (Archimedes: z uniform in [-1, 1])
    const double z = uniform(-1, 1), phi = uniform(0, 2.0 * std::numbers::pi), ring = std::sqrt(1 - z * z);
    return {ring * std::cos(phi), z, ring * std::sin(phi)};
  }
};

}  // namespace boxcast
