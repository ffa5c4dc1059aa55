// Property tests of the search methods in shaders/shared/raycast.h and cube_raycast.h (the code
// the fragment shader compiles), against the exact intersection of each ray with the layer volume
// the impostor represents: the bilinear reconstruction of the half-float layers.
//
// The exact intersection of a ray is found by a dense march (every 1/8 texel of the ray's length
// in texels, at least 2048 samples) and 40 bisections. It can miss an interval thinner than its
// spacing; the checks below therefore only use it where its interval is "thick" (at least half a
// texel long), and check every hit on its own by re-sampling it (a hit must be inside the volume).
//
// Checked, per method, on seeded random rays (from outside, from inside the box, exactly along an
// axis, and within 1e-4 of an axis, where a ray's texel travel is almost zero in one direction):
//   * linear_binary through castPlanarImpostorSearch / castCubeImpostorSearch is bit for bit
//     castPlanarImpostor / castCubeImpostor (one code path for the default);
//   * every hit of every method is finite and inside the volume: its depth lies between the entry
//     and the exit of one sampled layer pair (insideLayerPairs below, written from DESIGN.md's
//     definition and not with raycast.h's insideMargin, which the searches themselves evaluate,
//     so that a wrong margin cannot pass its own check), at the skip's root within 1e-4 (float
//     precision where a layer is steep);
//   * the secant (ITP) methods land orders of magnitude closer to the exact entry than the same
//     number of bisections in the median, and no more than ITP's bound (2x) behind in the tail;
//   * the skip pyramid bounds every bilinear sample: random points inside the volume lie inside
//     the bound of every level's cell that holds them (no false skip is possible);
//   * minmax_skip: no miss of a thick interval and the exact entry to float precision (uncapped);
//     with a 48-step budget almost no ray falls back to the march.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "cube_raycast.h"
#include "demo_scenes/shapes.h"
#include "raycast.h"
#include "split_mix.h"

