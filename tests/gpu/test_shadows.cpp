// The `shadows` effect (runtime/shadow_pass.h, shaders/shadow_map.glsl) against the ray tracer's
// shadow rays onto other objects (raytrace/ray_tracer.h), through the command line as a user runs
// it: `render SCENE --effects shadows` with and without the effect, in --mode impostor, mesh and
// raytrace. Real meshes of the corpus stand on a ground plane and shadow it and each other; the
// demo's planet and ring shadow each other. Measured per scene: the shadow masks' IoU, acne (shadow
// where the tracer has none near) and the contact shadow where a caster meets the ground (what
// peter-panning loses).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "demo_scenes/procedural_meshes.h"
#include "effects_compare.h"
#include "render_compare.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

// Pixels where `scene` shows the surface of `part` (the same scene with only some of its objects):
// the same depth to a thousandth.
std::vector<bool> surfaceOf(const Images& scene, const Images& part) {
  std::vector<bool> on(scene.depth.size(), false);
  for (size_t p = 0; p < on.size(); ++p)
    on[p] = std::isfinite(scene.depth[p]) && std::isfinite(part.depth[p]) &&
            std::abs(scene.depth[p] - part.depth[p]) <= 1e-3f * part.depth[p];
  return on;
}

std::vector<bool> both(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::vector<bool> r(a.size());
  for (size_t p = 0; p < a.size(); ++p) r[p] = a[p] && b[p];
  return r;
}

// Pixels of `region` within `radius` of a covered pixel outside it: where a caster meets the ground.
std::vector<bool> borderOf(const std::vector<bool>& region, const Images& image, int radius) {
  const int w = int(image.color.width), h = int(image.color.height);
  std::vector<bool> border(region.size(), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!region[size_t(y) * w + x]) continue;
      for (int dy = -radius; dy <= radius && !border[size_t(y) * w + x]; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const size_t q = size_t(v) * w + u;
          if (std::isfinite(image.depth[q]) && !region[q]) {
            border[size_t(y) * w + x] = true;
            break;
          }
        }
    }
  return border;
}

struct ShadowAgreement {
  size_t truth = 0, impostor = 0;
  double iou = 0.0;
  double found = 0.0, right = 0.0;  // within 2 px: the tracer's shadow found, the impostor's right
  double acne = 0.0;     // impostor shadow with no tracer shadow within 2 px, per lit pixel of the tracer
  double contact = 0.0;  // the tracer's shadow at the casters' feet that the impostor has too
  size_t contact_pixels = 0;
};

// The masks compared over `receivers` (pixels of the surfaces that take the shadows), with
// `contact` the receivers' pixels next to a caster.
ShadowAgreement agreement(const std::vector<bool>& truth_all, const std::vector<bool>& impostor_all,
                          const std::vector<bool>& receivers, const std::vector<bool>& contact, int width) {
  const std::vector<bool> truth = both(truth_all, receivers), impostor = both(impostor_all, receivers);
  ShadowAgreement a;
  a.truth = countOf(truth);
  a.impostor = countOf(impostor);
  a.iou = maskIou(truth, impostor);
  a.found = nearMatched(truth, impostor, width, 2);
  a.right = nearMatched(impostor, truth, width, 2);
  size_t lit = 0;
  for (size_t p = 0; p < receivers.size(); ++p) lit += receivers[p] && !truth[p];
  a.acne = lit ? (1.0 - a.right) * double(a.impostor) / double(lit) : 0.0;
  const std::vector<bool> truth_contact = both(truth, contact);
  a.contact_pixels = countOf(truth_contact);
  a.contact = nearMatched(truth_contact, impostor, width, 0);
  return a;
}

void print(const char* what, const ShadowAgreement& a) {
  std::printf("%s: shadowed px tracer %zu, impostor %zu; IoU %.4f; within 2 px %.4f found, %.4f right; acne %.5f of "
              "the lit; contact %.4f of %zu px\n",
              what, a.truth, a.impostor, a.iou, a.found, a.right, a.acne, a.contact, a.contact_pixels);
}

std::string cameraJson(const glm::vec3& eye, const glm::vec3& target) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), R"("camera": {"eye": [%g, %g, %g], "target": [%g, %g, %g], "fov": 45})", eye.x, eye.y,
                eye.z, target.x, target.y, target.z);
  return buf;
}

class GroundShadows : public ::testing::TestWithParam<Representation> {};

