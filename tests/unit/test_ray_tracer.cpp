// The CPU ray tracer (raytrace/), the ground truth of the effects, held to analytic answers: a
// sphere's depth and silhouette, a shadow known to fall, and reflection, refraction (entry and
// exit bends, total internal reflection) and absorption on slabs and spheres, where the path is
// known in closed form. A probe environment records the directions of the rays that leave.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "core/image_codec.h"
#include "core/input_error.h"
#include "demo_scenes/shapes.h"
#include "raytrace/optics.h"
#include "raytrace/environment.h"
#include "raytrace/ray_tracer.h"
#include "scene/scene.h"

namespace boxcast {
namespace {

// Red for rays leaving toward +z, green for the rest; remembers every direction it was asked for.
class ProbeEnvironment : public Environment {
 public:
  glm::vec3 radiance(glm::vec3 d) const override {
    seen.push_back(d);
    return constant ? glm::vec3(1.0f) : d.z > 0.0f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  }
  bool constant = false;
  mutable std::vector<glm::vec3> seen;
};

float angleBetween(glm::vec3 a, glm::vec3 b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f));
}

// One object (a glass or mirror shape at the origin) in a traced scene.
struct OneObject {
  TracedScene scene;
  OneObject(TriangleMesh mesh, const Material& material) {
    scene.addObject({scene.addMesh(std::move(mesh)), glm::mat4(1.0f), glm::vec3(1.0f), material});
    scene.commit();
  }
};

TraceSettings withEffects(bool reflection, bool refraction, bool absorption) {
  TraceSettings s;
  s.effects.reflection = reflection;
  s.effects.refraction = refraction;
  s.effects.absorption = absorption;
  return s;
}

TEST(Optics, SchlickAtNormalIncidenceIsTheDielectricsReflectance) {
  for (const float ior : {1.1f, 1.33f, 1.5f, 2.42f}) {
    Material m;
    m.ior = ior;
    const float expected = ((ior - 1.0f) / (ior + 1.0f)) * ((ior - 1.0f) / (ior + 1.0f));
    EXPECT_FLOAT_EQ(schlickReflectance(1.0f, m.normalReflectance()), expected) << ior;
    EXPECT_FLOAT_EQ(schlickReflectance(0.0f, m.normalReflectance()), 1.0f) << "grazing: all reflected";
  }
}

TEST(Optics, SnellHoldsAndTotalInternalReflectionStartsAtTheCriticalAngle) {
  const glm::vec3 n(0, 0, 1);
  for (int k = 0; k < 89; ++k) {
    const float a = glm::radians(float(k));
    const glm::vec3 d(std::sin(a), 0.0f, -std::cos(a));
    glm::vec3 t;
    ASSERT_TRUE(refractDirection(d, n, 1.0f / 1.5f, t));  // into glass: always
    EXPECT_NEAR(std::sin(a), 1.5f * std::sqrt(t.x * t.x + t.y * t.y), 2e-6f) << k;
    EXPECT_LT(t.z, 0.0f);
    const float critical = std::asin(1.0f / 1.5f);
    const bool leaves = refractDirection(d, n, 1.5f, t);  // out of glass
    if (std::abs(a - critical) > 1e-4f) {
      EXPECT_EQ(leaves, a < critical) << k;
    }
    if (leaves) {
      EXPECT_NEAR(1.5f * std::sin(a), std::sqrt(t.x * t.x + t.y * t.y), 2e-6f) << k;
    }
  }
}

