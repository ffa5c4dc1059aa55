// The impostor effects (shaders/impostor_effects.glsl) against the ray tracer of the mesh itself
// (raytrace/ray_tracer.h): self-shadowing's shadow mask and its absence of acne, absorption's colour
// through the volume against the tracer and the analytic chord of a sphere; and that a scene which
// asks for no effect builds the pipelines it built before effects existed (reflection and
// refraction: test_optics.cpp).
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "demo_scenes/shapes.h"
#include "raytrace/ray_tracer.h"
#include "effects_compare.h"
#include "render_compare.h"
#include "runtime/vk_context.h"
#include "sky.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

ImpostorVariant selfShadowing(float offset_cells = kDefaultShadowOffsetCells) {
  ImpostorVariant v;
  v.self_shadowing = true;
  v.shadow_offset_cells = offset_cells;
  return v;
}

// A light low across the torus's ring, so that its near side shadows its far side.
Light sideLight() {
  Light light;
  light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.35f, 0.2f));
  return light;
}


class SelfShadowing : public ::testing::TestWithParam<Representation> {};

// The torus shadowing itself: the impostor's shadowed pixels against the ray tracer's, from three
// views, through the box pass and through the small-instance pass (the same shader code).
TEST_P(SelfShadowing, TorusShadowMaskMatchesTheRayTracer) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_torus");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const Pack pack = bakePackFromMesh(torus, "torus", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  const Light light = sideLight();
  double worst_box = 1.0, worst_small = 1.0;
  for (const glm::vec3 view : {glm::vec3(0.3f, 1.0f, 0.5f), glm::vec3(-0.6f, 0.8f, 0.4f), glm::vec3(0.2f, 0.5f, -1.0f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const std::vector<bool> truth =
        shadowMask(trace(torus, camera, light, {}), trace(torus, camera, light, {.self_shadowing = true}));
    const Images lit = renderImpostor(ctx, pack, representation, {}, camera, light);
    const std::vector<bool> box = shadowMask(lit, renderImpostor(ctx, pack, representation, selfShadowing(), camera, light));
    const std::vector<bool> small = shadowMask(
        renderImpostor(ctx, pack, representation, {}, camera, light, {}, 1e6f),
        renderImpostor(ctx, pack, representation, selfShadowing(), camera, light, {}, 1e6f));
    const double iou_box = maskIou(box, truth), iou_small = maskIou(small, truth);
    std::printf("torus %s view (%.1f, %.1f, %.1f): shadowed px ray tracer %zu, box pass %zu (IoU %.4f), "
                "small-instance pass %zu (IoU %.4f)\n",
                representation == Representation::cube ? "cube" : "planar", view.x, view.y, view.z, countOf(truth),
                countOf(box), iou_box, countOf(small), iou_small);
    ASSERT_GT(countOf(truth), 300u) << "the view must show the torus's own shadow";
    worst_box = std::min(worst_box, iou_box);
    worst_small = std::min(worst_small, iou_small);
  }
  EXPECT_GE(worst_box, 0.95);
  EXPECT_GE(worst_small, 0.95);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// The light's part each pixel loses to its shadow, summed over three channels (8-bit levels), where
// both images cover it; -1 elsewhere.
std::vector<int> shadowLoss(const Images& lit, const Images& shadowed) {
  std::vector<int> loss(lit.depth.size(), -1);
  for (size_t p = 0; p < loss.size(); ++p) {
    if (!std::isfinite(lit.depth[p]) || !std::isfinite(shadowed.depth[p])) continue;
    loss[p] = 0;
    for (int c = 0; c < 3; ++c) loss[p] += int(lit.color.rgba[4 * p + c]) - int(shadowed.color.rgba[4 * p + c]);
  }
  return loss;
}

// Mean |a - b| over the pixels both cover where either loses more than kShadowLevels (the shadows:
// elsewhere both lose nothing), and how many of a's lie in a penumbra (lose a part of the light,
// neither none nor nearly all of what the darkest pixel loses).
struct LossAgreement {
  double mean_abs = 0.0;
  size_t penumbra = 0;
};
LossAgreement lossAgreement(const std::vector<int>& a, const std::vector<int>& b) {
  const int darkest = *std::max_element(a.begin(), a.end());
  double sum = 0.0;
  size_t both = 0, penumbra = 0;
  for (size_t p = 0; p < a.size(); ++p) {
    if (a[p] < 0 || b[p] < 0 || std::max(a[p], b[p]) <= kShadowLevels) continue;
    ++both;
    sum += std::abs(a[p] - b[p]);
    penumbra += a[p] > kShadowLevels && a[p] < darkest - 3 * kShadowLevels;
  }
  return {both ? sum / double(both) : 0.0, penumbra};
}

// A soft light (a disc of 6 degrees, 16 samples): the torus's penumbra against the ray tracer's
// over the same directions (light_disc.h), from two views. A hard shadow in its place is held to
// differ by more, so the test sees the penumbra and not only the umbra.
TEST_P(SelfShadowing, SoftTorusShadowFollowsTheRayTracersPenumbra) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_soft");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const Pack pack = bakePackFromMesh(torus, "torus", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  Light soft = sideLight();
  soft.angular_radius = glm::radians(6.0f);
  soft.shadow_samples = 16;
  ImpostorVariant soft_variant = selfShadowing();
  soft_variant.shadow_samples = soft.shadow_samples;
  soft_variant.light_radius = soft.angular_radius;
  double worst_soft = 0.0;
  for (const glm::vec3 view : {glm::vec3(0.3f, 1.0f, 0.5f), glm::vec3(0.2f, 0.5f, -1.0f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const std::vector<int> truth =
        shadowLoss(trace(torus, camera, soft, {}), trace(torus, camera, soft, {.self_shadowing = true}));
    const Images lit = renderImpostor(ctx, pack, representation, {}, camera, soft);
    const std::vector<int> impostor = shadowLoss(lit, renderImpostor(ctx, pack, representation, soft_variant, camera, soft));
    const std::vector<int> hard = shadowLoss(lit, renderImpostor(ctx, pack, representation, selfShadowing(), camera, soft));
    const LossAgreement with_soft = lossAgreement(truth, impostor), with_hard = lossAgreement(truth, hard);
    const LossAgreement own = lossAgreement(impostor, truth);
    std::printf("soft torus %s view (%.1f, %.1f, %.1f): loss error %.2f levels (hard shadow instead: %.2f); "
                "penumbra px ray tracer %zu, impostor %zu\n",
                representation == Representation::cube ? "cube" : "planar", view.x, view.y, view.z,
                with_soft.mean_abs, with_hard.mean_abs, with_soft.penumbra, own.penumbra);
    ASSERT_GT(with_soft.penumbra, 300u) << "the soft light must cast a penumbra";
    // Seen: the impostor's penumbra 0.98-1.14 of the tracer's, its loss 2.0-5.7 levels off the
    // tracer's in the shadows where a hard shadow is 7.5-58 off.
    EXPECT_GT(double(own.penumbra), 0.9 * double(with_soft.penumbra));
    EXPECT_LT(double(own.penumbra), 1.2 * double(with_soft.penumbra));
    EXPECT_LT(with_soft.mean_abs, with_hard.mean_abs) << "a hard shadow must not pass for the soft one";
    worst_soft = std::max(worst_soft, with_soft.mean_abs);
  }
  EXPECT_LE(worst_soft, 6.5);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// An animated pack (the torus wobbling, four frames in an atlas): at time 0 the impostor shows frame
// 0, and the search toward the light reads that frame's tile as the view's search does.
TEST_P(SelfShadowing, AnimatedTorusShadowsItsFrame) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_animated");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const Pack pack = bakeWobblingTorus(torus, representation, dir);
  const TriangleMesh frame0 = deformFrame(torus, Deformation::kWobble, 0, 4);
  VulkanContext ctx(validationOn());
  const Light light = sideLight();
  const Camera camera = cameraFor(pack.manifest.box, glm::vec3(0.2f, 0.5f, -1.0f));
  const std::vector<bool> truth =
      shadowMask(trace(frame0, camera, light, {}), trace(frame0, camera, light, {.self_shadowing = true}));
  const std::vector<bool> impostor = shadowMask(renderImpostor(ctx, pack, representation, {}, camera, light),
                                                renderImpostor(ctx, pack, representation, selfShadowing(), camera, light));
  const double iou = maskIou(impostor, truth);
  std::printf("animated torus %s, frame 0: shadowed px ray tracer %zu, impostor %zu, IoU %.4f\n",
              representation == Representation::cube ? "cube" : "planar", countOf(truth), countOf(impostor), iou);
  ASSERT_GT(countOf(truth), 300u);
  EXPECT_GE(iou, 0.9);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}


// A sphere casts no shadow on itself: a shadowed pixel of the impostor where the ray tracer has
// none is acne (the shadow search finding the surface it starts from). Counted away from the
// silhouette (3 px), where both renderers' hits on grazing rays stand a little off the surface.
TEST_P(SelfShadowing, SphereHasNoAcne) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_sphere");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  size_t acne = 0, rim = 0, inner_pixels = 0;
  for (const glm::vec3 to_light : {glm::vec3(1.0f, 0.3f, 0.2f), glm::vec3(-0.3f, 1.0f, 0.6f), glm::vec3(0.5f, -0.4f, 1.0f)}) {
    Light light;
    light.direction_to_light = glm::normalize(to_light);
    for (const glm::vec3 view : {glm::vec3(0.2f, 0.3f, 1.0f), glm::vec3(1.0f, 0.5f, -0.3f)}) {
      const Camera camera = cameraFor(pack.manifest.box, view);
      const Images lit = renderImpostor(ctx, pack, representation, {}, camera, light);
      const std::vector<bool> mask = shadowMask(lit, renderImpostor(ctx, pack, representation, selfShadowing(), camera, light));
      const std::vector<bool> truth =
          shadowMask(trace(sphere, camera, light, {}), trace(sphere, camera, light, {.self_shadowing = true}));
      const std::vector<bool> inner = interior(lit, 3);
      for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p] || truth[p]) continue;
        (inner[p] ? acne : rim) += 1;
      }
      inner_pixels += countOf(inner);
    }
  }
  std::printf("sphere %s: %zu shadowed px the ray tracer does not shadow in %zu away from the silhouette, %zu on it "
              "(6 lights and views)\n",
              representation == Representation::cube ? "cube" : "planar", acne, inner_pixels, rim);
  EXPECT_GT(inner_pixels, 50000u);
  EXPECT_EQ(acne, 0u);
  EXPECT_LE(double(rim), 1e-3 * double(inner_pixels));
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, SelfShadowing, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

