// Property test of the shared ray-cast (shaders/shared/raycast.h and cube_raycast.h, the code the
// fragment shader compiles) against analytic shapes: a sphere, a cube and a torus, each baked as
// planar layers at three resolutions (over a million seeded random rays each, 10.8 M in all) and
// as a cube map at two (400 k each): from outside, from inside the box, along exact axes (zero
// direction components) and grazing the surface; a quarter of the rays start at a near plane that
// cuts the segment anywhere (the camera's near plane through a box), which the march must start at.
//
// What is checked, per ray, in double precision against the analytic signed distance f(p):
//   * hit.t and hit.point are finite; a hit lies inside the box.
//   * A hit lies in the eps-dilated shape {f <= eps}: it is never before the ray's first entry into
//     it, and within eps + bracket of the surface (binary search works).
//   * A hit is no later than s + step, s the start of the ray's first "deep" interval
//     (inside {f <= -eps}) that is at least one linear step long (no stepping through solid).
//   * A miss happens only when every deep interval is shorter than one linear step: the ray misses
//     or grazes within the bound (it can fall between linear samples).
//   * No hit lies in front of the near plane; the intervals above are those behind it.
//
// The cube map's eps: its texels are directions, a texel spans at most 2 / R radians (R texels a
// face side, at the face's centre), so at the bounding radius it is h = 2 radius / R wide sideways.
// A reconstructed point is the interpolated radius along an interpolated direction: within a cell
// diagonal of the four texels' surface points' convex combination (sqrt(2) h, as for planar
// layers), plus the distance from that combination along the texels' own directions to the
// interpolated one, another sqrt(2) h at most. Depths are half floats of the radius (2^-12 of it).
//
// Derivation of eps, the distance between the impostor's volume and the analytic one:
//   h       texel size across the bake axis (model units, the larger of u and v).
//   recon   bilinear reconstruction. Inside a bilinear cell whose four texel rays all hit the layer,
//           an impostor surface point is a convex combination of four true surface points less than
//           a cell diagonal apart sideways; at a silhouette the mirrored empty pair closes the
//           interval half-way between a covered and an empty texel centre, whose rays hit and miss
//           the shape, so the true surface is within a cell diagonal sideways. Bound: sqrt(2) h.
//   half    depths are stored as half floats (as the GPU samples them): |error| <= 2^-12 of the
//           box depth for values in [0.5, 1) (ulp 2^-11), less below.
//   tess    the baked mesh is inscribed in the analytic surface: a facet spanning angle a on a
//           circle of radius r lies within r (1 - cos a) of it (sphere: a = 2 pi / segments;
//           torus: the tube and the ring both contribute).
//   float   1e-5 of the box diagonal for float arithmetic in the march and the box transform.
// bracket   the binary search ends with an outside sample within L / (N 2^M) of the hit (L the
//           marched segment, N linear steps, M refinements): the hit is within eps + bracket of
//           the surface. The linear step is L / N.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "cube_raycast.h"
#include "raycast.h"
#include "split_mix.h"

namespace boxcast {
namespace {

using glm::dvec3;

constexpr int kLinearSteps = 10;  // the shader's defaults (impostor.frag)
constexpr int kRefineSteps = 8;
constexpr uint64_t kSeed = 0x5eed0fb0c5ca57ull;
constexpr uint64_t kRaysPerBake = 1'200'000;
constexpr uint64_t kCubeRaysPerBake = 400'000;

enum class ShapeKind { kSphere, kCube, kTorus };

struct AnalyticShape {
  ShapeKind kind;
  double a = 0.0, b = 0.0;  // sphere radius / cube half edge / torus major + minor radius
  double tess = 0.0;        // tessellation error of the baked mesh (see the header comment)

