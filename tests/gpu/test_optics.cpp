// The impostor effects `reflection` and `refraction` (shaders/impostor_optics.glsl) against the ray
// tracer of the mesh itself (raytrace/ray_tracer.h) and against the analytic optics of a sphere and
// a cube: the sky mirrored by an opaque pack, seen through a glass sphere (the exit direction of
// Snell's law twice), through a glass cube (total internal reflection at its side faces), and
// through glass that reflects, refracts and absorbs at once; then the armadillo, a real mesh.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "demo_scenes/shapes.h"
#include "effects_compare.h"
#include "raytrace/optics.h"
#include "runtime/image_files.h"
#include "sky.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

// A bound on a mean colour error (8-bit levels) for each representation: the planar bake places a
// surface steep to its axis less well than the cube map does, and its normals there are coarser.
struct Bound {
  double planar, cube;
  double operator()(Representation r) const { return r == Representation::cube ? cube : planar; }
};

const char* name(Representation representation) { return representation == Representation::cube ? "cube" : "planar"; }

ImpostorVariant withOptics(bool reflection, bool refraction, bool absorption = false) {
  ImpostorVariant v;
  v.reflection = reflection;
  v.refraction = refraction;
  v.absorption = absorption;
  return v;
}

// A mirror strong enough that the sky dominates at grazing angles and shows at normal incidence.
Material mirror() {
  Material m;
  m.reflectivity = 0.3f;
  return m;
}

Material glass() { return Material{}; }  // ior 1.5, clear

// The mean |colour - expected| per channel in 8-bit levels over the pixels `impostor` covers where
// `expected` gives a colour (none: the pixel is not counted), and the count of such channels.
struct AnalyticError {
  double mean = 0.0;
  size_t channels = 0;
};
template <class Expected>
AnalyticError analyticError(const Images& impostor, const Camera& camera, Expected expected) {
  double sum = 0.0;
  size_t n = 0;
  for (uint32_t y = 0; y < kSide; ++y)
    for (uint32_t x = 0; x < kSide; ++x) {
      const size_t p = size_t(y) * kSide + x;
      if (!std::isfinite(impostor.depth[p])) continue;
      const std::optional<glm::vec3> c = expected(cameraRay(camera, kSide, kSide, x, y));
      if (!c) continue;
      for (int k = 0; k < 3; ++k)
        sum += std::abs(double(impostor.color.rgba[4 * p + k]) - 255.0 * std::clamp(double((*c)[k]), 0.0, 1.0));
      n += 3;
    }
  return {n ? sum / double(n) : 0.0, n};
}

// Where a unit sphere at the origin meets o + t d (d unit) first, for rays at most sqrt(max_b2) off
// its centre (the tessellated sphere's facets bend grazing rays their own way).
std::optional<glm::vec3> sphereEntry(glm::vec3 o, glm::vec3 d, float max_b2) {
  const float along = -glm::dot(o, d);
  const float b2 = glm::dot(o, o) - along * along;
  if (b2 >= max_b2) return std::nullopt;
  return o + (along - std::sqrt(1.0f - b2)) * d;
}

// The direction a ray leaves a clear unit sphere in after Snell's law at entry and exit (the chord
// from entry point p along t ends at p - 2 (p.t) t; a sphere never reflects it totally).
glm::vec3 sphereExitDirection(glm::vec3 p, glm::vec3 d, float ior) {
  glm::vec3 t = d, out = d;
  refractDirection(d, p, 1.0f / ior, t);
  const glm::vec3 q = p - 2.0f * glm::dot(p, t) * t;
  refractDirection(t, -q, ior, out);
  return out;
}

class Reflection : public ::testing::TestWithParam<Representation> {};