// The armadillo lit from the side, planar: a real mesh's limbs and ears shadowing its body.
TEST(SelfShadowingCorpus, ArmadilloShadowMaskMatchesTheRayTracer) {
  const fs::path dir = scratchFolder("effects_armadillo");
  const TriangleMesh mesh = loadMesh(corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE));
  const Pack pack = bakePackFromMesh(mesh, "armadillo", dir / "pack", bakeSettings(Representation::planar));
  VulkanContext ctx(validationOn());
  Light light;
  light.direction_to_light = glm::normalize(glm::vec3(1.0f, 0.6f, -0.3f));
  double worst = 1.0, worst_found = 1.0, worst_right = 1.0;
  size_t shadowed = 0;
  for (const glm::vec3 view : {glm::vec3(0.0f, 0.2f, 1.0f), glm::vec3(0.7f, 0.3f, 0.7f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const std::vector<bool> truth =
        shadowMask(trace(mesh, camera, light, {}), trace(mesh, camera, light, {.self_shadowing = true}));
    const std::vector<bool> impostor =
        shadowMask(renderImpostor(ctx, pack, Representation::planar, {}, camera, light),
                   renderImpostor(ctx, pack, Representation::planar, selfShadowing(), camera, light));
    const double iou = maskIou(impostor, truth);
    const double found = nearMatched(truth, impostor, kSide), right = nearMatched(impostor, truth, kSide);
    std::printf("armadillo view (%.1f, %.1f, %.1f): shadowed px ray tracer %zu, impostor %zu, IoU %.4f; within a "
                "pixel: %.4f of the tracer's found, %.4f of the impostor's right\n",
                view.x, view.y, view.z, countOf(truth), countOf(impostor), iou, found, right);
    worst = std::min(worst, iou);
    worst_found = std::min(worst_found, found);
    worst_right = std::min(worst_right, right);
    shadowed += countOf(truth);
  }
  EXPECT_GT(shadowed, 500u);
  // Seen: IoU 0.67-0.70; within a pixel 0.80 of the tracer's shadow found (thin casters and
  // contact shadows in creases are what the bake and the offset lose), 0.89-0.95 of the
  // impostor's right.
  EXPECT_GE(worst, 0.6);
  EXPECT_GE(worst_found, 0.75);
  EXPECT_GE(worst_right, 0.85);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// ---- absorption

Material tintedGlass() {
  Material m;
  m.absorption_colour = {0.3f, 0.6f, 0.9f};
  m.absorption_density = 0.8f;
  return m;
}


class Absorption : public ::testing::TestWithParam<Representation> {};

// A sphere of radius r: a ray at distance b from the centre travels 2 sqrt(r^2 - b^2) inside, and
// keeps exp(-density (1 - colour) chord) of the sky behind.
TEST_P(Absorption, SphereColourFollowsTheChord) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_absorb_sphere");
  const TriangleMesh sphere = makeSphere(1.0f, 96);
  const Pack pack = bakePackFromMesh(sphere, "sphere", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  const Material glass = tintedGlass();
  ImpostorVariant variant;
  variant.absorption = true;
  const Camera camera = cameraFor(pack.manifest.box, glm::vec3(0.3f, 0.4f, 1.0f));
  const Images impostor = renderImpostor(ctx, pack, representation, variant, camera, Light{}, glass);
  const Images truth = trace(sphere, camera, Light{}, {.absorption = true}, glass);
  // The analytic chord of each pixel's ray (the mesh's sphere is inscribed: facets cut the chord
  // a little short, which the tracer sees too).
  double sum = 0.0;
  size_t n = 0;
  const glm::vec3 coefficient = glass.absorption_density * (glm::vec3(1.0f) - glass.absorption_colour);
  for (uint32_t y = 0; y < kSide; ++y)
    for (uint32_t x = 0; x < kSide; ++x) {
      const size_t p = size_t(y) * kSide + x;
      if (!std::isfinite(impostor.depth[p])) continue;
      const CameraRay ray = cameraRay(camera, kSide, kSide, x, y);
      const float along = -glm::dot(ray.origin, ray.direction);
      const float b2 = glm::dot(ray.origin, ray.origin) - along * along;
      if (b2 >= 1.0f) continue;
      const glm::vec3 expected = shader::proceduralSkyRadiance(ray.direction) * glm::exp(-coefficient * 2.0f * std::sqrt(1.0f - b2));
      for (int c = 0; c < 3; ++c) sum += std::abs(double(impostor.color.rgba[4 * p + c]) - 255.0 * expected[c]);
      n += 3;
    }
  const double analytic = sum / double(n), traced = meanColourError(impostor, truth);
  std::printf("absorbing sphere %s: mean |colour - analytic chord| %.3f levels, |colour - ray tracer| %.3f levels\n",
              representation == Representation::cube ? "cube" : "planar", analytic, traced);
  EXPECT_GT(n, 3u * 10000u);
  // Seen: 0.27 levels from the analytic chord (the tessellated sphere's chords are a little
  // shorter; the ray tracer sees them too), 0.02-0.03 levels from the ray tracer.
  EXPECT_LE(analytic, 0.5);
  EXPECT_LE(traced, 0.1);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// Through a torus from the side a ray crosses the tube twice: both intervals absorb.
TEST_P(Absorption, TorusSumsEveryInterval) {
  const Representation representation = GetParam();
  const fs::path dir = scratchFolder("effects_absorb_torus");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 96, 48);
  const Pack pack = bakePackFromMesh(torus, "torus", dir / "pack", bakeSettings(representation));
  VulkanContext ctx(validationOn());
  const Material glass = tintedGlass();
  ImpostorVariant variant;
  variant.absorption = true;
  double worst = 0.0;
  for (const glm::vec3 view : {glm::vec3(1.0f, 0.15f, 0.1f), glm::vec3(0.3f, 1.0f, 0.5f)}) {
    const Camera camera = cameraFor(pack.manifest.box, view);
    const double error = meanColourError(renderImpostor(ctx, pack, representation, variant, camera, Light{}, glass),
                                         trace(torus, camera, Light{}, {.absorption = true}, glass));
    std::printf("absorbing torus %s view (%.1f, %.1f, %.1f): mean |colour - ray tracer| %.3f levels\n",
                representation == Representation::cube ? "cube" : "planar", view.x, view.y, view.z, error);
    worst = std::max(worst, error);
  }
  EXPECT_LE(worst, 0.2);  // seen: at most 0.07 levels
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Representations, Absorption, ::testing::Values(Representation::planar, Representation::cube),
                         representationName);

// ---- only what a scene asks for

// A material whose every field differs from the shader's defaults, so that a field reaching a
// variant it should not shows.
Material variantsMaterial() {
  Material m = tintedGlass();
  m.ior = 1.3f;
  m.reflectivity = 0.5f;
  return m;
}

// The pipelines a frame of one planar and one cube pack builds, for a variant.
std::set<ImpostorVariant> builtVariants(VulkanContext& ctx, const Pack& planar, const Pack& cube,
                                        const ImpostorVariant& variant) {
  Renderer renderer(ctx, 64, 64, variant);
  renderer.addPack(planar, glm::vec3(1.0f), Representation::planar);
  renderer.setPackMaterial(renderer.addPack(cube, glm::vec3(1.0f), Representation::cube), variantsMaterial());
  VisibleSet two;
  two.instances = {{glm::vec4(-1.5f, 0, 0, 0), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)},
                   {glm::vec4(1.5f, 0, 0, 0), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 1)}};
  two.pack_offsets = {0, 1, 2};
  FrameInput frame;
  frame.camera.eye = {0.0f, 0.5f, 8.0f};
  frame.impostors = &two;
  renderer.render(frame);
  const std::vector<ImpostorVariant> built = renderer.builtImpostorVariants();
  return {built.begin(), built.end()};
}

