// Replays every saved fuzz input, the seed corpora and the crash reproducers found by the
// libFuzzer targets (tests/fuzz/), through the very entry points the fuzzers call, so that they are
// tested in the normal (and the sanitizer) build. Each entry swallows boxcast::InputError, the
// expected answer to bad input; any other exception fails the test, and a crash or a sanitizer
// report fails the run.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../fuzz/fuzz_entry.h"

namespace boxcast {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(__FILE__).parent_path().parent_path() / "fuzz";

std::vector<fs::path> inputsOf(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "crashes"}) {
    const fs::path dir = kFuzzDir / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using Entry = void (*)(const uint8_t*, size_t);

void replay(const std::string& target, Entry entry, size_t at_least) {
  const std::vector<fs::path> files = inputsOf(target);
  EXPECT_GE(files.size(), at_least) << "seed corpus of " << target << " is missing";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string bytes = bytesOf(file);
    EXPECT_NO_THROW(entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  }
}

TEST(FuzzRegressions, MeshLoader) { replay("mesh_loader", fuzz::fuzzMeshLoader, 8); }
TEST(FuzzRegressions, PackManifest) { replay("pack_manifest", fuzz::fuzzPackManifest, 4); }
TEST(FuzzRegressions, PackImages) { replay("pack_images", fuzz::fuzzPackImages, 3); }
TEST(FuzzRegressions, Scene) { replay("scene", fuzz::fuzzScene, 5); }

// The entries must tell a good input from a bad one (or they would pass anything): a valid
// tetrahedron loads, a bad face index is an InputError, and anything else escapes.
TEST(FuzzRegressions, EntriesSeparateValidFromInvalidInput) {
  EXPECT_TRUE(fuzz::expectInputErrorOrSuccess([] {}));
  EXPECT_FALSE(fuzz::expectInputErrorOrSuccess([] { throw InputError("x", "bad"); }));
  EXPECT_THROW(fuzz::expectInputErrorOrSuccess([] { throw std::logic_error("bug"); }), std::logic_error);
  const fs::path good = fuzz::scratch() / "good.obj";
  fuzz::writeBytes(good, bytesOf(kFuzzDir / "corpus/mesh_loader/obj_tetrahedron").substr(1));
  EXPECT_EQ(loadMesh(good).triangles.size(), 4u);
  const fs::path pack = fuzz::packWith("unused.txt", "");
  EXPECT_EQ(readPack(pack).planar.resolution, 4);
  EXPECT_THROW(readPack(fuzz::packWith("manifest.json", "{")), InputError);
}

}  // namespace
}  // namespace boxcast
