// A scene's simulations behind the one interface (scene_runner/scene_instances.h): the ring and
// the flock both come out of a scene's instance sets, with their packs mapped onto the scene's,
// and the flock's predator answers the action the window's key sends.
#include <gtest/gtest.h>

#include <map>

#include "scene_runner/scene_instances.h"

namespace boxcast {
namespace {

Scene twoSimulations() {
  Scene scene;
  SceneInstanceSet ring;
  ring.simulation = "asteroid-ring";
  ring.count = 50;
  ring.packs = {2};
  SceneInstanceSet flock;
  flock.simulation = "flock";
  flock.count = 300;
  flock.packs = {0, 1};
  flock.flock.threads = 1;
  SceneInstanceSet listed;
  listed.instances = {{glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 2)}};
  scene.instance_sets = {ring, flock, listed};
  return scene;
}

TEST(SceneInstances, RingAndFlockRunBehindOneInterfaceOnTheScenesPacks) {
  const Scene scene = twoSimulations();
  SceneInstances instances(scene, {});
  const std::vector<shader::InstanceData>& at0 = instances.at(0.0);
  ASSERT_EQ(at0.size(), 1u + 50u + 300u);
  const glm::vec3 first_ring(at0[1].position_phase), first_fish(at0[51].position_phase);
  std::map<float, int> packs;
  for (size_t i = 1; i < at0.size(); ++i) ++packs[at0[i].scale_pack.w];
  EXPECT_EQ(packs[2.0f], 50);           // the ring's pack 0 is the scene's pack 2
  EXPECT_EQ(packs[0.0f] + packs[1.0f], 300);  // the flock's species 0 and 1
  EXPECT_GT(packs[0.0f], 0);
  EXPECT_GT(packs[1.0f], 0);
  const uint64_t version = instances.version();
  const std::vector<shader::InstanceData>& later = instances.at(1.0);
  EXPECT_NE(instances.version(), version);
  EXPECT_NE(glm::vec3(later[1].position_phase), first_ring);
  EXPECT_NE(glm::vec3(later[51].position_phase), first_fish);
}

TEST(SceneInstances, ThePredatorActionReleasesAndRecallsTheFlocksPredator) {
  const Scene scene = twoSimulations();
  SceneInstances instances(scene, {});
  const size_t before = instances.at(0.5).size();
  EXPECT_TRUE(instances.trigger("predator"));  // the ring has no such action; the flock does
  EXPECT_EQ(instances.at(1.0).size(), before + 1) << "the predator is drawn";
  EXPECT_TRUE(instances.trigger("predator"));
  EXPECT_EQ(instances.at(1.5).size(), before);
  EXPECT_FALSE(instances.trigger("earthquake"));
}

}  // namespace
}  // namespace boxcast