// The armadillo and the camel (long thin legs) on a ground plane, lit from the side and above: the
// armadillo shadows the ground and the camel, the camel the ground; from two views.
TEST_P(GroundShadows, CorpusCastersMatchTheRayTracer) {
  const bool cube = GetParam() == Representation::cube;
  const fs::path dir = scratchFolder(cube ? "shadows_ground_cube" : "shadows_ground_planar");
  BakeSettings settings = bakeSettings(GetParam());
  for (const char* name : {"armadillo", "camel"})
    bakePackFromSource({corpusMeshPath(name, BOXCAST_CORPUS_CACHE), ""}, dir / name, settings);
  const std::string representation = cube ? "cube" : "planar";
  // Armadillo: a box of ~1.3 at scale 0.01, feet at y = -0.557; the camel 1.2 tall, feet there too.
  const std::string ground =
      R"({"source": "procedural:cube", "position": [0.6, -0.567, 0], "scale": [5, 0.02, 4], "albedo": [0.7, 0.7, 0.7]})";
  const std::string packs = R"("packs": [{"path": "armadillo", "representation": ")" + representation +
                            R"("}, {"path": "camel", "representation": ")" + representation + R"("}],
    "instances": [{"list": [{"pack": 0, "position": [0, 0, 0], "scale": [0.01, 0.01, 0.01]},
                            {"pack": 1, "position": [0.95, 0.042, -0.45], "scale": [1.2, 1.2, 1.2]}]}])";
  const std::string image = R"("image": {"width": 320, "height": 256})";
  double found = 1.0, right = 1.0, acne = 0.0;
  size_t truth = 0, contact_pixels = 0;
  int view = 0;
  struct View {
    glm::vec3 eye, target;
    const char* light;
    double iou, contact, mesh_iou;  // the bounds (the shadows straight down are small: more edge)
  };
  // Two views under a light from the side and above, and one under a light straight down, along
  // the boxes' axes (the casters' rays parallel to four of their faces, the ground's normal the
  // light itself).
  const char* const side_light = R"("light": {"direction": [-0.6, 0.7, 0.35]})";
  for (const View& v : {View{{0.9f, 1.6f, 3.2f}, {0.5f, -0.2f, -0.2f}, side_light, 0.93, 0.988, 0.945},
                        View{{3.0f, 1.8f, 1.6f}, {0.6f, -0.3f, -0.3f}, side_light, 0.93, 0.988, 0.945},
                        View{{0.9f, 1.6f, 3.2f}, {0.5f, -0.2f, -0.2f}, R"("light": {"direction": [0, 1, 0]})", 0.90, 0.975,
                             0.92}}) {
    const glm::vec3 eye = v.eye, target = v.target;
    const std::string light = v.light;
    const std::string name = "view" + std::to_string(view++);
    std::ofstream(dir / (name + ".json")) << "{" << cameraJson(eye, target) << ", " << image << ", " << light
                                          << R"(, "meshes": [)" << ground << "], " << packs << "}";
    std::ofstream(dir / (name + "_ground.json")) << "{" << cameraJson(eye, target) << ", " << image << ", " << light
                                                 << R"(, "meshes": [)" << ground << "]}";
    const Images traced_lit = renderSceneFile(dir, name, "raytrace", "");
    const Images traced = renderSceneFile(dir, name, "raytrace", "--effects shadows");
    const Images impostor_lit = renderSceneFile(dir, name, "impostor", "");
    const Images impostor = renderSceneFile(dir, name, "impostor", "--effects shadows");
    const Images mesh_lit = renderSceneFile(dir, name, "mesh", "");
    const Images mesh = renderSceneFile(dir, name, "mesh", "--effects shadows");
    const Images ground_only = renderSceneFile(dir, name + "_ground", "raytrace", "");
    // Every surface receives (the camel takes the armadillo's shadow); the contact is the ground's
    // pixels next to a caster.
    std::vector<bool> receivers(traced.depth.size());
    for (size_t p = 0; p < receivers.size(); ++p) receivers[p] = std::isfinite(traced.depth[p]);
    const std::vector<bool> on_ground = surfaceOf(traced, ground_only);
    const ShadowAgreement a = agreement(shadowMask(traced_lit, traced), shadowMask(impostor_lit, impostor), receivers,
                                        borderOf(on_ground, traced, 3), int(traced.color.width));
    print((representation + " " + name).c_str(), a);
    const ShadowAgreement m = agreement(shadowMask(traced_lit, traced), shadowMask(mesh_lit, mesh), receivers,
                                        borderOf(on_ground, traced, 3), int(traced.color.width));
    print(("--mode mesh " + name).c_str(), m);
    EXPECT_GE(a.iou, v.iou) << name;
    EXPECT_GE(a.contact, v.contact) << name;
    EXPECT_GE(m.iou, v.mesh_iou) << name;
    found = std::min(found, a.found);
    right = std::min(right, a.right);
    acne = std::max(acne, a.acne);
    truth += a.truth;
    contact_pixels += a.contact_pixels;
  }
  // Seen (planar and cube), the light from the side (views 0 and 1; bounds per view above):
  // IoU 0.942-0.951 (the filter's ramp and the bake's silhouettes: the impostor's shadows are 4-5 %
  // larger), contact 0.992-0.998 (0.985 with a depth bias of 12 texels, where the shadow starts 3 px
  // off the feet), --mode mesh through the same map 0.954-0.956. Straight down (view 2): IoU
  // 0.921-0.935, contact 0.985-0.999, --mode mesh 0.937. Over all three views: 12068 shadowed
  // pixels, 2227 of them at the feet; within 2 px 0.9998-1.0 of the tracer's found and 0.9990-1.0
  // of the impostor's right; acne at most 8e-5 of the lit pixels (0.26 where a surface may shadow
  // itself through the map).
  EXPECT_GT(truth, 10000u) << "the shadows cover a good part of the frame";
  EXPECT_GT(contact_pixels, 1900u) << "the casters' feet are in view";
  EXPECT_GE(found, 0.998);
  EXPECT_GE(right, 0.997);
  EXPECT_LE(acne, 3e-4);
  fs::remove_all(dir);
}


