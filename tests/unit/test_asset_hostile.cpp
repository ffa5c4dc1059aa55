// assimp's bad files (Debian's assimp-testmodels, tests/test_models.h) through the command line:
// each is either refused with one error line that names the file, exit 2 and nothing written, or,
// where assimp repairs it, baked with a warning that says what was repaired. Silently baking
// garbage is the one wrong answer. The outcome of each file is written down, so that a change in
// it fails.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_fixture.h"
#include "tests/test_models.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

struct HostileCase {
  const char* path;
  bool repaired;        // baked with a warning; else refused
  const char* says;     // in the error line, or in the repair warning
};

class HostileAssets : public CliFixture, public ::testing::WithParamInterface<HostileCase> {};

size_t lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST_P(HostileAssets, AreRefusedInOneLineOrRepairedWithAWarning) {
  const HostileCase& c = GetParam();
  const fs::path file = assimpModel(c.path);
  const CliRun run = boxcast("bake '" + file.string() + "' -o out.pack --resolution 32 --cube-resolution 16");
  if (c.repaired) {
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.err.find(file.string() + ": assimp repaired it: "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(c.says), std::string::npos) << run.err;
    EXPECT_TRUE(fs::exists(dir_ / "out.pack" / "manifest.json"));
  } else {
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_EQ(lines(run.err), 1u) << run.err;
    EXPECT_EQ(run.err.rfind("boxcast: " + file.string() + ": ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(c.says), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.pack"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, HostileAssets,
    ::testing::Values(
        HostileCase{"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", false, "NaN or infinite"},
        HostileCase{"glTF2/IncorrectVertexArrays/Cube.gltf", true, "Some vertices were dropped"},
        HostileCase{"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", true, "out-of-range indices"},
        HostileCase{"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", false, "has no faces"},
        HostileCase{"glTF2/MissingBin/BoxTextured.gltf", false, "BoxTextured0.bin"},
        HostileCase{"glTF2/RecursiveNodes/RecursiveNodes.gltf", false, "recursive reference"},
        HostileCase{"glTF2/SchemaFailures/sceneWrongType.gltf", false, "\"scene\" was not of type"},
        HostileCase{"glTF2/wrongTypes/badArray.gltf", false, "was not of type \"array\""},
        HostileCase{"glTF2/wrongTypes/badExtension.gltf", false, "was not of type \"object\""},
        HostileCase{"glTF2/wrongTypes/badNumber.gltf", false, "was not of type \"number\""},
        HostileCase{"glTF2/wrongTypes/badObject.gltf", false, "was not of type \"object\""},
        HostileCase{"glTF2/wrongTypes/badString.gltf", false, "was not of type \"string\""},
        HostileCase{"glTF2/wrongTypes/badUint.gltf", false, "was not of type \"uint\""},
        // Its "out of range" float is a long decimal that still reads as -0.5: baked right, and
        // the one repair assimp reports is reading a newer FBX version.
        HostileCase{"FBX/cubes_with_outofrange_float.fbx", true, "newer format version"},
        HostileCase{"invalid/OutOfMemory.off", false, "header claims"},
        HostileCase{"invalid/empty.3ds", false, "empty file"},
        HostileCase{"invalid/empty.x", false, "empty file"},
        HostileCase{"invalid/empty.obj", false, "empty file"},
        HostileCase{"invalid/empty.ply", false, "empty file"},
        HostileCase{"invalid/empty.off", false, "empty file"},
        HostileCase{"invalid/empty.ase", false, "empty file"},
        HostileCase{"invalid/emptyIrrMesh.xml", false, "unknown mesh format"},
        HostileCase{"invalid/malformed.obj", false, "beyond the vertex count"},
        HostileCase{"invalid/malformed2.obj", false, "at least 3 needed"}),
    [](const ::testing::TestParamInfo<HostileCase>& param) { return "case" + std::to_string(param.index); });

}  // namespace
}  // namespace boxcast::test
