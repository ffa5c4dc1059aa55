#include "flock_scene.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "demo_scenes/flock.h"
#include "flock_packs.h"

namespace boxcast::cli {

Scene flockScene(const FlockSceneOptions& o, std::vector<Pack>& packs) {
  packs.clear();
  Scene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.background = {0.04f, 0.16f, 0.28f, 1.0f};  // open water
  scene.light.direction_to_light = glm::normalize(glm::vec3(0.3f, 1.0f, 0.4f));
  scene.light.ambient = 0.3f;
  const glm::vec3 tints[] = {glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(1.0f)};
  for (Species species : kAllSpecies) {
    const auto dir = speciesPackFolder(species);
    packs.push_back(speciesPack(species, dir));
    scene.packs.push_back({dir.string(), tints[int(species)]});
  }

  // A box of water holding about one and a half fish per neighbour radius cubed, four times as
  // wide as it is tall; a school gathers denser than that.
  FlockSettings fish;
  fish.neighbour_radius = 2.0f;
  fish.separation_radius = 0.9f;
  fish.pack_scale = {1.0f, 1.4f};  // the deep-bodied species is larger
  fish.predator = o.predator;
  // Open on a school that has formed: a few seconds settled first, where that costs little.
  fish.settle_s = o.boids <= 20000 ? 4.0 : 0.0;
  const glm::vec3 half = flockDomainHalfSize(uint32_t(o.boids), fish.neighbour_radius, 1.5f, 0.25f);
  fish.domain_min = -half;
  fish.domain_max = half;
  fish.wall_margin = std::min(4.0f, 0.2f * half.y);
  fish.predator_radius = std::max(8.0f, 0.1f * half.x);
  // Rocks the school parts around, drawn as polygon spheres.
  const float rock = std::max(2.0f, 0.7f * half.y);
  for (const glm::vec3& at : {glm::vec3(0.0f, -0.4f, 0.0f), glm::vec3(0.5f, -0.6f, -0.3f), glm::vec3(-0.45f, -0.5f, 0.35f)}) {
    const glm::vec3 centre = at * half;
    fish.obstacles.push_back({centre, rock});
    SceneMesh m{"procedural:sphere", glm::translate(glm::mat4(1.0f), centre) * glm::scale(glm::mat4(1.0f), glm::vec3(rock)),
                {0.45f, 0.4f, 0.35f}};
    scene.meshes.push_back(m);
  }
  SceneInstanceSet school;
  school.simulation = "flock";
  school.count = uint32_t(o.boids);
  school.seed = o.seed;
  school.packs = {0, 1};
  school.flock = fish;
  scene.instance_sets.push_back(school);

  // Birds over the water: their own flock in a flat box above the school's.
  FlockSettings birds = fish;
  birds.obstacles.clear();
  birds.pack_scale = {1.5f};
  birds.min_speed = 4.0f, birds.max_speed = 8.0f;
  birds.predator = false;
  birds.domain_min = {-half.x, 1.6f * half.y + 4.0f, -half.z};
  birds.domain_max = {half.x, 2.2f * half.y + 12.0f, half.z};
  SceneInstanceSet flock;
  flock.simulation = "flock";
  flock.count = uint32_t(std::max(100, o.boids / 50));
  flock.seed = o.seed + 1;
  flock.packs = {2};
  flock.flock = birds;
  scene.instance_sets.push_back(flock);

  // From the side and a little above the school, the birds' layer at the top of the picture.
  scene.camera.target = {0.0f, 0.3f * half.y, 0.0f};
  scene.camera.eye = {0.0f, 1.1f * half.y, 1.9f * half.x};
  scene.camera.fov_y_degrees = 50.0f;
  scene.camera.near_plane = 0.1f;
  return scene;
}

}  // namespace boxcast::cli