// Animated casters: four wobbling tori (4 frames at 4 fps) held still at time 0, each at the frame
// its phase picks (0 to 3), over a ground plane. The impostors cast from their own frame's tile
// (impostor_shadow.frag, animationTile); the tracer traces each torus's frame.
TEST_P(GroundShadows, AnimatedCastersShadowInTheFramesTheirPhasesPick) {
  const bool cube = GetParam() == Representation::cube;
  const fs::path dir = scratchFolder(cube ? "shadows_animated_cube" : "shadows_animated_planar");
  BakeSettings settings = bakeSettings(GetParam());
  settings.deform = Deformation::kWobble;
  settings.frame_count = 4;
  settings.frames_per_second = 4;
  const std::string torus = std::string(kProceduralPrefix) + "torus";
  bakePackFromMesh(*proceduralMesh(torus), torus, dir / "torus", settings);
  auto scene = [&](const char* name, bool phased) {
    std::string list;
    for (int i = 0; i < 4; ++i)
      list += std::string(i ? ", " : "") + R"({"position": [)" + std::to_string(-3.3 + 2.2 * i) +
              R"(, 0, 0], "rotation": [0.3827, 0, 0, 0.9239], "phase": )" + std::to_string(phased ? 0.25 * i : 0.0) + "}";
    std::ofstream(dir / (std::string(name) + ".json"))
        << "{" << cameraJson({0.0f, 5.5f, 4.5f}, {0.0f, -0.5f, 0.0f}) << R"(, "image": {"width": 384, "height": 256},
          "light": {"direction": [0.5, 1, 0.3]},
          "meshes": [{"source": "procedural:cube", "position": [0, -1.25, 0], "scale": [10, 0.1, 6]}],
          "packs": [{"path": "torus", "representation": ")" << (cube ? "cube" : "planar") << R"("}],
          "instances": [{"list": [)" << list << R"(]}], "effects": ["shadows"]})";
  };
  scene("phased", true);
  scene("frame0", false);
  const std::string no_effect = "--effects animation";  // the list without shadows (and playing: time 0)
  const std::vector<bool> truth =
      shadowMask(renderSceneFile(dir, "phased", "raytrace", no_effect), renderSceneFile(dir, "phased", "raytrace", ""));
  const std::vector<bool> frame0 =
      shadowMask(renderSceneFile(dir, "frame0", "raytrace", no_effect), renderSceneFile(dir, "frame0", "raytrace", ""));
  const Images impostor_lit = renderSceneFile(dir, "phased", "impostor", no_effect);
  const std::vector<bool> impostor = shadowMask(impostor_lit, renderSceneFile(dir, "phased", "impostor", ""));
  std::vector<bool> ground(truth.size());
  for (size_t p = 0; p < ground.size(); ++p) ground[p] = std::isfinite(impostor_lit.depth[p]);
  const ShadowAgreement a = agreement(truth, impostor, ground, std::vector<bool>(truth.size(), false), 384);
  print(cube ? "wobbling tori, cube" : "wobbling tori, planar", a);
  const double frames_differ = maskIou(truth, frame0);
  std::printf("the tracer's shadows with every torus at frame 0: IoU %.4f against the phased ones\n", frames_differ);
  // Seen: IoU 0.966 (planar and cube), within 2 px 1.0 found and 0.995 right; every torus's
  // shadow at frame 0 would be 0.938 off the tracer's own.
  EXPECT_GT(a.truth, 6000u);
  EXPECT_GE(a.iou, 0.955);
  EXPECT_GE(a.found, 0.995);
  EXPECT_GE(a.right, 0.99);
  EXPECT_LE(frames_differ, 0.95) << "the frames must differ in their shadows";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, GroundShadows, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

