// Replays every saved fuzz input, the seed corpora and the crash reproducers found by the
// libFuzzer targets (tests/fuzz/), through the very entry points the fuzzers call, so that they are
// tested in the normal (and the sanitizer) build. Each entry swallows boxcast::InputError, the
// expected answer to bad input; any other exception fails the test. Crash reproducers (which may
// hang or crash the process) run in a child process with a time limit, so a finding fails its
// test in seconds instead of hanging or killing the whole suite.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "../fuzz/fuzz_entry.h"

namespace boxcast {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(__FILE__).parent_path().parent_path() / "fuzz";

std::vector<fs::path> inputsOf(const std::string& target,
                               std::initializer_list<const char*> kinds) {
  std::vector<fs::path> files;
  for (const char* kind : kinds) {
    const fs::path dir = kFuzzDir / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')
        files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using Entry = void (*)(const uint8_t*, size_t);

// Outcome of one input run in a child: 0 = returned (success or InputError), 1 = another
// exception, or the signal / "timeout" text.
std::string runIsolated(Entry entry, const std::string& bytes, int seconds) {
  const pid_t child = ::fork();
  if (child == 0) {
    int code = 0;
    try {
      entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (...) {
      code = 1;
    }
    ::_exit(code);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      return "timeout after " + std::to_string(seconds) + " s";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  if (WEXITSTATUS(status) == 0) return "ok";
  return WEXITSTATUS(status) == 1 ? "threw something other than InputError"
                                  : "exit " + std::to_string(WEXITSTATUS(status));
}

void replay(const std::string& target, Entry entry, size_t at_least) {
  const std::vector<fs::path> seeds = inputsOf(target, {"corpus"});
  EXPECT_GE(seeds.size(), at_least) << "seed corpus of " << target << " is missing";
  for (const fs::path& file : seeds) {
    SCOPED_TRACE(file.string());
    const std::string bytes = bytesOf(file);
    EXPECT_NO_THROW(entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  }
  for (const fs::path& file : inputsOf(target, {"crashes"}))
    EXPECT_EQ(runIsolated(entry, bytesOf(file), 20), "ok")
        << file.string() << ": must load or be refused with an InputError";
}

// The targets replayed below, by the name of their folders under tests/fuzz/corpus/ and crashes/.
const std::set<std::string> kReplayedTargets = {"mesh_loader", "asset_import", "pack_manifest", "pack_images",
                                                "scene"};

TEST(FuzzRegressions, MeshLoader) {
  replay("mesh_loader", fuzz::fuzzMeshLoader, 8);
}
TEST(FuzzRegressions, AssetImport) {
  replay("asset_import", fuzz::fuzzAssetImport, 8);
}
TEST(FuzzRegressions, PackManifest) {
  replay("pack_manifest", fuzz::fuzzPackManifest, 4);
}
TEST(FuzzRegressions, PackImages) {
  replay("pack_images", fuzz::fuzzPackImages, 3);
}
TEST(FuzzRegressions, Scene) {
  replay("scene", fuzz::fuzzScene, 5);
}

// Every saved input is replayed: a file outside a target's folder, or a folder no test above
// replays, would otherwise be skipped without a word.
TEST(FuzzRegressions, EverySavedInputBelongsToAReplayedTarget) {
  for (const char* kind : {"corpus", "crashes"})
    for (const auto& entry : fs::directory_iterator(kFuzzDir / kind)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(entry.is_directory())
          << entry.path() << ": inputs go in tests/fuzz/" << kind << "/<target>/";
      EXPECT_EQ(kReplayedTargets.count(name), 1u)
          << entry.path() << ": no test replays this folder";
    }
  // The reproducers of this round's findings are among them (the CI one first).
  const std::vector<fs::path> mesh = inputsOf("mesh_loader", {"crashes"});
  for (const char* kept :
       {"assert_obj_face_corner_without_vertex_index", "hang_off_face_line_long_number"})
    EXPECT_NE(std::find(mesh.begin(), mesh.end(), kFuzzDir / "crashes/mesh_loader" / kept),
              mesh.end())
        << kept;
}

// OpenEXR allocates what a header attribute claims before reading it: the pack reader refuses a
// claim beyond the file's end (slow_exr_attribute_size_beyond_file took 15 s and 1 GB before).
TEST(FuzzRegressions, ExrAttributeClaimingMoreThanTheFileIsRefused) {
  const std::string bytes =
      bytesOf(kFuzzDir / "crashes/pack_images/slow_exr_attribute_size_beyond_file");
  ASSERT_EQ(bytes[0] % 3, 2);  // the entry's first byte picks planar_normal_3.png for the rest
  try {
    readPack(fuzz::packWith("planar_normal_3.png", bytes.substr(1)));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "attribute 'capDate' claims 838860819 bytes, more than the file holds"),
              std::string::npos)
        << e.what();
  }
}

// The entries must tell a good input from a bad one (or they would pass anything): a valid
// tetrahedron loads, a bad face index is an InputError, and anything else escapes.
TEST(FuzzRegressions, EntriesSeparateValidFromInvalidInput) {
  EXPECT_TRUE(fuzz::expectInputErrorOrSuccess([] {}));
  EXPECT_FALSE(fuzz::expectInputErrorOrSuccess([] { throw InputError("x", "bad"); }));
  EXPECT_THROW(fuzz::expectInputErrorOrSuccess([] { throw std::logic_error("bug"); }),
               std::logic_error);
  const fs::path good = fuzz::scratch() / "good.obj";
  fuzz::writeBytes(good, bytesOf(kFuzzDir / "corpus/mesh_loader/obj_tetrahedron").substr(1));
  EXPECT_EQ(loadMesh(good).triangles.size(), 4u);
  const fs::path pack = fuzz::packWith("unused.txt", "");
  EXPECT_EQ(readPack(pack).planar.resolution, 4);
  EXPECT_THROW(readPack(fuzz::packWith("manifest.json", "{")), InputError);
}

}  // namespace
}  // namespace boxcast
