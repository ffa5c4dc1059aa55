// The flock's creatures (demo_scenes/creatures.h) and their cached packs (tools/flock_packs.h):
// closed and wound outwards, shaped so that swim beats a fish's tail sideways and flap a bird's
// wings up and down, and baked again when the generator's output changes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "baker/deform.h"
#include "demo_scenes/creatures.h"
#include "mesh_checks.h"
#include "tools/flock_packs.h"

namespace boxcast {
namespace {

void expectClosedAndOutward(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const glm::uvec3& t : mesh.triangles) {
    ++directed[{t.x, t.y}];
    ++directed[{t.y, t.z}];
    ++directed[{t.z, t.x}];
  }
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "edge used twice in one direction";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge with one triangle";
  }
  EXPECT_GT(test::signedVolume(mesh), 0.0);
  EXPECT_EQ(mesh.corner_colors.size(), 3 * mesh.triangles.size());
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
    float dz = 0, dy = 0;
    for (size_t i = 0; i < fish.positions.size(); ++i) {
      dz = std::max(dz, std::abs(bent.positions[i].z - fish.positions[i].z));
      dy = std::max(dy, std::abs(bent.positions[i].y - fish.positions[i].y));
    }
    EXPECT_GT(dz, 0.05f);
    EXPECT_EQ(dy, 0.0f);
  }
}

TEST(Creatures, BirdIsClosedAndFlapsUpAndDown) {
  const TriangleMesh bird = makeBird();
  expectClosedAndOutward(bird);
  const glm::vec3 size = bird.bounds().size();
  EXPECT_NEAR(size.z, 1.0f, 0.01f);  // the wingspan
  EXPECT_LT(size.y, size.x);
  const TriangleMesh up = deformFrame(bird, Deformation::kFlap, 2, 8);
  float dy = 0, dx = 0;
  for (size_t i = 0; i < bird.positions.size(); ++i) {
    dy = std::max(dy, std::abs(up.positions[i].y - bird.positions[i].y));
    dx = std::max(dx, std::abs(up.positions[i].x - bird.positions[i].x));
  }
  EXPECT_GT(dy, 0.1f);
  EXPECT_EQ(dx, 0.0f);
}

TEST(Creatures, SpeciesPacksAreAnimatedAndRebakedWhenTheGeneratorChanges) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("boxcast_species_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Pack first = cli::speciesPack(cli::Species::kBird, dir);
  ASSERT_TRUE(first.manifest.animation.has_value());
  EXPECT_EQ(first.manifest.animation->frame_count, cli::kCreatureFrames);
  EXPECT_EQ(first.manifest.animation->source, "deform flap");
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