  double sdf(const dvec3& p) const {
    switch (kind) {
      case ShapeKind::kSphere: return glm::length(p) - a;
      case ShapeKind::kCube: {
        const dvec3 q = glm::abs(p) - dvec3(a);
        return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
      }
      case ShapeKind::kTorus: {
        const double ring = std::sqrt(p.x * p.x + p.y * p.y) - a;
        return std::sqrt(ring * ring + p.z * p.z) - b;
      }
    }
    return 0.0;
  }
  double minRadiusOfCurvature() const { return kind == ShapeKind::kTorus ? b : a; }
};

// The ray o + t D, t in [t_lo, t_hi], against the level set {f <= c} of an exact (1-Lipschitz)
// signed distance f: sphere tracing never oversteps, so entries are found no later and exits no
// earlier than they are... except when the iteration cap stops it, where the answer is the point
// reached, which is on the conservative side for every check below (an earlier entry widens the
// lower bound; a shorter interval widens the miss classification).
struct RayTracer {
  const AnalyticShape& shape;
  dvec3 o, d;
  double len;  // |d|
  double tol;

  double f(double t, double c) const { return shape.sdf(o + t * d) - c; }

  // First t >= t_lo with f <= c, or +inf.
  double enter(double t_lo, double t_hi, double c) const {
    double t = t_lo;
    for (int k = 0; k < 600 && t <= t_hi; ++k) {
      const double v = f(t, c);
      if (v <= tol) return t;
      t += v / len;
    }
    return t <= t_hi ? t : INFINITY;
  }
  // From a point inside {f <= c}, the first t where the ray leaves it (or t_hi).
  double leave(double t_lo, double t_hi, double c) const {
    double t = t_lo;
    for (int k = 0; k < 600 && t < t_hi; ++k) {
      const double v = f(t, c);
      if (v >= -tol) return t;
      t += std::max(-v, tol) / len;
    }
    return std::min(t, t_hi);
  }
  // Start of the first interval inside {f <= c} at least `min_length` (in t) long, or +inf.
  double firstLongInterval(double t_lo, double t_hi, double c, double min_length) const {
    double t = t_lo;
    while (true) {
      const double s = enter(t, t_hi, c);
      if (!(s <= t_hi)) return INFINITY;
      const double e = leave(s, t_hi, c);
      if (e - s >= min_length) return s;
      t = e + 1e-3 * min_length;  // step off the boundary
    }
  }
};

// splitmix64 (split_mix.h): one independent, reproducible stream per ray index, whatever the thread.
struct Random : test::SplitMix64 {
  using SplitMix64::SplitMix64;
  double uniform() { return unit(); }
  dvec3 inBox(const dvec3& lo, const dvec3& hi) { return lo + dvec3(uniform(), uniform(), uniform()) * (hi - lo); }
  dvec3 direction() {
    const double z = 2.0 * uniform() - 1.0, phi = 6.283185307179586 * uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

struct Stats {
  uint64_t rays = 0, hits = 0, misses_grazing = 0, axis_rays = 0, inside_rays = 0, grazing_rays = 0;
  uint64_t failures = 0, entering_rays = 0, near_rays = 0;
  double worst_surface = 0.0;  // max |f(hit)| / (eps + bracket)
  double worst_t_error = 0.0;  // max |hit - analytic hit| / ((eps + bracket) / cos), entering rays
  std::string first_failure;

  void merge(const Stats& o) {
    rays += o.rays, hits += o.hits, misses_grazing += o.misses_grazing, axis_rays += o.axis_rays;
    inside_rays += o.inside_rays, grazing_rays += o.grazing_rays, failures += o.failures;
    entering_rays += o.entering_rays, near_rays += o.near_rays;
    worst_surface = std::max(worst_surface, o.worst_surface);
    worst_t_error = std::max(worst_t_error, o.worst_t_error);
    if (first_failure.empty()) first_failure = o.first_failure;
  }
};

struct BakeCase {
  AnalyticShape shape;
  PlanarBakeResult bake;
  std::vector<glm::vec4> texels;  // half-quantised, as the GPU samples them
  double h = 0.0, eps = 0.0;
  // cube_resolution > 0: the cube map of the same mesh and box is what gets cast.
  int cube_resolution = 0;
  CubeLayers cube;
  std::vector<glm::vec4> cube_texels[6];
};

std::vector<glm::vec4> halfTexels(const PlanarLayers& layers) {
  std::vector<glm::vec4> texels(size_t(layers.resolution) * layers.resolution);
  for (size_t t = 0; t < texels.size(); ++t) {
    const glm::vec4 v(layers.depth[t * 4], layers.depth[t * 4 + 1], layers.depth[t * 4 + 2], layers.depth[t * 4 + 3]);
    texels[t] = glm::unpackHalf4x16(glm::packHalf4x16(v));
  }
  return texels;
}

BakeCase makeCase(ShapeKind kind, int resolution, int cube_resolution = 0) {
  BakeCase c;
  TriangleMesh mesh;
  constexpr double kPi = 3.141592653589793;
  switch (kind) {
    case ShapeKind::kSphere:
      mesh = makeSphere(1.0f, 256);
      c.shape = {kind, 1.0, 0.0, 1.0 * (1.0 - std::cos(2.0 * kPi / 256))};
      break;
    case ShapeKind::kCube:
      mesh = makeCube(1.5f);
      c.shape = {kind, 0.75, 0.0, 0.0};
      break;
    case ShapeKind::kTorus:
      mesh = makeTorus(1.0f, 0.4f, 256, 128);
      c.shape = {kind, 1.0, 0.4, 1.4 * (1.0 - std::cos(2.0 * kPi / 256)) + 0.4 * (1.0 - std::cos(2.0 * kPi / 128))};
      break;
  }
  PlanarBakeSettings settings;
  settings.resolution = resolution;
  c.bake = bakePlanar(mesh, settings);
  const PlanarLayers& layers = c.bake.layers;
  c.texels = halfTexels(layers);
  const dvec3 size(c.bake.box.size());
  if (cube_resolution > 0) {
    CubeBakeSettings cube_settings;
    cube_settings.resolution = cube_resolution;
    cube_settings.centre = c.bake.box.centre();
    c.cube_resolution = cube_resolution;
    c.cube = bakeCube(mesh, cube_settings, c.bake.box).cube;
    for (int f = 0; f < 6; ++f) c.cube_texels[f] = halfTexels(c.cube.faces[f]);
    c.h = 2.0 * c.cube.radius / cube_resolution;
    c.eps = 2.0 * std::sqrt(2.0) * c.h + std::ldexp(1.0, -12) * c.cube.radius + c.shape.tess + 1e-5 * glm::length(size);
    return c;
  }
  const int axis = layers.axis;
  c.h = std::max(size[(axis + 1) % 3], size[(axis + 2) % 3]) / resolution;
  const double recon = std::sqrt(2.0) * c.h;
  const double half = std::ldexp(1.0, -12) * size[axis];
  const double flt = 1e-5 * glm::length(size);
  c.eps = recon + half + c.shape.tess + flt;
  return c;
}

// The slab interval of the ray with the box in double, with parallel axes outside the slab
// treated as a miss (the shader never sees those: its rays end on a back face).
bool rayHitsBox(const dvec3& o, const dvec3& d, double& t_in, double& t_out) {
  t_in = 0.0, t_out = INFINITY;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < 0.0 || o[i] > 1.0) return false;
      continue;
    }
    const double a = -o[i] / d[i], b = (1.0 - o[i]) / d[i];
    t_in = std::max(t_in, std::min(a, b));
    t_out = std::min(t_out, std::max(a, b));
  }
  return t_out > t_in + 1e-9;
}

void castOne(const BakeCase& c, const shader::LayerTexture& tex, const shader::CubeLayerTexture& cube_tex,
             uint64_t index, Stats& s) {
  Random rng{kSeed ^ (index * 0xd1342543de82ef95ull)};
  const Box& box = c.bake.box;
  const dvec3 lo(box.min), hi(box.max), centre = 0.5 * (lo + hi);
  const double diag = glm::length(hi - lo);
  dvec3 eye, dir;
  const int kind = int(rng.next() % 10);
  bool axis_ray = false, inside = false, grazing = false;
  if (kind < 6) {  // from outside towards a point of the box
    eye = centre + rng.direction() * (diag * (0.6 + 1.5 * rng.uniform()));
    dir = glm::normalize(rng.inBox(lo, hi) - eye);
  } else if (kind < 7) {  // camera inside the box
    eye = rng.inBox(lo, hi);
    dir = rng.direction();
    inside = true;
  } else if (kind < 8) {  // exactly along an axis: two direction components are exactly 0
    const int a = int(rng.next() % 3);
    const double sign = (rng.next() & 1) ? 1.0 : -1.0;
    eye = rng.inBox(lo, hi);
    eye[a] = centre[a] - sign * diag;
    dir = dvec3(0.0);
    dir[a] = sign;
    axis_ray = true;
  } else {  // grazing: through a point near the surface, nearly tangent to it
    dvec3 p = rng.inBox(lo, hi);
    for (int k = 0; k < 4; ++k) {  // project onto the surface along the gradient
      const double e = 1e-6, f0 = c.shape.sdf(p);
      const dvec3 g(c.shape.sdf(p + dvec3(e, 0, 0)) - f0, c.shape.sdf(p + dvec3(0, e, 0)) - f0,
                    c.shape.sdf(p + dvec3(0, 0, e)) - f0);
      if (glm::length(g) == 0.0) break;
      p -= f0 * glm::normalize(g);
    }
    const double e = 1e-6, f0 = c.shape.sdf(p);
    const dvec3 n = glm::normalize(dvec3(c.shape.sdf(p + dvec3(e, 0, 0)) - f0, c.shape.sdf(p + dvec3(0, e, 0)) - f0,
                                         c.shape.sdf(p + dvec3(0, 0, e)) - f0));
    dvec3 tangent = glm::cross(n, rng.direction());
    if (glm::length(tangent) < 1e-6) tangent = glm::cross(n, dvec3(0.577, 0.577, 0.577));
    // Up to 0.01 degree off the tangent plane, either side, and up to 2 texels off the surface.
    dir = glm::normalize(glm::normalize(tangent) + n * ((2.0 * rng.uniform() - 1.0) * 1.75e-4));
    p += n * ((2.0 * rng.uniform() - 1.0) * 2.0 * c.h);
    eye = p - dir * (diag * (0.6 + rng.uniform()));
    grazing = true;
  }
  // A quarter of the rays: the near plane cuts the eye -> back-face segment anywhere.
  const float t_near = rng.next() % 4 == 0 ? float(rng.uniform()) : 0.0f;
  const dvec3 size = hi - lo;
  const dvec3 eye_box = (eye - lo) / size, d_box = dir / size;
  double t_in, t_out;
  if (!rayHitsBox(eye_box, d_box, t_in, t_out)) return;
  // What the rasteriser gives the shader: the eye and the back-face point, in box coordinates.
  const glm::vec3 eye_f(eye_box), back_f(eye_box + t_out * d_box);
  if (shader::impostorEntryT(eye_f, back_f, t_near) >= 1.0f) return;  // the near plane clips it all
  ++s.rays;
  s.axis_rays += axis_ray, s.inside_rays += inside, s.grazing_rays += grazing, s.near_rays += t_near > 0.0f;

  // The hit, its t on the eye -> back-face segment and its point in box coordinates.
  bool hit_found = false;
  float hit_t = 1.0f;
  glm::vec3 hit_box(0.0f);
  if (c.cube_resolution > 0) {
    const shader::CubeHit hit = shader::castCubeImpostor(
        cube_tex, glm::vec4(1, 1, 0, 0), c.bake.box.toUnit(c.cube.centre), c.bake.box.size() / c.cube.radius, eye_f,
        back_f, t_near, kLinearSteps, kRefineSteps);
    hit_found = hit.hit, hit_t = hit.t, hit_box = hit.point;
  } else {
    const shader::PlanarHit hit = shader::castPlanarImpostor(tex, eye_f, back_f, t_near, c.bake.layers.axis,
                                                             kLinearSteps, kRefineSteps);
    hit_found = hit.hit, hit_t = hit.t, hit_box = shader::fromLayerSpace(hit.point, c.bake.layers.axis);
  }
  struct {
    bool hit;
    float t;
  } hit{hit_found, hit_t};
  // The same segment in model units, t = 0 at the eye, 1 at the back point.
  const dvec3 o = lo + dvec3(eye_f) * size, d = lo + dvec3(back_f) * size - o;
  const RayTracer tracer{c.shape, o, d, glm::length(d), 1e-9 * diag};
  const double t0 = std::max(double(shader::impostorEntryT(eye_f, back_f, t_near)), 0.0);
  const double seg = (1.0 - t0);  // marched part, in t
  const double step = seg / kLinearSteps, bracket = step / double(1 << kRefineSteps);
  const double bracket_len = bracket * tracer.len;

  auto fail = [&](const char* what, double value, double bound) {
    ++s.failures;
    if (s.first_failure.empty()) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "ray %llu: %s (%.6g vs bound %.6g); eye (%.9g, %.9g, %.9g) dir (%.9g, %.9g, %.9g), hit %d t %.9g",
                    (unsigned long long)index, what, value, bound, eye.x, eye.y, eye.z, dir.x, dir.y, dir.z,
                    int(hit.hit), double(hit.t));
      s.first_failure = buf;
    }
  };

  if (!std::isfinite(hit.t) || !std::isfinite(hit_box.x) || !std::isfinite(hit_box.y) || !std::isfinite(hit_box.z))
    return fail("non-finite result", hit.t, 0.0);
  const double deep = tracer.firstLongInterval(t0, 1.0, -c.eps, step * (1.0 + 1e-6));
  if (!hit.hit) {
    if (deep <= 1.0) return fail("missed a deep interval one step long", deep, 1.0);
    ++s.misses_grazing;
    return;
  }
  ++s.hits;
  if (double(hit.t) < double(t_near) - 1e-6) return fail("hit in front of the near plane", hit.t, t_near);
  const glm::vec3 q = hit_box;
  for (int k = 0; k < 3; ++k)
    if (!(q[k] >= -1e-6f && q[k] <= 1.0f + 1e-6f)) return fail("hit outside the box", q[k], 1.0);
  const dvec3 p_hit = lo + dvec3(q) * size;
  const double f_hit = c.shape.sdf(p_hit);
  const double slack = 1e-6 * diag;
  const bool starts_inside = hit.t <= t0 + 1e-6;  // the march began in solid: hit at the start
  if (f_hit > c.eps + slack) return fail("hit outside the eps-dilated shape", f_hit, c.eps);
  const double outer = tracer.enter(t0, 1.0, c.eps + slack);
  if (double(hit.t) < outer - 1e-6) return fail("hit before entering the dilated shape", hit.t, outer);
  if (double(hit.t) > deep + step + 1e-6) return fail("hit after a deep interval", hit.t, deep + step);
  if (!starts_inside) {
    if (f_hit < -(c.eps + bracket_len + slack)) return fail("hit too deep: refinement", f_hit, -(c.eps + bracket_len));
    s.worst_surface = std::max(s.worst_surface, std::abs(f_hit) / (c.eps + bracket_len));
    // Hit-distance error against the analytic hit, for rays that really enter the solid: they meet
    // the surface at under 60 degrees (cos c > 0.5) and their first deep interval starts where a
    // locally flat surface puts it, eps / c past the surface (not a clipped edge or grazed tube). A
    // hit then has eps >= f >= -(eps + bracket), so |hit - truth| <= (eps + bracket) / c, up to
    // curvature: the test allows 1.5x that and reports the worst ratio.
    const double truth = tracer.enter(t0, 1.0, 0.0);
    if (truth <= 1.0 && deep <= 1.0) {
      const double e = 1e-6;
      const dvec3 pt = o + truth * d, nd = glm::normalize(d);
      const double f0 = c.shape.sdf(pt);
      const dvec3 n = glm::normalize(dvec3(c.shape.sdf(pt + dvec3(e, 0, 0)) - f0, c.shape.sdf(pt + dvec3(0, e, 0)) - f0,
                                           c.shape.sdf(pt + dvec3(0, 0, e)) - f0));
      const double cos_in = -glm::dot(n, nd);
      if (cos_in > 0.5 && (deep - truth) * tracer.len <= 1.5 * c.eps / cos_in) {
        const double bound = (c.eps + bracket_len) / cos_in;
        const double ratio = std::abs(double(hit.t) - truth) * tracer.len / bound;
        if (ratio > 1.5) return fail("hit-distance error", std::abs(double(hit.t) - truth) * tracer.len, bound);
        s.worst_t_error = std::max(s.worst_t_error, ratio);
        ++s.entering_rays;
      }
    }
  }
}

