// A pack is a function of its mesh and settings: baking the same mesh twice, in two folders at two
// different wall-clock seconds, writes the same files byte for byte (no timestamp in an image's
// metadata or the manifest), so packs can be cached, diffed and checked in by hash.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

class PackReproducible : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("boxcast_reproducible_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path root_;
};

// Every file under `dir`, by its path relative to it, with its bytes.
std::map<std::string, std::string> filesOf(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    files[fs::relative(entry.path(), dir).string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

// Returns once the wall clock has reached the next second: a timestamp with one-second resolution
// (OpenEXR's capDate) then differs between a bake before and one after.
void waitForNextSecond() {
  const std::time_t start = std::time(nullptr);
  while (std::time(nullptr) == start) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void expectSameFiles(const fs::path& a, const fs::path& b) {
  const std::map<std::string, std::string> first = filesOf(a), second = filesOf(b);
  ASSERT_FALSE(first.empty());
  for (const auto& [name, bytes] : first) {
    const auto other = second.find(name);
    if (other == second.end()) {
      ADD_FAILURE() << name << " is only in the first bake";
      continue;
    }
    EXPECT_TRUE(bytes == other->second) << name << " differs between two bakes of the same mesh";
  }
  for (const auto& [name, bytes] : second)
    EXPECT_TRUE(first.count(name)) << name << " is only in the second bake";
}

// A coloured torus (albedo files that vary), planar and cube map, with the bake report.
TriangleMesh colouredTorus() {
  TriangleMesh torus = makeTorus(1.0f, 0.3f, 24, 12);
  for (const glm::uvec3& t : torus.triangles)
    for (int k = 0; k < 3; ++k) torus.corner_colors.push_back(glm::clamp(torus.positions[t[k]] * 0.5f + 0.5f, 0.0f, 1.0f));
  return torus;
}

TEST_F(PackReproducible, BakingTheSameMeshTwiceWritesTheSameBytes) {
  BakeSettings settings;
  settings.planar.resolution = 32;
  settings.cube_resolution = 16;
  settings.fit_to_mesh = false;
  const TriangleMesh torus = colouredTorus();
  bakePackFromMesh(torus, "torus", root_ / "first", settings);
  waitForNextSecond();
  bakePackFromMesh(torus, "torus", root_ / "second", settings);
  expectSameFiles(root_ / "first", root_ / "second");
}

TEST_F(PackReproducible, BakingTheSameAnimationTwiceWritesTheSameBytes) {
  BakeSettings settings;
  settings.planar.resolution = 32;
  settings.cube_resolution = 16;
  settings.fit_to_mesh = false;
  settings.deform = Deformation::kWobble;
  settings.frame_count = 4;
  const TriangleMesh torus = colouredTorus();
  bakePackFromMesh(torus, "torus", root_ / "first", settings);
  waitForNextSecond();
  bakePackFromMesh(torus, "torus", root_ / "second", settings);
  expectSameFiles(root_ / "first", root_ / "second");
}

// An animation's frames bake in parallel, whole frames per worker (bake_pack.cpp): the pack is
// the one a bake of the frames one after another writes, whatever order they finish in.
TEST_F(PackReproducible, FramesBakedInParallelWriteTheSameBytesAsFramesBakedInTurn) {
  BakeSettings settings;
  settings.planar.resolution = 32;
  settings.cube_resolution = 16;
  settings.fit_to_mesh = false;
  settings.deform = Deformation::kWobble;
  settings.frame_count = 7;
  const TriangleMesh torus = colouredTorus();
  settings.threads = 1;  // one worker: frame after frame, in order
  bakePackFromMesh(torus, "torus", root_ / "in_turn", settings);
  settings.threads = 3;  // three workers over frames 1..6, each frame on one thread
  bakePackFromMesh(torus, "torus", root_ / "parallel", settings);
  expectSameFiles(root_ / "in_turn", root_ / "parallel");
}

}  // namespace
}  // namespace boxcast