// The demo's scene, smaller: the planet and a ring of 4000 asteroids under the demo's low light.
// From above the far side, the planet's shadow across the ring; from below the near side, the
// ring's shadow on the planet (a band of dappled shade south of its equator).
TEST(RingShadows, ThePlanetAndTheRingShadowEachOtherAsTheRayTracerSees) {
  const fs::path dir = scratchFolder("shadows_ring");
  BakeSettings still;
  still.bake_cube = false;
  for (int k = 0; k < 2; ++k) {
    const std::string asteroid = std::string(kProceduralPrefix) + "asteroid:" + std::to_string(k);
    bakePackFromMesh(*proceduralMesh(asteroid), asteroid, dir / ("asteroid_" + std::to_string(k)), still);
  }
  const std::string image = R"("image": {"width": 384, "height": 288, "background": [0.01, 0.01, 0.03, 1]})";
  const std::string light = R"("light": {"direction": [1, 0.3, 0.4]})";
  const std::string planet =
      R"("meshes": [{"source": "procedural:sphere", "scale": [10, 10, 10], "albedo": [0.25, 0.4, 0.7]}])";
  const std::string ring = R"("packs": [{"path": "asteroid_0", "albedo": [1.07, 0.96, 0.85]},
              {"path": "asteroid_1", "albedo": [1.13, 1.09, 1.04]}],
    "instances": [{"simulation": "asteroid-ring", "count": 4000, "seed": 1, "packs": [0, 1]}])";
  struct View {
    const char* name;
    glm::vec3 eye, target;
    bool on_planet;  // the receivers measured: the planet's pixels, or the ring's
    double iou, found, right, acne;  // the bounds
  };
  // Seen: the planet on the ring IoU 0.859 (--mode mesh 0.889), within 2 px 0.995 found and 0.978
  // right, acne 0.0093 of the lit ring (asteroids on asteroids, a few pixels each); the ring on the
  // planet IoU 0.871 (--mode mesh 0.870), 1.0 found and right, no acne. The map's shadows are 9-13 %
  // larger than the tracer's in both modes: the filter's ramp widens every edge by a fraction of a
  // pixel, and the shade is many blobs a few pixels across.
  for (const View& v : {View{"planet_on_ring", {-6.0f, 48.0f, 26.0f}, {-9.0f, 0.0f, -5.0f}, false, 0.83, 0.99, 0.97, 0.012},
                        View{"ring_on_planet", {34.0f, -9.0f, 30.0f}, {0.0f, -2.0f, 0.0f}, true, 0.85, 0.995, 0.995, 1e-3}}) {
    const std::string camera = cameraJson(v.eye, v.target);
    std::ofstream(dir / (std::string(v.name) + ".json")) << "{" << camera << ", " << image << ", " << light << ", "
                                                          << planet << ", " << ring << "}";
    std::ofstream(dir / (std::string(v.name) + "_planet.json")) << "{" << camera << ", " << image << ", " << light
                                                                 << ", " << planet << "}";
    const Images traced_lit = renderSceneFile(dir, v.name, "raytrace", "");
    const Images traced = renderSceneFile(dir, v.name, "raytrace", "--effects shadows");
    const Images impostor_lit = renderSceneFile(dir, v.name, "impostor", "");
    const Images impostor = renderSceneFile(dir, v.name, "impostor", "--effects shadows");
    const std::vector<bool> on_planet = surfaceOf(traced, renderSceneFile(dir, std::string(v.name) + "_planet", "raytrace", ""));
    std::vector<bool> receivers(on_planet.size());
    for (size_t p = 0; p < receivers.size(); ++p)
      receivers[p] = v.on_planet ? on_planet[p] : std::isfinite(traced.depth[p]) && !on_planet[p];
    const ShadowAgreement a = agreement(shadowMask(traced_lit, traced), shadowMask(impostor_lit, impostor), receivers,
                                        std::vector<bool>(receivers.size(), false), int(traced.color.width));
    print(v.name, a);
    const ShadowAgreement m = agreement(shadowMask(traced_lit, traced),
                                        shadowMask(renderSceneFile(dir, v.name, "mesh", ""), renderSceneFile(dir, v.name, "mesh", "--effects shadows")),
                                        receivers, std::vector<bool>(receivers.size(), false), int(traced.color.width));
    print((std::string("--mode mesh ") + v.name).c_str(), m);
    EXPECT_GT(a.truth, 2500u) << v.name;
    EXPECT_GE(a.iou, v.iou) << v.name;
    EXPECT_GE(a.found, v.found) << v.name;
    EXPECT_GE(a.right, v.right) << v.name;
    EXPECT_LE(a.acne, v.acne) << v.name;
    EXPECT_GE(m.iou, 0.85) << v.name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