Stats runCase(const BakeCase& c, uint64_t ray_count) {
  const shader::LayerTexture tex{c.bake.layers.resolution, c.bake.layers.resolution, c.texels.data()};
  shader::CubeLayerTexture cube_tex;
  for (int f = 0; f < 6 && c.cube_resolution > 0; ++f)
    cube_tex.faces[f] = {c.cube_resolution, c.cube_resolution, c.cube_texels[f].data()};
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  std::vector<Stats> per_thread(threads);
  std::atomic<uint64_t> next{0};
  constexpr uint64_t kChunk = 4096;
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (uint64_t start = next.fetch_add(kChunk); start < ray_count; start = next.fetch_add(kChunk))
        for (uint64_t i = start; i < std::min(start + kChunk, ray_count); ++i) castOne(c, tex, cube_tex, i, per_thread[t]);
    });
  for (std::thread& t : pool) t.join();
  Stats total;
  for (const Stats& s : per_thread) total.merge(s);
  return total;
}

const char* shapeName(ShapeKind kind) {
  return kind == ShapeKind::kSphere ? "Sphere" : kind == ShapeKind::kCube ? "Cube" : "Torus";
}

void expectWithinTheBound(const BakeCase& c, int resolution, uint64_t ray_count) {
  const Stats s = runCase(c, ray_count);
  std::printf("%s %s r=%d: %llu rays (%llu axis, %llu inside, %llu grazing, %llu cut by the near plane), %llu hits, "
              "%llu misses (all miss or graze within eps); eps %.3g (h %.3g); worst |f(hit)| %.3f of eps+bracket; "
              "worst hit-distance error %.3f of its bound (%llu entering rays)\n",
              shapeName(c.shape.kind), c.cube_resolution > 0 ? "cube map" : "planar", resolution,
              (unsigned long long)s.rays, (unsigned long long)s.axis_rays, (unsigned long long)s.inside_rays,
              (unsigned long long)s.grazing_rays, (unsigned long long)s.near_rays, (unsigned long long)s.hits,
              (unsigned long long)s.misses_grazing, c.eps, c.h, s.worst_surface, s.worst_t_error,
              (unsigned long long)s.entering_rays);
  EXPECT_EQ(s.failures, 0u) << s.first_failure;
  EXPECT_GT(s.rays, ray_count * 8 / 10);  // most rays meet the box
  EXPECT_GT(s.hits, s.rays / 4);          // and many meet the shape: the test has teeth
  EXPECT_GT(s.axis_rays, 0u);
  EXPECT_GT(s.grazing_rays, 0u);
  EXPECT_GT(s.near_rays, s.rays / 5);
  EXPECT_GT(s.entering_rays, s.hits / 4);
}