namespace boxcast {
namespace {

constexpr uint64_t kSeed = 0x5ea4c4b1ull;

// splitmix64 (split_mix.h), in floats.
struct Random : test::SplitMix64 {
  using SplitMix64::SplitMix64;
  float uniform() { return float(unit()); }
  glm::vec3 inUnitBox() { return {uniform(), uniform(), uniform()}; }
  glm::vec3 direction() {
    const float z = 2.0f * uniform() - 1.0f, phi = 6.2831853f * uniform();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

std::vector<glm::vec4> halfTexels(const PlanarLayers& layers) {
  std::vector<glm::vec4> texels(layers.texelCount());
  for (size_t t = 0; t < texels.size(); ++t) {
    const float* d = &layers.depth[t * size_t(layers.layer_count)];
    texels[t] = glm::unpackHalf4x16(glm::packHalf4x16(glm::vec4(d[0], d[1], d[2], d[3])));
  }
  return texels;
}

// DESIGN.md's inside test, independently of raycast.h: depth d lies between layer 2k and 2k+1 for
// some k, each end widened by `tolerance`.
bool insideLayerPairs(const glm::vec4& layers, float d, float tolerance) {
  return (d >= layers[0] - tolerance && d <= layers[1] + tolerance) ||
         (d >= layers[2] - tolerance && d <= layers[3] + tolerance);
}

// A ray as the rasteriser hands it to the shader: eye and back-face point in box coordinates.
struct BoxRay {
  glm::vec3 eye, back;
};

bool makeRay(Random& rng, BoxRay& ray) {
  const int kind = int(rng.next() % 10);
  glm::vec3 eye, dir;
  if (kind < 6) {  // from outside, towards a point of the box
    eye = glm::vec3(0.5f) + rng.direction() * (1.0f + 1.5f * rng.uniform());
    dir = rng.inUnitBox() - eye;
  } else if (kind < 7) {  // camera inside the box
    eye = rng.inUnitBox();
    dir = rng.direction();
  } else {  // along an axis: exactly (two zero components), or within 1e-4 of it
    const int a = int(rng.next() % 3);
    const float sign = (rng.next() & 1) ? 1.0f : -1.0f;
    eye = rng.inUnitBox();
    eye[a] = 0.5f - 2.0f * sign;
    dir = glm::vec3(0.0f);
    dir[a] = sign;
    if (kind >= 9) {
      dir[(a + 1) % 3] = 1e-4f * (2.0f * rng.uniform() - 1.0f);
      dir[(a + 2) % 3] = 1e-4f * (2.0f * rng.uniform() - 1.0f);
    }
  }
  const float t_in = shader::boxEntryT(eye, dir), t_out = shader::boxExitT(eye, dir);
  if (!(t_out > t_in + 1e-4f)) return false;
  ray = {eye, eye + t_out * dir};
  return true;
}

// The exact first entry into the reconstructed volume along a -> b (t in [0,1]), by a dense march
// and bisection, and how long the inside interval that starts there is (t units).
struct Exact {
  bool hit = false;
  float t = 1.0f, interval = 0.0f;
};

template <typename Margin>
Exact exactEntry(const Margin& margin, float length_texels) {
  Exact e;
  const int n = std::max(2048, int(std::ceil(length_texels * 8.0f)));
  float t_prev = 0.0f;
  for (int i = 0; i <= n; ++i) {
    const float t = float(i) / float(n);
    if (margin(t) >= 0.0f) {
      float lo = t_prev, hi = t;
      if (i > 0)
        for (int k = 0; k < 40; ++k) {
          const float mid = 0.5f * (lo + hi);
          (margin(mid) >= 0.0f ? hi : lo) = mid;
        }
      e.hit = true;
      e.t = i == 0 ? 0.0f : hi;
      int j = i;
      while (j < n && margin(float(j + 1) / float(n)) >= 0.0f) ++j;
      e.interval = float(j) / float(n) - e.t;
      return e;
    }
    t_prev = t;
  }
  return e;
}

// Runs `body(index)` for `count` indices on every core.
void parallelFor(uint64_t count, const std::function<void(uint64_t, unsigned)>& body, unsigned threads) {
  std::atomic<uint64_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (uint64_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) body(i, t);
    });
  for (std::thread& t : pool) t.join();
}

unsigned threadCount() { return std::max(2u, std::thread::hardware_concurrency()); }

struct PlanarCase {
  std::string name;
  PlanarBakeResult bake;
  std::vector<glm::vec4> texels;
  shader::LayerTexture tex;
  shader::LayerPyramid pyramid;
};

PlanarCase makePlanarCase(const std::string& name, const TriangleMesh& mesh, int resolution) {
  PlanarCase c;
  c.name = name;
  PlanarBakeSettings settings;
  settings.resolution = resolution;
  c.bake = bakePlanar(mesh, settings);
  c.texels = halfTexels(c.bake.layers);
  c.tex = {resolution, resolution, c.texels.data()};
  c.pyramid = shader::buildLayerPyramid(c.tex);
  return c;
}

std::vector<PlanarCase>& planarCases() {
  static std::vector<PlanarCase> cases = [] {
    std::vector<PlanarCase> v;
    v.push_back(makePlanarCase("sphere", makeSphere(1.0f, 96), 64));
    v.push_back(makePlanarCase("torus", makeTorus(1.0f, 0.4f, 96, 48), 128));
    v.push_back(makePlanarCase("cube", makeCube(1.5f), 96));
    return v;
  }();
  return cases;
}

// Layer-space segment of a ray, as castPlanarImpostorSearch marches it (t0 = box entry).
struct Segment {
  bool valid = false;
  float t0 = 0.0f;
  glm::vec3 a, b;
};

Segment layerSegment(const BoxRay& ray, int axis) {
  Segment s;
  s.t0 = shader::impostorEntryT(ray.eye, ray.back, 0.0f);
  if (s.t0 >= 1.0f) return s;
  s.valid = true;
  s.a = shader::toLayerSpace(ray.eye + s.t0 * (ray.back - ray.eye), axis);
  s.b = shader::toLayerSpace(ray.back, axis);
  return s;
}

double percentileOf(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

TEST(SearchMethods, LinearBinaryThroughTheMethodSwitchIsTheOriginalMarchBitForBit) {
  for (const PlanarCase& c : planarCases()) {
    std::atomic<uint64_t> differ{0}, hits{0};
    parallelFor(
        100000,
        [&](uint64_t i, unsigned) {
          Random rng{kSeed ^ (i * 0xd1342543de82ef95ull)};
          BoxRay ray;
          if (!makeRay(rng, ray)) return;
          const int axis = c.bake.layers.axis;
          const shader::PlanarHit x = shader::castPlanarImpostor(c.tex, ray.eye, ray.back, 0.0f, axis, 10, 8);
          const shader::PlanarHit y = shader::castPlanarImpostorSearch(
              c.tex, c.pyramid, glm::vec4(1, 1, 0, 0), ray.eye, ray.back, 0.0f, axis, shader::kSearchLinearBinary, 10, 8, 0.0f, glm::vec3(1.0f));
          hits += x.hit;
          differ += x.hit != y.hit || x.t != y.t || x.layer != y.layer || x.point != y.point;
        },
        threadCount());
    EXPECT_EQ(differ.load(), 0u) << c.name;
    EXPECT_GT(hits.load(), 10000u) << c.name;
  }
}

TEST(SearchMethods, CubeLinearBinaryThroughTheMethodSwitchIsTheOriginalMarchBitForBit) {
  CubeBakeSettings settings;
  settings.resolution = 64;
  const TriangleMesh mesh = makeTorus(1.0f, 0.4f, 64, 32);
  const Box box = paddedBox(mesh, 64);
  const CubeBakeResult bake = bakeCube(mesh, settings, box);
  std::vector<std::vector<glm::vec4>> faces;
  shader::CubeLayerTexture cube;
  for (int f = 0; f < 6; ++f) faces.push_back(halfTexels(bake.cube.faces[size_t(f)]));
  for (int f = 0; f < 6; ++f) cube.faces[f] = {64, 64, faces[size_t(f)].data()};
  const glm::vec3 centre = box.toUnit(bake.cube.centre);
  const glm::vec3 scale = box.size() / bake.cube.radius;
  std::atomic<uint64_t> differ{0}, hits{0}, skip_differs{0};
  parallelFor(
      50000,
      [&](uint64_t i, unsigned) {
        Random rng{kSeed ^ (i * 0x9e3779b97f4a7c15ull)};
        BoxRay ray;
        if (!makeRay(rng, ray)) return;
        const glm::vec4 tile(1, 1, 0, 0);
        const shader::CubeHit x = shader::castCubeImpostor(cube, tile, centre, scale, ray.eye, ray.back, 0.0f, 10, 8);
        const shader::CubeHit y = shader::castCubeImpostorSearch(cube, tile, centre, scale, ray.eye, ray.back, 0.0f,
                                                                 shader::kSearchLinearBinary, 10, 8, 0.0f, glm::vec3(1.0f));
        hits += x.hit;
        differ += x.hit != y.hit || x.t != y.t || x.layer != y.layer || x.point != y.point;
        // The documented cube fallback of the skip: adaptive secant, kSkipFallbackSteps.
        const shader::CubeHit s = shader::castCubeImpostorSearch(cube, tile, centre, scale, ray.eye, ray.back, 0.0f,
                                                                 shader::kSearchMinMaxSkip, 3, 6, 0.0f, glm::vec3(1.0f));
        const shader::CubeHit f = shader::castCubeImpostorSearch(cube, tile, centre, scale, ray.eye, ray.back, 0.0f,
                                                                 shader::kSearchAdaptiveSecant, shader::kSkipFallbackSteps, 6, 0.0f, glm::vec3(1.0f));
        skip_differs += s.hit != f.hit || s.t != f.t;
      },
      threadCount());
  EXPECT_EQ(differ.load(), 0u);
  EXPECT_EQ(skip_differs.load(), 0u);
  EXPECT_GT(hits.load(), 5000u);
}

TEST(SearchMethods, AdaptiveStepCountKeepsTheTexelSpacingOnLongRays) {
  // linear_steps up to one box side (R texels), then R / linear_steps texels a step.
  EXPECT_EQ(shader::adaptiveStepCount(256.0f, 256.0f, 10), 10);
  EXPECT_EQ(shader::adaptiveStepCount(128.0f, 256.0f, 10), 10);  // short rays keep the fixed count
  EXPECT_EQ(shader::adaptiveStepCount(0.0f, 256.0f, 10), 10);
  EXPECT_EQ(shader::adaptiveStepCount(282.0f, 256.0f, 10), 12);  // rounded up: never coarser
  EXPECT_EQ(shader::adaptiveStepCount(443.4f, 256.0f, 10), 18);  // the diagonal, sqrt(3) sides
  EXPECT_EQ(shader::adaptiveStepCount(1e9f, 256.0f, 10), 20);    // capped at twice the budget
}

TEST(SearchMethods, SkipPyramidBoundsEveryBilinearSample) {
  for (const PlanarCase& c : planarCases()) {
    const int r = c.tex.width;
    ASSERT_GE(shader::pyramidLevels(c.pyramid), 3) << c.name;
    std::atomic<uint64_t> violations{0}, inside{0};
    parallelFor(
        400000,
        [&](uint64_t i, unsigned) {
          Random rng{kSeed ^ (i * 0xa0761d6478bd642full)};
          // Any sample position, half a texel past the borders included (the sampler clamps).
          const glm::vec2 uv(rng.uniform() * (1.0f + 1.0f / float(r)) - 0.5f / float(r),
                             rng.uniform() * (1.0f + 1.0f / float(r)) - 0.5f / float(r));
          const glm::vec4 layers = shader::sampleLayers(c.tex, uv);
          for (int k = 0; k < 2; ++k) {
            if (!(layers[2 * k] <= layers[2 * k + 1])) continue;
            const float d = glm::mix(layers[2 * k], layers[2 * k + 1], rng.uniform());
            if (!insideLayerPairs(layers, d, 0.0f)) continue;
            ++inside;
            const glm::vec2 x = uv * float(r) - 0.5f;
            for (int level = 1; level < shader::pyramidLevels(c.pyramid); ++level) {
              const float size = float(1 << level);
              const glm::ivec2 n = shader::pyramidSize(c.pyramid, level);
              const glm::ivec2 cell = glm::clamp(glm::ivec2(glm::floor(x / size)), glm::ivec2(0), n - 1);
              const glm::vec4 b = shader::fetchPyramid(c.pyramid, cell, level);
              if (!(d >= b[2 * k] && d <= b[2 * k + 1])) ++violations;
            }
          }
        },
        threadCount());
    EXPECT_EQ(violations.load(), 0u) << c.name;
    EXPECT_GT(inside.load(), 50000u) << c.name;
    // And the bound has teeth: part of level 1 is empty, so skippable (4 % for the cube, which
    // fills its box; over a fifth for the sphere and torus), and every non-empty bound is a real
    // interval within the box's depth range.
    size_t empty = 0, outside = 0;
    for (const glm::vec4& b : c.pyramid.levels[1]) {
      empty += b.x > b.y && b.z > b.w;
      outside += b.x <= b.y && !(b.x >= -1e-3f && b.y <= 1.001f);
    }
    EXPECT_EQ(outside, 0u) << c.name;
    EXPECT_GT(empty, c.pyramid.levels[1].size() / (c.name == "cube" ? 50 : 5)) << c.name;
    const glm::vec4 top = shader::fetchPyramid(c.pyramid, glm::ivec2(0), shader::pyramidLevels(c.pyramid) - 1);
    EXPECT_LE(top.x, top.y) << c.name;
  }
}

TEST(SearchMethods, PyramidRoundsOutwardsToHalfFloats) {
  for (float v : {0.1f, 0.3333f, 0.7071f, 1e-5f, -1e-5f, 0.0f, 0.99999f, -0.25f}) {
    const float down = shader::halfRounded(v, false), up = shader::halfRounded(v, true);
    EXPECT_LE(down, v);
    EXPECT_GE(up, v);
    EXPECT_EQ(glm::unpackHalf1x16(glm::packHalf1x16(down)), down);
    EXPECT_EQ(glm::unpackHalf1x16(glm::packHalf1x16(up)), up);
    EXPECT_LT(up - down, 1e-3f);
  }
}

// Distances (layer-space length units) between each method's hit and the exact entry, over rays
// with a thick exact interval: the depth it writes (surface_t), and its inside sample (t).
struct MethodErrors {
  std::vector<double> errors, inside_errors;
  uint64_t rays = 0, exact_hits = 0, thick = 0, misses_of_thick = 0, outside_hits = 0, early_hits = 0;
  uint64_t non_finite = 0;
};

struct MethodRun {
  int method, linear, refine;
};

std::vector<MethodErrors> runMethods(const PlanarCase& c, const std::vector<MethodRun>& runs, uint64_t ray_count) {
  const unsigned threads = threadCount();
  std::vector<std::vector<MethodErrors>> per_thread(threads, std::vector<MethodErrors>(runs.size()));
  const int axis = c.bake.layers.axis;
  const float r = float(c.tex.width);
  const glm::vec4 tile(1, 1, 0, 0);
  parallelFor(
      ray_count,
      [&](uint64_t i, unsigned th) {
        Random rng{kSeed ^ (i * 0xe7037ed1a0b428dbull)};
        BoxRay ray;
        if (!makeRay(rng, ray)) return;
        const Segment s = layerSegment(ray, axis);
        if (!s.valid) return;
        auto margin = [&](float t) {
          const glm::vec3 p = glm::mix(s.a, s.b, t);
          return shader::insideMargin(shader::sampleLayers(c.tex, glm::vec2(p.x, p.y)), p.z);
        };
        const float seg_len = glm::length(s.b - s.a);
        const Exact exact = exactEntry(margin, seg_len * r);
        const bool thick = exact.hit && exact.interval * seg_len * r >= 0.5f;
        for (size_t m = 0; m < runs.size(); ++m) {
          MethodErrors& e = per_thread[th][m];
          ++e.rays;
          e.exact_hits += exact.hit;
          e.thick += thick;
          const shader::PlanarHit hit = shader::castPlanarImpostorSearch(
              c.tex, c.pyramid, tile, ray.eye, ray.back, 0.0f, axis, runs[m].method, runs[m].linear, runs[m].refine, 0.0f, glm::vec3(1.0f));
          if (!std::isfinite(hit.t) || !std::isfinite(hit.point.x) || !std::isfinite(hit.point.y) ||
              !std::isfinite(hit.point.z)) {
            ++e.non_finite;
            continue;
          }
          if (!hit.hit) {
            e.misses_of_thick += thick;
            continue;
          }
          // Back on the layer segment's parameter.
          const float t = (hit.surface_t - s.t0) / (1.0f - s.t0);
          const float t_inside = (hit.t - s.t0) / (1.0f - s.t0);
          // A search's hit is a sample found inside (exactly that sample: hit.point); the skip's
          // is a root on the reconstructed surface, to float precision: where a layer changes by
          // ~1 per texel (the cube's walls) 1e-5 texels of position are 1e-5 of depth.
          const float slack = runs[m].method == shader::kSearchMinMaxSkip ? -1e-4f : 0.0f;
          if (!insideLayerPairs(shader::sampleLayers(c.tex, glm::vec2(hit.point.x, hit.point.y)), hit.point.z, -slack))
            ++e.outside_hits;
          if (thick) {
            if (t_inside < exact.t - 1e-4f) {
              ++e.early_hits;  // found an interval thinner than the reference spacing
            } else {
              e.errors.push_back(double(std::abs(t - exact.t)) * seg_len);
              e.inside_errors.push_back(double(std::abs(t_inside - exact.t)) * seg_len);
            }
          }
        }
      },
      threads);
  std::vector<MethodErrors> total(runs.size());
  for (auto& t : per_thread)
    for (size_t m = 0; m < runs.size(); ++m) {
      MethodErrors& a = total[m];
      const MethodErrors& b = t[m];
      a.errors.insert(a.errors.end(), b.errors.begin(), b.errors.end());
      a.inside_errors.insert(a.inside_errors.end(), b.inside_errors.begin(), b.inside_errors.end());
      a.rays += b.rays, a.exact_hits += b.exact_hits, a.thick += b.thick, a.misses_of_thick += b.misses_of_thick;
      a.outside_hits += b.outside_hits, a.early_hits += b.early_hits, a.non_finite += b.non_finite;
    }
  return total;
}

const char* methodLabel(int m) {
  switch (m) {
    case shader::kSearchLinearBinary: return "linear+binary";
    case shader::kSearchLinearSecant: return "linear+secant";
    case shader::kSearchAdaptiveBinary: return "adaptive+binary";
    case shader::kSearchAdaptiveSecant: return "adaptive+secant";
    case shader::kSearchTexelSecant: return "texel+secant";
    default: return "minmax-skip";
  }
}

TEST(SearchMethods, EveryMethodAgainstTheExactLayerIntersection) {
  const std::vector<MethodRun> runs = {
      {shader::kSearchLinearBinary, 10, 8},   {shader::kSearchLinearSecant, 10, 8},
      {shader::kSearchLinearBinary, 10, 4},   {shader::kSearchLinearSecant, 10, 4},
      {shader::kSearchAdaptiveBinary, 10, 8}, {shader::kSearchAdaptiveSecant, 10, 8},
      {shader::kSearchMinMaxSkip, 25000, 6},  {shader::kSearchMinMaxSkip, 12, 6},
      {shader::kSearchTexelSecant, 10, 2},    {shader::kSearchTexelSecant, 10, 4}};
  for (const PlanarCase& c : planarCases()) {
    const std::vector<MethodErrors> e = runMethods(c, runs, 60000);
    const double texel = 1.0 / c.tex.width;
    std::vector<double> median(runs.size()), p99(runs.size()), inside_median(runs.size());
    for (size_t m = 0; m < runs.size(); ++m) {
      median[m] = percentileOf(e[m].errors, 0.5) / texel;
      p99[m] = percentileOf(e[m].errors, 0.99) / texel;
      inside_median[m] = percentileOf(e[m].inside_errors, 0.5) / texel;
      std::printf("%-7s %-16s %2d+%-2d: %llu rays, %llu thick; misses of thick %llu, early %llu; "
                  "|depth - exact| median %.2e p99 %.2e max %.2e texels (inside sample's median %.2e)\n",
                  c.name.c_str(), methodLabel(runs[m].method), runs[m].linear, runs[m].refine,
                  (unsigned long long)e[m].rays, (unsigned long long)e[m].thick,
                  (unsigned long long)e[m].misses_of_thick, (unsigned long long)e[m].early_hits, median[m], p99[m],
                  percentileOf(e[m].errors, 1.0) / texel, inside_median[m]);
      SCOPED_TRACE(testing::Message() << c.name << " " << methodLabel(runs[m].method) << " " << runs[m].linear
                                      << "+" << runs[m].refine);
      EXPECT_EQ(e[m].non_finite, 0u);
      EXPECT_EQ(e[m].outside_hits, 0u);  // every hit is a sample found inside
      EXPECT_GT(e[m].thick, e[m].rays / 5);
    }
    // ITP beats bisection at equal steps (same linear bracket) by orders of magnitude in the
    // median; its worst case is one bisection behind (2x the bracket), and so is its tail.
    EXPECT_LT(median[1], 0.01 * median[0]) << c.name;
    EXPECT_LT(median[3], 0.1 * median[2]) << c.name;
    EXPECT_LT(p99[1], 2.5 * p99[0]) << c.name;
    EXPECT_LT(median[5], 0.01 * median[4]) << c.name;
    // Bisection (the paper's search) writes its inside sample; the secant methods the bracket's
    // root (bracketRoot), far nearer than their inside sample. The default, texel+secant 10 + 2,
    // measured a median of 3e-6 to 2.5e-5 texels and a 99th percentile of 0.014 to 0.042.
    EXPECT_EQ(median[0], inside_median[0]) << c.name;
    EXPECT_LT(median[8], 1e-3 * inside_median[8]) << c.name;
    EXPECT_LT(median[8], 5e-5) << c.name;
    EXPECT_LT(p99[8], 0.06) << c.name;
    EXPECT_LT(p99[9], 1e-4) << c.name;
    // The skip, uncapped: never a miss of a thick interval (skipping is exact and so is the cell
    // solve), and on the reconstructed surface to float precision (the reference's own bisection
    // is exact to 2^-40 of the ray): far closer than linear + binary 10 + 8 everywhere.
    EXPECT_EQ(e[6].misses_of_thick, 0u) << c.name;
    EXPECT_LT(median[6], 1e-4) << c.name;
    EXPECT_LT(p99[6], 1e-3) << c.name;
    EXPECT_LT(percentileOf(e[6].errors, 1.0) / texel, 1e-2) << c.name;
    // With linear_steps 12 (a budget of 48 walk steps) a few rays (long walks beside the surface)
    // fall back to the adaptive secant march and may step over a thin part; at most 1 in 2000.
    EXPECT_LE(double(e[7].misses_of_thick), 5e-4 * double(e[7].thick)) << c.name;
    EXPECT_LT(p99[7], 1e-3) << c.name;
  }
}

}  // namespace
}  // namespace boxcast