// An opaque sphere with reflectivity 0.3: R sky(reflected) + (1 - R) lit, R by Schlick's Fresnel.
TEST_P(Reflection, SphereMatchesTheRayTracer) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_mirror_sphere");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  double worst = 0.0, smallest_effect = 1e9;
  for (const glm::vec3 view : {glm::vec3(0.2f, 0.3f, 1.0f), glm::vec3(1.0f, -0.4f, -0.3f), glm::vec3(-0.3f, 1.0f, 0.4f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const Images truth = trace(sphere, camera, Light{}, {.reflection = true}, mirror());
    const double error = meanColourError(renderImpostor(ctx, pack, representation, withOptics(true, false), camera,
                                                        Light{}, mirror()),
                                         truth);
    const double effect = meanColourError(trace(sphere, camera, Light{}, {}, mirror()), truth);
    std::printf("mirror sphere %s view (%.1f, %.1f, %.1f): mean |colour - ray tracer| %.3f levels (the effect "
                "itself: %.2f levels)\n",
                name(representation), view.x, view.y, view.z, error, effect);
    worst = std::max(worst, error);
    smallest_effect = std::min(smallest_effect, effect);
  }
  EXPECT_GT(smallest_effect, 10.0) << "the views must show the reflection";
  // Seen: planar 0.50-0.61, cube 0.25-0.30 levels.
  constexpr Bound kMirrorSphere{0.8, 0.4};
  EXPECT_LE(worst, kMirrorSphere(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// An equirectangular environment with detail in both directions: eight coloured sectors of
// longitude with soft edges, brighter toward the zenith, a dark ground with a bright band.
EquirectangularEnvironment patternedEnvironment() {
  const int w = 512, h = 256;
  std::vector<glm::vec3> rgb(size_t(w) * h);
  const glm::vec3 sectors[8] = {{0.9f, 0.2f, 0.1f}, {0.9f, 0.8f, 0.1f}, {0.2f, 0.8f, 0.2f}, {0.1f, 0.7f, 0.8f},
                                {0.1f, 0.2f, 0.9f}, {0.7f, 0.2f, 0.8f}, {0.9f, 0.9f, 0.9f}, {0.3f, 0.3f, 0.3f}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float u = (float(x) + 0.5f) * 8.0f / float(w), v = (float(y) + 0.5f) / float(h);
      const int k = int(u) % 8;
      const float f = glm::smoothstep(0.8f, 1.0f, u - std::floor(u));  // soft edge into the next sector
      const glm::vec3 c = glm::mix(sectors[k], sectors[(k + 1) % 8], f);
      rgb[size_t(y) * w + x] = v < 0.5f ? c * (1.5f - v) : glm::vec3(0.15f) + glm::vec3(0.6f) * std::exp(-std::pow((v - 0.7f) * 20.0f, 2.0f));
    }
  return EquirectangularEnvironment(w, h, std::move(rgb));
}

// The mirror sphere and a tinted glass sphere under an environment image: the impostor samples its
// cube-map resampling (runtime/environment_map.h), the tracer the image itself.
TEST_P(Reflection, SphereAndGlassSeeTheEnvironmentImageAsTheRayTracer) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_environment");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  const EquirectangularEnvironment environment = patternedEnvironment();
  const EnvironmentCube cube = environmentCube([&](glm::vec3 d) { return environment.radiance(d); });
  VulkanContext ctx(validationOn());
  Material glass;
  glass.absorption_colour = {0.3f, 0.6f, 0.9f};
  glass.absorption_density = 0.8f;
  double worst_mirror = 0.0, worst_glass = 0.0, smallest_change = 1e9;
  for (const glm::vec3 view : {glm::vec3(0.2f, 0.3f, 1.0f), glm::vec3(1.0f, -0.4f, -0.3f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const Images mirror_truth = trace(sphere, camera, Light{}, {.reflection = true}, mirror(), environment);
    const Images mirror_sky = trace(sphere, camera, Light{}, {.reflection = true}, mirror());
    const double mirror_error = meanColourError(
        renderImpostor(ctx, pack, representation, withOptics(true, false), camera, Light{}, mirror(), 0.0f, &cube),
        mirror_truth);
    ImpostorVariant refracting = withOptics(false, true);
    refracting.absorption = true;
    const Images glass_truth = trace(sphere, camera, Light{}, {.refraction = true, .absorption = true}, glass, environment);
    const double glass_error =
        meanColourError(renderImpostor(ctx, pack, representation, refracting, camera, Light{}, glass, 0.0f, &cube), glass_truth);
    const double change = meanColourError(mirror_sky, mirror_truth);
    std::printf("environment image, %s view (%.1f, %.1f, %.1f): mirror %.3f, glass %.3f levels off the ray tracer "
                "(the image against the sky: %.2f levels)\n",
                name(representation), view.x, view.y, view.z, mirror_error, glass_error, change);
    worst_mirror = std::max(worst_mirror, mirror_error);
    worst_glass = std::max(worst_glass, glass_error);
    smallest_change = std::min(smallest_change, change);
  }
  EXPECT_GT(smallest_change, 20.0) << "the image must show in the views";
  // Seen: mirror planar 0.77-1.05, cube 0.51-0.54; glass planar 1.43-1.67, cube 0.69-0.87 levels
  // (the sky in place of the image: 27.5).
  constexpr Bound kMirror{1.3, 0.7}, kGlass{2.0, 1.1};
  EXPECT_LE(worst_mirror, kMirror(representation));
  EXPECT_LE(worst_glass, kGlass(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// Through the command line: a scene's environment image (a PNG, equirectangular) is read by
// `render SCENE` as by `--mode raytrace`, and a mirror sphere shows it alike.
TEST(EnvironmentImage, TheImpostorModeReadsTheScenesImageAsTheRayTracerDoes) {
  const fs::path dir = scratchFolder("optics_environment_cli");
  const std::string sphere = "procedural:sphere";
  bakePackFromMesh(makeSphere(1.0f, 96), sphere, dir / "sphere", bakeSettings(Representation::planar));
  const EquirectangularEnvironment pattern = patternedEnvironment();
  ColorImage png{512, 256, std::vector<uint8_t>(size_t(512) * 256 * 4, 255)};
  for (uint32_t y = 0; y < 256; ++y)
    for (uint32_t x = 0; x < 512; ++x) {
      // The pattern's own radiance at this pixel's direction, within 8 bits.
      const float lon = ((float(x) + 0.5f) / 512.0f - 0.5f) * 6.2831853f, lat = (float(y) + 0.5f) / 256.0f * 3.1415927f;
      const glm::vec3 d(std::sin(lat) * std::sin(lon), std::cos(lat), -std::sin(lat) * std::cos(lon));
      const glm::vec3 c = glm::clamp(pattern.radiance(d), 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k) png.rgba[(size_t(y) * 512 + x) * 4 + k] = uint8_t(std::lround(c[k] * 255.0f));
    }
  writeColorImage(dir / "sky.png", png);
  for (const char* name : {"image", "sky"})
    std::ofstream(dir / (std::string(name) + ".json"))
        << R"({"camera": {"eye": [0.6, 0.8, 3.2], "target": [0, 0, 0]}, "image": {"width": 256, "height": 256},
              "packs": [{"path": "sphere", "material": {"reflectivity": 0.7}}],
              "instances": [{"list": [{"position": [0, 0, 0]}]}], "effects": ["reflection"])"
        << (std::string(name) == "image" ? R"(, "environment": {"image": "sky.png"}})" : "}");
  const Images impostor = renderSceneFile(dir, "image", "impostor"), traced = renderSceneFile(dir, "image", "raytrace");
  const double error = meanColourError(impostor, traced),
               change = meanColourError(renderSceneFile(dir, "sky", "impostor"), impostor);
  std::printf("environment image through render: impostor %.3f levels off the ray tracer (the sky in its place: %.2f)\n",
              error, change);
  EXPECT_GT(change, 20.0);
  EXPECT_LE(error, 1.6);  // seen 1.25 (the cube map resamples the image; the sky in its place: 57.9)
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, Reflection, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

class Refraction : public ::testing::TestWithParam<Representation> {};

// A clear glass sphere (ior 1.5): each pixel shows the sky along the direction Snell's law gives
// after entry and exit, computed here from the camera ray; and the ray tracer's image.
TEST_P(Refraction, GlassSphereShowsTheSkyAlongTheExitDirection) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_glass_sphere");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  double worst_analytic = 0.0, worst_traced = 0.0;
  for (const glm::vec3 view : {glm::vec3(0.3f, 0.4f, 1.0f), glm::vec3(1.0f, 0.1f, -0.2f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    auto exitSky = [](const CameraRay& ray) -> std::optional<glm::vec3> {
      const std::optional<glm::vec3> p = sphereEntry(ray.origin, ray.direction, 0.8f);
      if (!p) return std::nullopt;
      return shader::proceduralSkyRadiance(sphereExitDirection(*p, ray.direction, 1.5f));
    };
    const Images impostor = renderImpostor(ctx, pack, representation, withOptics(false, true), camera, Light{}, glass());
    const AnalyticError analytic = analyticError(impostor, camera, exitSky);
    // The small-instance pass forced on the same view: the same shader code.
    const AnalyticError small = analyticError(
        renderImpostor(ctx, pack, representation, withOptics(false, true), camera, Light{}, glass(), 1e6f), camera, exitSky);
    const double traced = meanColourError(impostor, trace(sphere, camera, Light{}, {.refraction = true}, glass()));
    std::printf("glass sphere %s view (%.1f, %.1f, %.1f): mean |colour - sky(analytic exit)| %.3f levels over %zu "
                "channels (small-instance pass %.3f), |colour - ray tracer| %.3f levels\n",
                name(representation), view.x, view.y, view.z, analytic.mean, analytic.channels, small.mean, traced);
    EXPECT_GT(analytic.channels, 3u * 8000u);
    worst_analytic = std::max({worst_analytic, analytic.mean, small.mean});
    worst_traced = std::max(worst_traced, traced);
  }
  // Seen: against the analytic exit planar 0.39-0.69, cube 0.36-0.39 levels (the tessellated
  // sphere's facets, which the tracer sees too, bend a little differently); against the tracer
  // planar 0.65-1.30, cube 0.44-0.55.
  constexpr Bound kGlassAnalytic{0.9, 0.5}, kGlassTraced{1.6, 0.7};
  EXPECT_LE(worst_analytic, kGlassAnalytic(representation));
  EXPECT_LE(worst_traced, kGlassTraced(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// Glass that reflects, refracts and absorbs at once: the Fresnel split at entry and at every exit,
// the part reflected inside followed on, Beer-Lambert over each segment.
TEST_P(Refraction, TintedGlassSphereWithReflectionMatchesTheRayTracer) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_tinted_sphere");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  Material tinted;
  tinted.absorption_colour = {0.3f, 0.6f, 0.9f};
  tinted.absorption_density = 0.8f;
  tinted.reflectivity = 0.2f;
  double worst = 0.0;
  for (const glm::vec3 view : {glm::vec3(0.3f, 0.4f, 1.0f), glm::vec3(-1.0f, 0.6f, 0.2f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const double error = meanColourError(
        renderImpostor(ctx, pack, representation, withOptics(true, true, true), camera, Light{}, tinted),
        trace(sphere, camera, Light{}, {.reflection = true, .refraction = true, .absorption = true}, tinted));
    std::printf("tinted reflective glass sphere %s view (%.1f, %.1f, %.1f): mean |colour - ray tracer| %.3f levels\n",
                name(representation), view.x, view.y, view.z, error);
    worst = std::max(worst, error);
  }
  // Seen: planar 0.75-1.22, cube 0.35 levels.
  constexpr Bound kTintedTraced{1.5, 0.45};
  EXPECT_LE(worst, kTintedTraced(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// The sky seen through a clear glass cube of half-size h (axis-aligned at the origin) by Snell's
// law at flat faces, following total internal reflection inside; whether the path reflected
// totally at least once. None where the ray misses the cube or runs within `edge` of an edge,
// where the bake's filtered normals round the cube's edges.
struct CubePath {
  glm::vec3 exit{0.0f};
  bool totally_reflected = false;
};
std::optional<CubePath> glassCubePath(glm::vec3 o, glm::vec3 d, float h, float ior, float edge) {
  auto faceNormal = [&](glm::vec3 p) {
    glm::vec3 a = glm::abs(p);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
    glm::vec3 n(0.0f);
    n[axis] = p[axis] > 0.0f ? 1.0f : -1.0f;
    // Near an edge: a second coordinate at the face too.
    int at_face = 0;
    for (int k = 0; k < 3; ++k) at_face += a[k] > h - edge;
    return std::make_pair(n, at_face == 1);
  };
  float t0 = -1e30f, t1 = 1e30f;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12f) {
      if (std::abs(o[k]) > h) return std::nullopt;
      continue;
    }
    const float a = (-h - o[k]) / d[k], b = (h - o[k]) / d[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  if (!(t0 < t1) || t0 < 0.0f) return std::nullopt;
  glm::vec3 p = o + t0 * d;
  auto [n, clear] = faceNormal(p);
  if (!clear) return std::nullopt;
  CubePath path;
  refractDirection(d, n, 1.0f / ior, d);
  for (int bounce = 0; bounce < 8; ++bounce) {
    float t_exit = 1e30f;
    for (int k = 0; k < 3; ++k)
      if (std::abs(d[k]) > 1e-12f) t_exit = std::min(t_exit, ((d[k] > 0.0f ? h : -h) - p[k]) / d[k]);
    p += t_exit * d;
    auto [n_out, clear_out] = faceNormal(p);
    if (!clear_out) return std::nullopt;
    glm::vec3 out = d;
    if (refractDirection(d, -n_out, ior, out)) {
      path.exit = out;
      return path;
    }
    path.totally_reflected = true;
    d = reflectDirection(d, n_out);
  }
  return std::nullopt;
}

// A glass cube seen across an edge: rays that enter the top face and meet a side face beyond the
// critical angle reflect there totally and leave through another face.
TEST_P(Refraction, GlassCubeReflectsTotallyInside) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_glass_cube");
  const float h = 0.75f;
  const TriangleMesh cube = makeCube(2.0f * h);
  const Pack pack = bakePackFromMesh(cube, "cube", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  double worst_tir = 0.0, worst_traced = 0.0;
  size_t tir_channels = 0;
  for (const glm::vec3 view : {glm::vec3(0.5f, 1.0f, 0.7f), glm::vec3(-0.9f, 0.8f, -0.4f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const Images impostor = renderImpostor(ctx, pack, representation, withOptics(false, true), camera, Light{}, glass());
    // Over the pixels whose analytic path reflects totally, away from the edges (4 % of the side).
    const AnalyticError tir = analyticError(impostor, camera, [&](const CameraRay& ray) -> std::optional<glm::vec3> {
      const std::optional<CubePath> path = glassCubePath(ray.origin, ray.direction, h, 1.5f, 0.04f * 2.0f * h);
      if (!path || !path->totally_reflected) return std::nullopt;
      return shader::proceduralSkyRadiance(path->exit);
    });
    const double traced = meanColourError(impostor, trace(cube, camera, Light{}, {.refraction = true}, glass()));
    std::printf("glass cube %s view (%.1f, %.1f, %.1f): over %zu channels reflected totally, mean |colour - "
                "sky(analytic exit)| %.3f levels; all pixels, |colour - ray tracer| %.3f levels\n",
                name(representation), view.x, view.y, view.z, tir.channels, tir.mean, traced);
    tir_channels += tir.channels;
    worst_tir = std::max(worst_tir, tir.mean);
    worst_traced = std::max(worst_traced, traced);
  }
  EXPECT_GT(tir_channels, 3u * 3000u) << "the views must show total internal reflection";
  // Seen: over the totally reflected pixels planar 2.2-6.8, cube 0.7-3.3 levels; against the
  // tracer, every pixel, planar 1.9-5.3, cube 0.8-2.5. A path that meets a face near an edge, where
  // the bake's normals round it, leaves through another face: few pixels, large errors.
  constexpr Bound kCubeTir{8.0, 4.0}, kCubeTraced{6.5, 3.0};
  EXPECT_LE(worst_tir, kCubeTir(representation));
  EXPECT_LE(worst_traced, kCubeTraced(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// An animated pack (the torus wobbling, four frames in an atlas) as glass: at time 0 the exit search
// and the exit normals read frame 0's tile, as the view's search does.
TEST_P(Refraction, AnimatedGlassTorusRefractsItsFrame) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_animated");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const Pack pack = bakeWobblingTorus(torus, representation, dir);
  const TriangleMesh frame0 = deformFrame(torus, Deformation::kWobble, 0, 4);
  VulkanContext ctx(validationOn());
  const Camera camera = cameraFor(pack.manifest.box, glm::vec3(0.3f, 1.0f, 0.5f));
  const Images traced = trace(frame0, camera, Light{}, {.refraction = true}, glass());
  const double error = meanColourError(
      renderImpostor(ctx, pack, representation, withOptics(false, true), camera, Light{}, glass()), traced);
  const double other_frame = meanColourError(
      traced, trace(deformFrame(torus, Deformation::kWobble, 1, 4), camera, Light{}, {.refraction = true}, glass()));
  std::printf("animated glass torus %s, frame 0: mean |colour - ray tracer| %.3f levels (frame 1 against frame 0: "
              "%.2f)\n",
              name(representation), error, other_frame);
  // Seen: planar 2.29, cube 2.19 levels; frame 1 differs from frame 0 by 11.3.
  constexpr Bound kAnimatedTorus{2.8, 2.7};
  EXPECT_GT(other_frame, 2.0 * kAnimatedTorus(representation)) << "the frames must differ by more than the bound";
  EXPECT_LE(error, kAnimatedTorus(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, Refraction, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

// ---- a real mesh

class OpticsCorpus : public ::testing::TestWithParam<Representation> {};

// The armadillo as a mirror and as glass, 2 views each. The impostor follows one bounce: where the
// tracer's reflected or refracted ray meets the armadillo again (its limbs, its creases), the
// impostor sees the sky instead, so the bounds sit above the sphere's.
TEST_P(OpticsCorpus, ArmadilloMatchesTheRayTracer) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("optics_armadillo");
  const TriangleMesh mesh = loadMesh(corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE));
  const Pack pack = bakePackFromMesh(mesh, "armadillo", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  double worst_mirror = 0.0, worst_glass = 0.0, worst_absorbed = 0.0;
  for (const glm::vec3 view : {glm::vec3(0.0f, 0.2f, 1.0f), glm::vec3(0.7f, 0.3f, 0.7f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const double mirror_error = meanColourError(
        renderImpostor(ctx, pack, representation, withOptics(true, false), camera, Light{}, mirror()),
        trace(mesh, camera, Light{}, {.reflection = true}, mirror()));
    const Images traced_glass = trace(mesh, camera, Light{}, {.refraction = true}, glass());
    const double glass_error = meanColourError(
        renderImpostor(ctx, pack, representation, withOptics(false, true), camera, Light{}, glass()), traced_glass);
    const Images traced_plain = trace(mesh, camera, Light{}, {}, mirror());
    const double mirror_effect = meanColourError(traced_plain, trace(mesh, camera, Light{}, {.reflection = true}, mirror()));
    const double glass_effect = meanColourError(traced_plain, traced_glass);
    // Absorption alone: the view ray straight through, Beer-Lambert over the armadillo's inside
    // intervals (its limbs one behind another), the sky behind.
    Material tinted;
    tinted.absorption_colour = {0.3f, 0.6f, 0.9f};
    tinted.absorption_density = 0.01f;  // per unit: the armadillo is ~130 units across
    const Images traced_absorbed = trace(mesh, camera, Light{}, {.absorption = true}, tinted);
    const double absorbed_error = meanColourError(
        renderImpostor(ctx, pack, representation, withOptics(false, false, true), camera, Light{}, tinted), traced_absorbed);
    const double absorbed_effect = meanColourError(traced_plain, traced_absorbed);
    std::printf("armadillo %s view (%.1f, %.1f, %.1f): mean |colour - ray tracer| mirror %.3f levels (the effect "
                "itself %.2f), glass %.3f levels (the effect itself %.2f), absorbing %.3f levels (the effect itself "
                "%.2f)\n",
                name(representation), view.x, view.y, view.z, mirror_error, mirror_effect, glass_error, glass_effect,
                absorbed_error, absorbed_effect);
    worst_mirror = std::max(worst_mirror, mirror_error);
    worst_glass = std::max(worst_glass, glass_error);
    worst_absorbed = std::max(worst_absorbed, absorbed_error);
  }
  // Seen: mirror planar 3.2-5.2, cube 3.2-3.7 levels; glass planar 18.0-20.9, cube 17.2-18.6 levels
  // (against the size of the effect itself, printed above).
  constexpr Bound kArmadilloMirror{6.5, 4.5}, kArmadilloGlass{24.0, 21.5};
  EXPECT_LE(worst_mirror, kArmadilloMirror(representation));
  EXPECT_LE(worst_glass, kArmadilloGlass(representation));
  // Absorbing: seen planar 0.35-0.39, cube 0.15-0.17 levels (the effect itself 43-47).
  constexpr Bound kArmadilloAbsorbing{0.6, 0.3};
  EXPECT_LE(worst_absorbed, kArmadilloAbsorbing(representation));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, OpticsCorpus, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

}  // namespace
}  // namespace boxcast::test
