// The flock's creatures (demo_scenes/creatures.h) and their cached packs (tools/flock_packs.h):
// closed and wound outwards, shaped so that swim beats a fish's tail sideways and flap a bird's
// wings up and down, and baked again when the generator's output changes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "demo_scenes/creatures.h"
#include "mesh_checks.h"
#include "tools/flock_packs.h"

namespace boxcast {
namespace {

void expectClosedAndOutward(const TriangleMesh& mesh) {
  test::expectClosedAndOutward(mesh);
  EXPECT_EQ(mesh.corner_colors.size(), 3 * mesh.triangles.size());
}

// The largest move of any vertex along `axis` between two frames of one mesh.
float maxMove(const TriangleMesh& from, const TriangleMesh& to, int axis) {
  float most = 0.0f;
  for (size_t i = 0; i < from.positions.size(); ++i)
    most = std::max(most, std::abs(to.positions[i][axis] - from.positions[i][axis]));
  return most;
}

TEST(Creatures, FishAreClosedAndSwimSideways) {
  for (int kind : {0, 1}) {
    const TriangleMesh fish = makeFish(kind);
    expectClosedAndOutward(fish);
    const glm::vec3 size = fish.bounds().size();
    EXPECT_NEAR(size.x, 1.0f, 0.01f);  // a unit long, along the heading
    EXPECT_GT(size.z, size.y) << "the middle axis must be the sideways one, where swim's wave goes";
    EXPECT_GT(size.y, 0.15f);
    // Swim moves the tail sideways (z), not up and down.
    const TriangleMesh bent = deformFrame(fish, Deformation::kSwim, 2, 8);
    EXPECT_GT(maxMove(fish, bent, 2), 0.05f);
    EXPECT_EQ(maxMove(fish, bent, 1), 0.0f);
  }
}

TEST(Creatures, BirdIsClosedAndFlapsUpAndDown) {
  const TriangleMesh bird = makeBird();
  expectClosedAndOutward(bird);
  const glm::vec3 size = bird.bounds().size();
  EXPECT_NEAR(size.z, 1.0f, 0.01f);  // the wingspan
  EXPECT_LT(size.y, size.x);
  const TriangleMesh up = deformFrame(bird, Deformation::kFlap, 2, 8);
  EXPECT_GT(maxMove(bird, up, 1), 0.1f);
  EXPECT_EQ(maxMove(bird, up, 0), 0.0f);
}

TEST(Creatures, SpeciesPacksAreAnimatedAndRebakedWhenTheGeneratorChanges) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("boxcast_species_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Pack first = cli::speciesPack(cli::Species::kBird, dir);
  ASSERT_TRUE(first.manifest.animation.has_value());
  // Two gaits: the flap's frames, then the glide's one held pose.
  EXPECT_EQ(first.manifest.animation->frame_count, cli::kCreatureFrames + 1);
  EXPECT_EQ(first.manifest.animation->source, "deform flap,rest");
  ASSERT_EQ(first.manifest.animation->clips.size(), 2u);
  EXPECT_EQ(first.manifest.animation->clips[0].name, "flap");
  EXPECT_EQ(first.manifest.animation->clips[1].name, "glide");
  EXPECT_EQ(first.manifest.animation->clips[1].first_frame, cli::kCreatureFrames);
  EXPECT_EQ(first.manifest.source_hash, meshHash(cli::speciesMesh(cli::Species::kBird)));
  const auto written = fs::last_write_time(dir / "manifest.json");
  cli::speciesPack(cli::Species::kBird, dir);  // unchanged: read, not baked
  EXPECT_EQ(fs::last_write_time(dir / "manifest.json"), written);
  nlohmann::json manifest = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  manifest["source_hash"] = "0123456789abcdef";
  std::ofstream(dir / "manifest.json") << manifest.dump(2);
  const Pack again = cli::speciesPack(cli::Species::kBird, dir);
  EXPECT_EQ(again.manifest.source_hash, meshHash(cli::speciesMesh(cli::Species::kBird)));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boxcast
