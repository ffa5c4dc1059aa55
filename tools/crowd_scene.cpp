#include "crowd_scene.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/gtc/matrix_transform.hpp>

#include "baker/bake_pack.h"
#include "cli_common.h"
#include "core/frame_bounds.h"
#include "core/input_error.h"

namespace boxcast::cli {
namespace {

// Sydney stands about 58 model units tall; a person, 1.7 m.
constexpr float kCharacterScale = 1.7f / 58.0f;

}  // namespace

BakeSettings crowdCharacterBake() {
  BakeSettings s;
  s.planar.resolution = 128;
  s.cube_resolution = 64;
  s.clips = {"run", "stand"};
  s.fit_to_mesh = false;  // the demo's own sizes: a character a few dozen pixels tall
  return s;
}

std::filesystem::path crowdCharacterSource() {
  const char* root = std::getenv("BOXCAST_ASSIMP_MODELS");
  const std::filesystem::path path =
      std::filesystem::path(root && *root ? root : "/usr/share/assimp/models") / "MD2" / "sydney.md2";
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path, "missing: the crowd's character comes from Debian's assimp-testmodels");
  return path;
}

Pack crowdCharacterPack(const std::filesystem::path& dir) {
  const BakeSource source{crowdCharacterSource(), ""};
  const BakeSettings settings = crowdCharacterBake();
  if (packUpToDate(source, dir, settings)) return readPack(dir);
  std::printf("baking the crowd's character %s (once; cached in %s)\n", source.mesh.string().c_str(),
              dir.string().c_str());
  Pack pack = bakePackFromSource(source, dir, settings);
  deriveFrameBounds(pack);  // as readPack derives them
  return pack;
}

Scene crowdScene(const CrowdSceneOptions& o, std::vector<Pack>& packs) {
  packs.clear();
  const std::filesystem::path dir = std::filesystem::path(buildFolder()) / "demo_cache" / "sydney";
  packs.push_back(crowdCharacterPack(dir));
  Scene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.background = {0.55f, 0.7f, 0.9f, 1.0f};
  scene.light.direction_to_light = glm::normalize(glm::vec3(0.4f, 1.0f, 0.3f));
  scene.light.ambient = 0.35f;
  scene.packs.push_back({dir.string(), glm::vec3(1.0f)});

  SceneInstanceSet crowd;
  crowd.simulation = "crowd";
  crowd.count = uint32_t(o.characters);
  crowd.seed = o.seed;
  crowd.packs = {0};
  crowd.crowd.scale = kCharacterScale;
  crowd.crowd.model_yaw_degrees = 90.0f;  // the model faces +x
  crowd.crowd.walk_speed = 2.5f;          // a jog: the clip is a run
  crowd.crowd.walk_clip_pace = 3.0f;
  const float half = std::sqrt(4.0f * float(o.characters)) * 0.5f;
  crowd.crowd.plaza_half_size = half;
  scene.instance_sets.push_back(crowd);

  // The plaza's paving, a flat slab just below the characters' feet.
  SceneMesh ground{"procedural:cube",
                   glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.05f, 0.0f)) *
                       glm::scale(glm::mat4(1.0f), glm::vec3(2.0f * half + 4.0f, 0.1f, 2.0f * half + 4.0f)),
                   {0.62f, 0.6f, 0.56f}};
  scene.meshes.push_back(ground);

  // From above one corner, the far side of the plaza at the top of the picture.
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.eye = {0.2f * half, 0.45f * half + 4.0f, 1.15f * half + 6.0f};
  scene.camera.fov_y_degrees = 50.0f;
  scene.camera.near_plane = 0.1f;
  return scene;
}

}  // namespace boxcast::cli
