// kill -9 while writePack replaces a pack: a child process rewrites one pack folder over and over,
// alternating two versions, and is killed at several moments. Whatever the moment, the folder must
// load as one of the two complete versions (never a mix, never missing), and the next write must
// clear away the dead writer's temporaries.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "core/pack.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

// A 128^2 pack (with mips, so a write takes a few dozen milliseconds) whose every depth is `value`.
Pack uniformPack(float value) {
  Pack pack;
  PackManifest& m = pack.manifest;
  m.source_mesh = "version";
  m.source_hash = value < 0.5f ? "aaaaaaaaaaaaaaaa" : "bbbbbbbbbbbbbbbb";
  m.settings_hash = "0000000000000000";
  m.settings = "planar r=128 l=4 axis=z";
  m.box = {glm::vec3(-1.0f), glm::vec3(1.0f)};
  PlanarLayers& p = pack.planar;
  p.resolution = 128;
  p.layer_count = 4;
  p.depth.assign(p.texelCount() * 4, value);
  p.normal.assign(p.texelCount() * 4, glm::vec3(0.0f, 0.0f, 1.0f));
  return pack;
}

bool hasTemporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos) return true;
  }
  return false;
}

TEST(PackAtomic, KillDuringReplaceLeavesOneCompleteVersion) {
  const fs::path root = fs::temp_directory_path() / ("boxcast_atomic_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path dir = root / "pack";
  const Pack a = uniformPack(0.25f), b = uniformPack(0.75f);
  writePack(dir, a);
  int saw_temporaries = 0;
  for (const int ms : {60, 110, 170, 230, 290, 370, 450}) {
    SCOPED_TRACE(ms);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int k = 0;; ++k) writePack(dir, k % 2 == 0 ? b : a);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    saw_temporaries += hasTemporaries(root);
    const Pack now = readPack(dir);  // must load
    const float value = now.planar.depth.at(0);
    ASSERT_TRUE(value == 0.25f || value == 0.75f) << value;
    EXPECT_EQ(now.manifest.source_hash, value < 0.5f ? a.manifest.source_hash : b.manifest.source_hash);
    for (const float d : now.planar.depth) ASSERT_EQ(d, value);  // one version, not a mix
    ASSERT_EQ(now.planar.mips.size(), 7u);
    for (const PlanarLayers& mip : now.planar.mips) ASSERT_EQ(mip.depth.at(0), value);
  }
  // Killed writers leave temporaries (seen above on most kills); the next write removes them.
  EXPECT_GT(saw_temporaries, 0);
  writePack(dir, a);
  EXPECT_FALSE(hasTemporaries(root));
  fs::remove_all(root);
}

}  // namespace
}  // namespace boxcast