// The camera ray of every pixel against the analytic sphere the mesh approximates: coverage and
// view depth. Rays are built here independently, by unprojecting the pixel centre through the
// camera's own projection (what the rasteriser inverts).
TEST(RayTracer, SphereDepthAndSilhouetteMatchTheAnalyticSphere) {
  TracedScene scene;
  scene.addObject({scene.addMesh(makeSphere(1.0f, 192)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
  scene.commit();
  Camera camera;
  camera.eye = {0.3f, 0.4f, 4.0f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.01f;
  const uint32_t w = 200, h = 150;
  const glm::dmat4 inverse_view_proj = glm::inverse(glm::dmat4(camera.projection(float(w) / float(h)) * camera.view()));
  const glm::dvec3 eye(camera.eye), forward = glm::normalize(glm::dvec3(camera.target - camera.eye));
  ProceduralSky sky;
  const TraceSettings settings;
  size_t disagree = 0, covered = 0;
  double worst = 0.0;
  std::vector<double> errors;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const glm::dvec4 near_point =
          inverse_view_proj * glm::dvec4(2.0 * (x + 0.5) / w - 1.0, 2.0 * (y + 0.5) / h - 1.0, 1.0, 1.0);
      const glm::dvec3 d = glm::normalize(glm::dvec3(near_point) / near_point.w - eye);
      const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0, disc = b * b - c;
      const bool analytic_hit = disc >= 0.0;
      const TracedPixel p = tracePixel(scene, sky, settings, cameraRay(camera, w, h, x, y));
      const bool traced_hit = std::isfinite(p.view_depth);
      covered += analytic_hit || traced_hit;
      disagree += analytic_hit != traced_hit;
      if (!analytic_hit || !traced_hit) continue;
      const double t = -b - std::sqrt(disc);
      const glm::dvec3 hit = eye + t * d;
      const double depth = glm::dot(hit - eye, forward);
      const double cos_incidence = -glm::dot(d, hit);  // the unit sphere's normal is the point
      const double error = std::abs(double(p.view_depth) - depth);
      errors.push_back(error);
      if (cos_incidence > 0.3) worst = std::max(worst, error);
    }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  std::printf("sphere: %zu of %zu covered pixels disagree with the disc; depth error median %.2e, worst %.2e "
              "(incidence cosine > 0.3)\n", disagree, covered, median, worst);
  EXPECT_GT(covered, 6000u);
  // The mesh is inscribed: it falls inside the disc by a ten-thousandth of the radius (well under a
  // pixel), so only a pixel whose centre lies that close to the rim may differ.
  EXPECT_LE(disagree, 2u);
  // A flat facet lies at most 1 - cos(pi / 192) * cos(pi / 96) inside the sphere along the normal.
  const double sag = 1.0 - std::cos(std::numbers::pi / 192) * std::cos(std::numbers::pi / 96);
  EXPECT_LE(worst, sag / 0.3);
  EXPECT_LE(median, sag);
  EXPECT_GT(median, 0.0) << "a facet cannot match the sphere everywhere: the comparison is not with itself";
}

// The image is the pixels: traceImage writes what tracePixel gives, rounded as UNORM8.
TEST(RayTracer, ImageIsItsPixelsOnEveryThreadCount) {
  TracedScene scene;
  scene.addObject({scene.addMesh(makeTorus(1.0f, 0.4f, 64, 32)), glm::mat4(1.0f), glm::vec3(0.9f, 0.5f, 0.2f),
                   std::nullopt});
  scene.commit();
  Camera camera;
  camera.eye = {1.0f, 2.0f, 3.0f};
  ProceduralSky sky;
  TraceSettings settings;
  settings.background = {0.1f, 0.2f, 0.3f, 0.0f};
  settings.threads = 1;
  const TracedImage one = traceImage(scene, sky, settings, camera, 64, 48);
  settings.threads = 3;
  const TracedImage three = traceImage(scene, sky, settings, camera, 64, 48);
  EXPECT_EQ(one.rgba, three.rgba);
  EXPECT_EQ(0, std::memcmp(one.view_depth.data(), three.view_depth.data(), one.view_depth.size() * sizeof(float)));
  const uint32_t x = 40, y = 20;
  const TracedPixel p = tracePixel(scene, sky, settings, cameraRay(camera, 64, 48, x, y));
  for (int c = 0; c < 4; ++c)
    EXPECT_EQ(one.rgba[4 * (y * 64 + x) + c], uint8_t(std::lround(std::clamp(p.color[c], 0.0f, 1.0f) * 255.0f)));
  EXPECT_EQ(one.rgba[3], 0) << "corner: the background, alpha 0";
  EXPECT_EQ(one.rgba[0], 26);
}

// A sphere above a ground slab, the light straight above: the point under the sphere is in its
// shadow, a point three units away is not. `shadows` casts it onto the ground (another object);
// `self-shadowing` alone does not, unless sphere and ground are one object.
TEST(RayTracer, ShadowFallsWhereTheLightIsBlocked) {
  auto ground_and_sphere = [](bool one_object) {
    TriangleMesh ground = makeCube(1.0f);
    for (glm::vec3& p : ground.positions) p = p * glm::vec3(20.0f, 0.2f, 20.0f) - glm::vec3(0.0f, 0.1f, 0.0f);
    TriangleMesh sphere = makeSphere(1.0f, 64);
    for (glm::vec3& p : sphere.positions) p += glm::vec3(0.0f, 2.0f, 0.0f);
    auto scene = std::make_unique<TracedScene>();
    if (one_object) {  // the ground's triangles appended to the sphere's
      const uint32_t base = uint32_t(sphere.positions.size());
      sphere.positions.insert(sphere.positions.end(), ground.positions.begin(), ground.positions.end());
      for (glm::uvec3 t : ground.triangles) sphere.triangles.push_back(t + base);
      sphere.corner_normals.insert(sphere.corner_normals.end(), ground.corner_normals.begin(), ground.corner_normals.end());
      scene->addObject({scene->addMesh(std::move(sphere)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
    } else {
      scene->addObject({scene->addMesh(std::move(ground)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
      scene->addObject({scene->addMesh(std::move(sphere)), glm::mat4(1.0f), glm::vec3(1.0f), std::nullopt});
    }
    scene->commit();
    return scene;
  };
  const glm::vec3 eye(0.0f, 8.0f, 6.0f);
  const glm::vec3 under_sphere(0.2f, 0.0f, 0.1f), in_the_open(3.0f, 0.0f, 3.0f);
  ProceduralSky sky;
  TraceSettings settings;
  settings.light.direction_to_light = {0.0f, 1.0f, 0.0f};
  auto shade = [&](const TracedScene& scene, glm::vec3 point, bool shadows, bool self_shadowing) {
    settings.effects.shadows = shadows;
    settings.effects.self_shadowing = self_shadowing;
    return traceRadiance(scene, sky, settings, eye, glm::normalize(point - eye));
  };
  const float dark = kDefaultAlbedo * settings.light.ambient;  // the ground's grey, ambient only
  const auto two = ground_and_sphere(false), one = ground_and_sphere(true);
  EXPECT_NEAR(shade(*two, under_sphere, true, false).g, dark, 1e-6f);
  EXPECT_NEAR(shade(*two, under_sphere, true, true).g, dark, 1e-6f);
  EXPECT_NEAR(shade(*one, under_sphere, false, true).g, dark, 1e-6f);
  const float lit = shade(*two, under_sphere, false, false).g;
  EXPECT_GT(lit, kDefaultAlbedo * (settings.light.ambient + 0.8f));
  EXPECT_FLOAT_EQ(shade(*two, under_sphere, false, true).g, lit) << "self-shadowing: the sphere is another object";
  EXPECT_FLOAT_EQ(shade(*one, under_sphere, true, false).g, lit) << "shadows: the sphere is the same object";
  const float open_lit = shade(*two, in_the_open, false, false).g;
  EXPECT_GT(open_lit, kDefaultAlbedo * (settings.light.ambient + 0.8f));
  for (const bool shadows : {false, true})
    for (const bool self : {false, true}) {
      EXPECT_FLOAT_EQ(shade(*two, in_the_open, shadows, self).g, open_lit);
      EXPECT_FLOAT_EQ(shade(*one, in_the_open, shadows, self).g, open_lit);
    }
}

Material glass(float density = 0.0f, glm::vec3 colour = glm::vec3(1.0f)) {
  Material m;
  m.ior = 1.5f;
  m.absorption_density = density;
  m.absorption_colour = colour;
  return m;
}

// A cube of edge 2 seen head on: the ray crosses 2 units of glass and leaves undeviated, each
// channel attenuated by exp(-density (1 - colour) 2) exactly (no reflection asked for).
TEST(RayTracer, SlabAtNormalIncidenceExitsUndeviatedAndAttenuatedByBeerLambert) {
  const glm::vec3 colour(0.0f, 0.5f, 1.0f);
  OneObject slab(makeCube(2.0f), glass(0.7f, colour));
  ProbeEnvironment probe;
  probe.constant = true;
  const glm::vec3 r = traceRadiance(slab.scene, probe, withEffects(false, true, true), {0.3f, 0.2f, 5.0f}, {0, 0, -1});
  ASSERT_EQ(probe.seen.size(), 1u);
  EXPECT_LT(angleBetween(probe.seen[0], {0, 0, -1}), 1e-6f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], std::exp(-0.7f * (1.0f - colour[c]) * 2.0f), 1e-6f) << c;
}

// Oblique through the same slab: the exit bend undoes the entry bend (parallel faces), and the
// path inside is the refracted one, 2 / cos(theta_t) long.
TEST(RayTracer, ObliqueSlabExitsParallelAfterTheRefractedPath) {
  OneObject slab(makeCube(2.0f), glass(0.5f, glm::vec3(0.0f)));
  ProbeEnvironment probe;
  probe.constant = true;
  const glm::vec3 d = glm::normalize(glm::vec3(0.5f, 0.0f, -1.0f));
  const glm::vec3 entry(-0.5f, 0.1f, 1.0f);
  const glm::vec3 r = traceRadiance(slab.scene, probe, withEffects(false, true, true), entry - 5.0f * d, d);
  ASSERT_EQ(probe.seen.size(), 1u);
  EXPECT_LT(angleBetween(probe.seen[0], d), 1e-5f);
  const float sin_t = std::sqrt(d.x * d.x + d.y * d.y) / 1.5f;
  const float inside = 2.0f / std::sqrt(1.0f - sin_t * sin_t);
  EXPECT_NEAR(r.r, std::exp(-0.5f * inside), 1e-5f);
  EXPECT_GT(std::abs(r.r - std::exp(-0.5f * 2.0f / -d.z)), 1e-2f) << "the unbent path would be told apart";
}

// In at 80 degrees through the top of the cube, the refracted ray meets the side at 49 degrees,
// beyond glass's critical 41.8: it reflects whole, then leaves through the bottom at 41 degrees,
// back out at 80, mirrored in x.
TEST(RayTracer, TotalInternalReflectionAtTheSideThenExitThroughTheBottom) {
  OneObject cube(makeCube(2.0f), glass());
  ProbeEnvironment probe;
  const float a = glm::radians(80.0f);
  const glm::vec3 d(std::sin(a), -std::cos(a), 0.0f);
  const glm::vec3 entry(0.2f, 1.0f, 0.1f);
  traceRadiance(cube.scene, probe, withEffects(false, true, false), entry - 5.0f * d, d);
  ASSERT_EQ(probe.seen.size(), 1u);
  EXPECT_LT(angleBetween(probe.seen[0], glm::vec3(-d.x, d.y, 0.0f)), 1e-5f);
}

// A mirror (reflectivity 1) sphere: the ray leaves along d - 2 (d.n) n of the analytic normal
// there, to the tessellation's accuracy, and shows exactly what the environment has that way.
TEST(RayTracer, MirrorSphereReflectsTheEnvironmentAlongTheReflectionFormula) {
  Material mirror;
  mirror.reflectivity = 1.0f;
  OneObject sphere(makeSphere(1.0f, 192), mirror);
  ProbeEnvironment probe;
  const glm::vec3 r =
      traceRadiance(sphere.scene, probe, withEffects(true, false, false), {0.3f, 0.4f, 5.0f}, {0, 0, -1});
  ASSERT_EQ(probe.seen.size(), 1u);
  const glm::vec3 n(0.3f, 0.4f, std::sqrt(1.0f - 0.25f));
  const glm::vec3 expected = glm::vec3(0, 0, -1) + 2.0f * n.z * n;
  std::printf("mirror sphere: reflected direction %.2e rad off the analytic one\n", angleBetween(probe.seen[0], expected));
  EXPECT_LT(angleBetween(probe.seen[0], expected), 2e-3f);
  EXPECT_EQ(r, glm::vec3(1, 0, 0));
}

// Glass cube head on, reflection and refraction: Schlick gives F = 0.04 at each face, and the
// light bouncing between the faces sums to 2F / (1 + F) back (red, +z) and (1 - F) / (1 + F)
// through (green), up to the branches the tracer leaves out (each under a ten-thousandth).
TEST(RayTracer, GlassAtNormalIncidenceSplitsBySchlick) {
  OneObject cube(makeCube(2.0f), glass());
  ProbeEnvironment probe;
  const glm::vec3 r = traceRadiance(cube.scene, probe, withEffects(true, true, false), {0.3f, 0.2f, 5.0f}, {0, 0, -1});
  const float f = 0.04f;
  EXPECT_NEAR(r.r, 2.0f * f / (1.0f + f), 1e-4f);
  EXPECT_NEAR(r.g, (1.0f - f) / (1.0f + f), 1e-4f);
}

// A glass sphere turns a ray at height b by 2 (theta_i - theta_t) toward the axis
// (sin theta_i = b, sin theta_t = b / n), the path through it symmetric.
TEST(RayTracer, GlassSphereExitDirectionIsTheAnalyticDeviation) {
  OneObject sphere(makeSphere(1.0f, 256), glass());
  for (const float b : {0.2f, 0.5f, 0.8f}) {
    ProbeEnvironment probe;
    traceRadiance(sphere.scene, probe, withEffects(false, true, false), {b, 0.0f, 5.0f}, {0, 0, -1});
    ASSERT_EQ(probe.seen.size(), 1u) << b;
    const float deviation = 2.0f * (std::asin(b) - std::asin(b / 1.5f));
    const glm::vec3 expected(-std::sin(deviation), 0.0f, -std::cos(deviation));
    std::printf("glass sphere, b = %.1f: exit direction %.2e rad off the analytic one (deviation %.3f rad)\n", b,
                angleBetween(probe.seen[0], expected), deviation);
    EXPECT_LT(angleBetween(probe.seen[0], expected), 2e-3f) << b;
  }
}

// Absorption alone (no bend): a chord at height b through the unit sphere is 2 sqrt(1 - b^2) long.
TEST(RayTracer, AbsorptionFollowsTheSphereChord) {
  OneObject sphere(makeSphere(1.0f, 256), glass(1.0f, glm::vec3(0.0f)));
  for (const float b : {0.0f, 0.3f, 0.6f, 0.9f}) {
    ProbeEnvironment probe;
    probe.constant = true;
    const glm::vec3 r =
        traceRadiance(sphere.scene, probe, withEffects(false, false, true), {b, 0.013f, 5.0f}, {0, 0, -1});
    const float chord = 2.0f * std::sqrt(1.0f - b * b - 0.013f * 0.013f);
    std::printf("chord at b = %.1f: %.6f traced, %.6f analytic\n", b, -std::log(r.r), chord);
    EXPECT_NEAR(-std::log(r.r), chord, 2e-3f * chord) << b;
    ASSERT_EQ(probe.seen.size(), 1u);
    EXPECT_LT(angleBetween(probe.seen[0], {0, 0, -1}), 1e-6f) << "no refraction asked for: no bend";
  }
}

// The equirectangular lookup: each texel's centre direction reads that texel, -z is the middle
// column, the zenith the top row, and longitude wraps.
TEST(Environment, EquirectangularTexelCentresReadTheirTexel) {
  const int w = 8, h = 4;
  std::vector<glm::vec3> rgb;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rgb.push_back({float(x), float(y), 1.0f});
  const EquirectangularEnvironment env(w, h, rgb);
  const float pi = std::numbers::pi_v<float>;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float phi = ((x + 0.5f) / w - 0.5f) * 2.0f * pi, theta = (y + 0.5f) / h * pi;
      const glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const glm::vec3 c = env.radiance(d);
      EXPECT_NEAR(c.x, float(x), 1e-4f) << x << "," << y;
      EXPECT_NEAR(c.y, float(y), 1e-4f) << x << "," << y;
    }
  EXPECT_NEAR(env.radiance({0, 0, -1}).x, 3.5f, 1e-5f) << "-z: between the two middle columns";
  EXPECT_NEAR(env.radiance({0, 0, 1}).x, 3.5f, 1e-4f) << "+z: across the seam, halfway from 7 back to 0";
}

// An environment file is read as it was written: a float EXR's RGB, and a one-channel PNG as grey.
TEST(Environment, ImageFilesReadAsWritten) {
  const auto dir = std::filesystem::temp_directory_path() / ("boxcast_env_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int w = 8, h = 4;
  std::vector<float> rgb;
  std::vector<uint8_t> grey;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      rgb.insert(rgb.end(), {float(x), float(y), 2.5f});
      grey.push_back(uint8_t(30 * x + y));
    }
  imageCodec().write(dir / "sky.exr", dir / "sky.exr", {w, h, 3, SampleType::Float, {}}, SampleType::Float, rgb.data());
  imageCodec().write(dir / "sky.png", dir / "sky.png", {w, h, 1, SampleType::UInt8, {}}, SampleType::UInt8, grey.data());
  const EquirectangularEnvironment exr(dir / "sky.exr"), png(dir / "sky.png");
  const float pi = std::numbers::pi_v<float>;
  const float theta = 2.5f / h * pi;  // texel row 2's centre
  const float phi = (5.5f / w - 0.5f) * 2.0f * pi;  // column 5's
  const glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
  const glm::vec3 e = exr.radiance(d);
  EXPECT_NEAR(e.x, 5.0f, 1e-4f);
  EXPECT_NEAR(e.y, 2.0f, 1e-4f);
  EXPECT_NEAR(e.z, 2.5f, 1e-4f);
  const glm::vec3 g = png.radiance(d);
  EXPECT_NEAR(g.x, (30 * 5 + 2) / 255.0f, 1e-4f);
  EXPECT_EQ(g.x, g.z);
  std::filesystem::remove_all(dir);
}

// The direction through face f's point (u, v) in [0, 1]^2: the inverse of the face selection
// CubeFacesEnvironment makes (the Vulkan specification's table).
glm::vec3 cubeFaceDirection(int f, float u, float v) {
  const float sc = 2.0f * u - 1.0f, tc = 2.0f * v - 1.0f;
  const glm::vec3 d[6] = {{1, -tc, -sc}, {-1, -tc, sc}, {sc, 1, tc}, {sc, -1, -tc}, {sc, -tc, 1}, {-sc, -tc, -1}};
  return glm::normalize(d[f]);
}

// Six faces painted with a smooth function of the direction: every texel centre reads its own
// texel, any direction reads the function to within bilinear filtering's error, faces meet at
// their seams, and the files of a scene's "faces" read the same.
TEST(Environment, CubeFacesReadTheDirectionTheyWerePaintedWith) {
  const int n = 16;
  const auto paint = [](glm::vec3 d) { return 0.5f + 0.5f * glm::normalize(d); };
  std::array<std::vector<glm::vec3>, 6> faces;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) faces[size_t(f)].push_back(paint(cubeFaceDirection(f, (x + 0.5f) / n, (y + 0.5f) / n)));
  const CubeFacesEnvironment env(n, faces);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::vec3 want = faces[size_t(f)][size_t(y * n + x)];
        const glm::vec3 got = env.radiance(cubeFaceDirection(f, (x + 0.5f) / n, (y + 0.5f) / n));
        ASSERT_LT(glm::length(got - want), 1e-5f) << "face " << f << " texel " << x << "," << y;
      }
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  float worst = 0.0f;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 d = glm::normalize(glm::vec3(normal(rng), normal(rng), normal(rng)));
    worst = std::max(worst, glm::length(env.radiance(d) - paint(d)));
  }
  // Bilinear between texel centres a sixteenth of a face apart, and clamped within the outer half
  // texel: seen 0.016.
  std::printf("cube faces: worst bilinear error %.4f\n", worst);
  EXPECT_LT(worst, 0.02f);

  const auto dir = std::filesystem::temp_directory_path() / ("boxcast_faces_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  SceneEnvironment scene;
  for (int f = 0; f < 6; ++f) {
    std::vector<float> rgb;
    for (const glm::vec3& c : faces[size_t(f)]) rgb.insert(rgb.end(), {c.x, c.y, c.z});
    const auto file = dir / ("face" + std::to_string(f) + ".exr");
    imageCodec().write(file, file, {n, n, 3, SampleType::Float, {}}, SampleType::Float, rgb.data());
    scene.faces.push_back(file.string());
  }
  const std::unique_ptr<Environment> read = makeEnvironment(scene);
  for (const glm::vec3 d : {glm::vec3(1, 0.2f, 0.1f), glm::vec3(-0.3f, -1, 0.5f), glm::vec3(0.1f, 0.4f, -1)})
    EXPECT_LT(glm::length(read->radiance(d) - env.radiance(d)), 1e-6f);
  // A face of another size, and one not square, are refused naming the file.
  std::vector<float> small(size_t(8 * 8 * 3), 0.5f), wide(size_t(16 * 8 * 3), 0.5f);
  imageCodec().write(dir / "small.exr", dir / "small.exr", {8, 8, 3, SampleType::Float, {}}, SampleType::Float, small.data());
  imageCodec().write(dir / "wide.exr", dir / "wide.exr", {16, 8, 3, SampleType::Float, {}}, SampleType::Float, wide.data());
  for (const char* bad : {"small.exr", "wide.exr"}) {
    SceneEnvironment broken = scene;
    broken.faces[3] = (dir / bad).string();
    try {
      makeEnvironment(broken);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boxcast
