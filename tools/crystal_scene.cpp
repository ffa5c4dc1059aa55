#include "crystal_scene.h"

#include <cmath>
#include <string>

#include "cli_common.h"
#include "demo_cache.h"
#include "demo_scenes/crystal.h"
#include "demo_scenes/procedural_meshes.h"
#include "demo_scenes/split_mix.h"

namespace boxcast::cli {
namespace {

// The materials, one per kind: (ior, the tint let through, density per unit, reflectivity).
Material crystalMaterial(int kind) {
  Material m;
  if (kind == 0) {  // clear glass
    m.ior = 1.5f, m.absorption_colour = {0.92f, 0.96f, 1.0f}, m.absorption_density = 0.4f;
  } else if (kind == 1) {  // ice, blue where it is thick
    m.ior = 1.31f, m.absorption_colour = {0.7f, 0.88f, 1.0f}, m.absorption_density = 1.2f;
  } else {  // amethyst
    m.ior = 1.54f, m.absorption_colour = {0.78f, 0.45f, 0.95f}, m.absorption_density = 1.8f;
    m.reflectivity = 0.08f;
  }
  return m;
}

// The rotation (x, y, z, w) that turns +y onto the unit direction d.
glm::vec4 turnUpTo(glm::vec3 d) {
  const glm::vec3 axis = glm::cross(glm::vec3(0, 1, 0), d);
  const float s = glm::length(axis);
  if (s < 1e-6f) return d.y > 0.0f ? glm::vec4(0, 0, 0, 1) : glm::vec4(1, 0, 0, 0);
  const float angle = std::atan2(s, d.y);
  return glm::vec4(axis / s * std::sin(0.5f * angle), std::cos(0.5f * angle));
}

}  // namespace

Scene crystalScene(int width, int height, std::vector<Pack>& packs) {
  packs.clear();
  Scene scene;
  scene.width = width;
  scene.height = height;
  scene.camera.eye = {0.5f, 1.3f, 4.2f};
  scene.camera.target = {0.0f, 0.8f, 0.0f};
  scene.camera.fov_y_degrees = 45.0f;
  scene.camera.near_plane = 0.05f;
  scene.light.direction_to_light = glm::normalize(glm::vec3(0.5f, 1.0f, 0.3f));
  scene.background = {0.75f, 0.8f, 0.85f, 1.0f};  // the procedural sky's horizon
  listEffects(scene, {"reflection", "refraction", "absorption"});
  BakeSettings settings;
  settings.planar.resolution = 256;  // facets a few hundred pixels across want crisp edges
  settings.bake_cube = false;
  for (int k = 0; k < kCrystalKinds; ++k) {
    const std::string source = kProceduralPrefix + std::string("crystal:") + std::to_string(k);
    const auto dir = std::filesystem::path(buildFolder()) / "demo_cache" / ("crystal_" + std::to_string(k));
    packs.push_back(cachedDemoPack(*proceduralMesh(source), source, dir, settings));
    ScenePack pack{dir.string()};
    pack.material = crystalMaterial(k);
    scene.packs.push_back(pack);
  }
  // A cluster grown from one point: each crystal's base at the origin, its axis leaning out and up.
  SceneInstanceSet cluster;
  SplitMix64 random{0xC1A5ull};
  for (int i = 0; i < 21; ++i) {
    glm::vec3 d = glm::vec3(random.unitVector());
    d.y = std::abs(d.y) * 0.6f + 0.7f;  // mostly upward
    d = glm::normalize(d);
    const float scale = float(random.uniform(0.55, 1.25));
    shader::InstanceData crystal{};
    crystal.position_phase = glm::vec4(d * (0.75f * scale), 0.0f);  // half the length out: the base at the origin
    crystal.rotation = turnUpTo(d);
    crystal.scale_pack = glm::vec4(glm::vec3(scale), float(i % kCrystalKinds));
    cluster.instances.push_back(crystal);
  }
  scene.instance_sets.push_back(cluster);
  return scene;
}

}  // namespace boxcast::cli
