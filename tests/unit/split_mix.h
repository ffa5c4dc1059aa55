// The seeded generator of the property tests: splitmix64 (Steele, Lea & Flood, "Fast splittable
// pseudorandom number generators", OOPSLA 2014), one independent, reproducible stream per seed
// (the tests seed one per ray index, so the rays are the same whatever the thread).
#pragma once

#include <cstdint>

namespace boxcast::test {

struct SplitMix64 {
  explicit SplitMix64(uint64_t seed) : state(seed) {}

  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), from the top 53 bits.
  double unit() { return double(next() >> 11) * 0x1.0p-53; }

  uint64_t state;
};

}  // namespace boxcast::test