TEST(EffectVariants, EachEffectAddsOnlyItsOwnConstants) {
  const fs::path dir = scratchFolder("effects_variants");
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 32, 16);
  BakeSettings small = bakeSettings(Representation::planar);
  small.planar.resolution = 32;
  const Pack planar = bakePackFromMesh(torus, "torus", dir / "planar", small);
  small = bakeSettings(Representation::cube);
  small.cube_resolution = 32;
  const Pack cube = bakePackFromMesh(torus, "torus", dir / "cube", small);
  VulkanContext ctx(validationOn());
  const std::set<ImpostorVariant> none = builtVariants(ctx, planar, cube, {});
  ASSERT_GE(none.size(), 2u);  // at least one per pack
  for (const ImpostorVariant& v : none) {
    EXPECT_FALSE(v.self_shadowing || v.absorption);
    EXPECT_EQ(v.absorption_coefficient, glm::vec3(0.0f)) << "a pack's material makes no variant without absorption";
    EXPECT_FALSE(v.reflection || v.refraction || v.shadows);
    EXPECT_EQ(v.normal_reflectance, kUnsetNormalReflectance) << "nor without reflection";
    EXPECT_EQ(v.ior, kUnsetIor) << "nor without refraction";
  }
  ImpostorVariant shadowing;
  shadowing.self_shadowing = true;
  ImpostorVariant absorbing;
  absorbing.absorption = true;
  ImpostorVariant reflecting;
  reflecting.reflection = true;
  ImpostorVariant refracting;
  refracting.refraction = true;
  ImpostorVariant mapped;
  mapped.shadows = true;
  for (const ImpostorVariant& asked : {shadowing, absorbing, reflecting, refracting, mapped}) {
    const std::set<ImpostorVariant> with = builtVariants(ctx, planar, cube, asked);
    ASSERT_EQ(with.size(), none.size());
    auto a = none.begin();
    for (auto b = with.begin(); b != with.end(); ++a, ++b) {
      ImpostorVariant back = *b;  // the effect's own fields put back: today's variant
      EXPECT_EQ(back.self_shadowing, asked.self_shadowing);
      EXPECT_EQ(back.absorption, asked.absorption);
      EXPECT_EQ(back.reflection, asked.reflection);
      EXPECT_EQ(back.refraction, asked.refraction);
      EXPECT_EQ(back.shadows, asked.shadows);
      // The cube pack's material reaches its variant where its effect is asked, and only there.
      if (back.cube) {
        EXPECT_EQ(back.normal_reflectance, asked.reflection ? 0.5f : kUnsetNormalReflectance);
        EXPECT_EQ(back.ior, asked.refraction ? 1.3f : kUnsetIor);
      }
      back.self_shadowing = false;
      back.absorption = false;
      back.absorption_coefficient = glm::vec3(0.0f);
      back.reflection = false;
      back.refraction = false;
      back.shadows = false;
      back.normal_reflectance = kUnsetNormalReflectance;
      back.ior = kUnsetIor;
      EXPECT_FALSE(back < *a || *a < back) << "only the asked effect's constants differ";
    }
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// What cannot show costs nothing and changes nothing: one object alone with `shadows` (no other
// object to shadow it, so no map is drawn) renders the no-effect frame byte for byte, with the
// no-effect pipelines.
TEST(EffectVariants, ShadowsWithNothingToCastThemRenderTheNoEffectFrame) {
  const fs::path dir = scratchFolder("effects_unshadowed");
  const Pack pack = bakePackFromMesh(makeTorus(1.0f, 0.4f, 32, 16), "torus", dir / "pack", bakeSettings(Representation::planar));
  VulkanContext ctx(validationOn());
  ImpostorVariant shadows;
  shadows.shadows = true;
  const Camera camera = cameraFor(pack.manifest.box, glm::vec3(0.4f, 0.6f, 1.0f));
  const Images none = renderImpostor(ctx, pack, Representation::planar, {}, camera, sideLight());
  const Images with = renderImpostor(ctx, pack, Representation::planar, shadows, camera, sideLight());
  EXPECT_EQ(none.color.rgba, with.color.rgba);
  EXPECT_EQ(none.depth, with.depth);
  Renderer renderer(ctx, 64, 64, shadows);
  renderer.addPack(pack);
  const VisibleSet one = oneInstanceAtOrigin();
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &one;
  renderer.render(frame);
  for (const ImpostorVariant& v : renderer.builtImpostorVariants()) EXPECT_FALSE(v.shadows);
  EXPECT_EQ(renderer.lastShadowCasters(), 0u);
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