class RaycastProperty : public ::testing::TestWithParam<std::tuple<ShapeKind, int>> {};

TEST_P(RaycastProperty, SeededRandomRaysAgreeWithTheAnalyticShapeWithinTheDerivedBound) {
  const auto [kind, resolution] = GetParam();
  expectWithinTheBound(makeCase(kind, resolution), resolution, kRaysPerBake);
}

INSTANTIATE_TEST_SUITE_P(Shapes, RaycastProperty,
                         ::testing::Combine(::testing::Values(ShapeKind::kSphere, ShapeKind::kCube, ShapeKind::kTorus),
                                            ::testing::Values(48, 128, 256)),
                         [](const auto& param_info) {
                           return std::string(shapeName(std::get<0>(param_info.param))) +
                                  std::to_string(std::get<1>(param_info.param));
                         });

// The cube map (castCubeImpostor) against the same shapes; the planar bake supplies the box.
class CubeRaycastProperty : public ::testing::TestWithParam<std::tuple<ShapeKind, int>> {};

TEST_P(CubeRaycastProperty, SeededRandomRaysAgreeWithTheAnalyticShapeWithinTheDerivedBound) {
  const auto [kind, resolution] = GetParam();
  expectWithinTheBound(makeCase(kind, 48, resolution), resolution, kCubeRaysPerBake);
}

INSTANTIATE_TEST_SUITE_P(Shapes, CubeRaycastProperty,
                         ::testing::Combine(::testing::Values(ShapeKind::kSphere, ShapeKind::kCube, ShapeKind::kTorus),
                                            ::testing::Values(64, 128)),
                         [](const auto& param_info) {
                           return std::string(shapeName(std::get<0>(param_info.param))) +
                                  std::to_string(std::get<1>(param_info.param));
                         });

}  // namespace
}  // namespace boxcast
