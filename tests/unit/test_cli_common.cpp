// Pieces of the command line every subcommand shares: the exit status of an error (2 the user's,
// 1 internal, 3 Vulkan) and the demo's pack cache, which must notice a changed generator.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "core/input_error.h"
#include "runtime/vk_check.h"
#include "tools/asteroid_packs.h"
#include "tools/cli_common.h"

namespace boxcast::cli {
namespace {
namespace fs = std::filesystem;

TEST(ExitStatus, UserErrorsTwoInternalOneVulkanThree) {
  EXPECT_EQ(exitStatusOf(InputError("mesh.obj", "empty file")), 2);
  EXPECT_EQ(exitStatusOf(VulkanError("vkCreateDevice failed")), 3);
  EXPECT_EQ(exitStatusOf(std::runtime_error("Embree: cannot create device")), 1);
  EXPECT_EQ(exitStatusOf(std::bad_alloc()), 1);
  EXPECT_EQ(errorLine(InputError("mesh.obj", "empty file")), "boxcast: mesh.obj: empty file");
  EXPECT_EQ(errorLine(VulkanError("lost")), "boxcast: Vulkan: lost");
  // A batch with both a bad file and a bug reports the bug; nothing failed is 0.
  EXPECT_EQ(worseExitStatus(0, 2), 2);
  EXPECT_EQ(worseExitStatus(2, 1), 1);
  EXPECT_EQ(worseExitStatus(1, 2), 1);
  EXPECT_EQ(worseExitStatus(1, 3), 3);
  EXPECT_EQ(worseExitStatus(3, 2), 3);
  EXPECT_EQ(worseExitStatus(0, 0), 0);
}

// The cache compared only the source's name and the settings, so a change to the asteroid
// generator kept drawing the old rocks. A pack whose source hash is not the generator's output's
// is baked again.
TEST(DemoPackCache, RebakesWhenTheGeneratorsMeshChanges) {
  const fs::path dir = fs::temp_directory_path() / ("boxcast_demo_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Pack first = asteroidPack(0, dir);
  EXPECT_EQ(first.manifest.source_hash, meshHash(asteroidMesh(0)));
  const auto written = fs::last_write_time(dir / "manifest.json");
  asteroidPack(0, dir);  // unchanged: read, not baked
  EXPECT_EQ(fs::last_write_time(dir / "manifest.json"), written);

  // What an older generator would have left: the same name and settings, other geometry.
  nlohmann::json manifest = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  manifest["source_hash"] = "0123456789abcdef";
  std::ofstream(dir / "manifest.json") << manifest.dump(2);
  ASSERT_EQ(readPack(dir).manifest.source_hash, "0123456789abcdef");
  const Pack again = asteroidPack(0, dir);
  EXPECT_EQ(again.manifest.source_hash, meshHash(asteroidMesh(0)));
  EXPECT_EQ(readPack(dir).manifest.source_hash, meshHash(asteroidMesh(0)));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::cli
