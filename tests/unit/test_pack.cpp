// Pack folder round trip, validation of every manifest field and image, and atomic replacement.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

class PackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("boxcast_pack_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path root_;
};

// Depths that HALF stores exactly (multiples of 1/1024) and unit normals.
Pack makePack(int resolution, int layer_count, float seed) {
  Pack pack;
  PackManifest& m = pack.manifest;
  m.source_mesh = "meshes/rock.obj";
  m.source_hash = "0123456789abcdef";
  m.settings_hash = "fedcba9876543210";
  m.settings = "planar r=8 l=4 axis=auto chosen_axis=y";
  m.box = {glm::vec3(-1.5f, -2.0f, 0.25f), glm::vec3(1.5f, 2.0f, 3.0f)};
  m.lost_surface_fraction = 0.125;
  m.max_depth_complexity = 6;
  PlanarLayers& p = pack.planar;
  p.axis = 1;
  p.resolution = resolution;
  p.layer_count = layer_count;
  const size_t n = static_cast<size_t>(resolution) * resolution * layer_count;
  for (size_t k = 0; k < n; ++k) {
    p.depth.push_back(static_cast<float>((k * 37 + static_cast<size_t>(seed * 100)) % 1025) / 1024.0f);
    const float a = 0.1f * static_cast<float>(k) + seed;
    p.normal.push_back(k % 5 == 0 ? glm::vec3(0.0f) : glm::normalize(glm::vec3(std::cos(a), std::sin(a), 0.5f)));
  }
  return pack;
}

void expectSamePack(const Pack& a, const Pack& b) {
  EXPECT_EQ(a.manifest.format_version, b.manifest.format_version);
  EXPECT_EQ(a.manifest.source_mesh, b.manifest.source_mesh);
  EXPECT_EQ(a.manifest.source_hash, b.manifest.source_hash);
  EXPECT_EQ(a.manifest.settings_hash, b.manifest.settings_hash);
  EXPECT_EQ(a.manifest.settings, b.manifest.settings);
  EXPECT_EQ(a.manifest.box.min, b.manifest.box.min);
  EXPECT_EQ(a.manifest.box.max, b.manifest.box.max);
  EXPECT_EQ(a.manifest.lost_surface_fraction, b.manifest.lost_surface_fraction);
  EXPECT_EQ(a.manifest.max_depth_complexity, b.manifest.max_depth_complexity);
  EXPECT_EQ(a.planar.axis, b.planar.axis);
  EXPECT_EQ(a.planar.resolution, b.planar.resolution);
  EXPECT_EQ(a.planar.layer_count, b.planar.layer_count);
  ASSERT_EQ(a.planar.depth.size(), b.planar.depth.size());
  ASSERT_EQ(a.planar.normal.size(), b.planar.normal.size());
  for (size_t k = 0; k < a.planar.depth.size(); ++k) {
    // Exact for values HALF can hold; baked depths round to within 2^-11.
    EXPECT_NEAR(a.planar.depth[k], b.planar.depth[k], 5e-4f) << k;
    const glm::vec3 na = a.planar.normal[k], nb = b.planar.normal[k];
    if (na == glm::vec3(0.0f)) EXPECT_EQ(nb, glm::vec3(0.0f)) << k;
    else EXPECT_GT(glm::dot(na, nb), 0.9999f) << k;  // 8-bit quantisation
  }
}

nlohmann::json readJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

void writeJson(const fs::path& path, const nlohmann::json& json) { std::ofstream(path) << json.dump(2); }

// Expects readPack to fail with a message that names `file` and contains `field`.
void expectRefused(const fs::path& dir, const fs::path& file, const std::string& field) {
  try {
    readPack(dir);
    ADD_FAILURE() << "readPack accepted a bad pack (" << field << ")";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
  }
}

bool hasLeftovers(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".old-") != std::string::npos) return true;
  }
  return false;
}

TEST(PackHash, Fnv1a64KnownVectors) {
  EXPECT_EQ(fnv1a64Hex("", 0), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64Hex("a", 1), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64Hex("foobar", 6), "85944171f73967e8");
}

TEST_F(PackTest, RoundTripFourLayers) {
  const Pack pack = makePack(8, 4, 0.3f);
  writePack(root_ / "pack", pack);
  expectSamePack(pack, readPack(root_ / "pack"));
  EXPECT_TRUE(fs::exists(root_ / "pack" / "planar_depth.exr"));
  for (int l = 0; l < 4; ++l) EXPECT_TRUE(fs::exists(root_ / "pack" / ("planar_normal_" + std::to_string(l) + ".png")));
  EXPECT_FALSE(hasLeftovers(root_));
}

TEST_F(PackTest, RoundTripEightLayersUsesSecondDepthFile) {
  const Pack pack = makePack(5, 8, 0.7f);
  writePack(root_ / "pack", pack);
  EXPECT_TRUE(fs::exists(root_ / "pack" / "planar_depth_1.exr"));
  expectSamePack(pack, readPack(root_ / "pack"));
}

// An open mesh's cap flags (PlanarLayers::cap) round trip through <rep>_cap_L.png (8 bits per
// layer, level 0 only), named by the manifest; a grid without them writes no cap file.
TEST_F(PackTest, CapFlagsRoundTripInTheirOwnFiles) {
  for (int layers : {4, 8}) {
    SCOPED_TRACE(layers);
    Pack pack = makePack(6, layers, 0.4f);
    writePack(root_ / "closed", pack);
    EXPECT_FALSE(fs::exists(root_ / "closed" / "planar_cap_0.png"));
    EXPECT_FALSE(readJson(root_ / "closed" / "manifest.json")["planar"].contains("cap_files"));
    EXPECT_TRUE(readPack(root_ / "closed").planar.cap.empty());

    for (size_t k = 0; k < pack.planar.depth.size(); ++k) pack.planar.cap.push_back(uint8_t(k * 37 % 256));
    writePack(root_ / "open", pack);
    EXPECT_EQ(readJson(root_ / "open" / "manifest.json")["planar"]["cap_files"].size(), size_t(layers));
    EXPECT_FALSE(fs::exists(root_ / "open" / "planar_cap_0.mip1.png")) << "no search reads a mip";
    const Pack read = readPack(root_ / "open");
    EXPECT_EQ(read.planar.cap, pack.planar.cap);
    expectSamePack(pack, read);
    for (const PlanarLayers& mip : read.planar.mips) EXPECT_TRUE(mip.cap.empty());
  }
}

TEST_F(PackTest, RefusesMissingOrMalformedCapFiles) {
  Pack pack = makePack(4, 4, 0.1f);
  pack.planar.cap.assign(pack.planar.depth.size(), kCapFlag);
  const fs::path dir = root_ / "pack", manifest = dir / "manifest.json";
  writePack(dir, pack);
  const auto good = readJson(manifest);
  fs::rename(dir / "planar_cap_2.png", root_ / "cap.png");
  expectRefused(dir, dir / "planar_cap_2.png", "planar.cap_files[2]");
  fs::copy_file(dir / "planar_normal_0.png", dir / "planar_cap_2.png");  // 3 channels where 1 belongs
  expectRefused(dir, dir / "planar_cap_2.png", "channels");
  fs::copy_file(root_ / "cap.png", dir / "planar_cap_2.png", fs::copy_options::overwrite_existing);
  auto json = good;
  json["planar"]["cap_files"][1] = "../planar_cap_1.png";
  writeJson(manifest, json);
  expectRefused(dir, manifest, "'planar.cap_files[1]'");
  json["planar"]["cap_files"].erase(3);
  writeJson(manifest, json);
  expectRefused(dir, manifest, "'planar.cap_files'");
  writeJson(manifest, good);
  EXPECT_EQ(readPack(dir).planar.cap, pack.planar.cap);
}

TEST_F(PackTest, DepthFileIsHalfRgbaInRowOrder) {
  Pack pack = makePack(4, 4, 0.0f);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) pack.planar.depth[pack.planar.index(i, j, 0)] = static_cast<float>(j * 4 + i) / 16.0f;
  writePack(root_ / "pack", pack);
  auto in = OIIO::ImageInput::open((root_ / "pack" / "planar_depth.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 4);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
  std::vector<float> pixels(4 * 4 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
  EXPECT_EQ(pixels[(1 * 4 + 2) * 4], 6.0f / 16.0f);  // scanline 1 = v index 1, no flip
}

// The manifest records the settings as asked (hashed) and the axis that auto chose.
TEST_F(PackTest, BakedSphereRecordsItsSettings) {
  PlanarBakeSettings settings;
  settings.resolution = 32;
  const Pack written = bakePackFromMesh(makeSphere(1.0f, 32), "sphere", root_ / "sphere", settings);
  EXPECT_EQ(written.manifest.settings,
            "planar r=32 l=4 axis=auto fit chosen_axis=" + std::string(1, "xyz"[written.planar.axis]));
  EXPECT_EQ(written.manifest.settings_hash, fnv1a64Hex("planar r=32 l=4 axis=auto fit", 29));
  EXPECT_EQ(written.manifest.source_hash.size(), 16u);
}

// What a bake returns is what its folder holds, bit for bit (half depths, 8-bit normals, the
// mips), so the run that bakes a pack draws it as every later run that reads it does.
TEST_F(PackTest, BakeReturnsExactlyWhatItWrote) {
  BakeSettings settings;
  settings.planar.resolution = 32;
  settings.cube_resolution = 16;
  const Pack baked = bakePackFromMesh(makeTorus(1.0f, 0.3f, 24, 12), "torus", root_ / "torus", settings);
  const Pack read = readPack(root_ / "torus");
  auto expectSameLayers = [](const PlanarLayers& a, const PlanarLayers& b, const char* what) {
    EXPECT_EQ(a.depth, b.depth) << what;
    EXPECT_EQ(a.normal, b.normal) << what;
    EXPECT_EQ(a.albedo, b.albedo) << what;
    EXPECT_EQ(a.cap, b.cap) << what;
    ASSERT_EQ(a.mips.size(), b.mips.size()) << what;
    ASSERT_FALSE(a.mips.empty()) << what;
    for (size_t level = 0; level < a.mips.size(); ++level) EXPECT_EQ(a.mips[level].depth, b.mips[level].depth) << what;
  };
  expectSameLayers(baked.planar, read.planar, "planar");
  ASSERT_TRUE(baked.cube && read.cube);
  for (int f = 0; f < kCubeFaces; ++f) expectSameLayers(baked.cube->faces[f], read.cube->faces[f], "cube face");
}

TEST_F(PackTest, RefusesWrongFormatVersion) {
  writePack(root_ / "pack", makePack(4, 4, 0.1f));
  auto json = readJson(root_ / "pack" / "manifest.json");
  json["format_version"] = kPackFormatVersion + 1;
  writeJson(root_ / "pack" / "manifest.json", json);
  expectRefused(root_ / "pack", root_ / "pack" / "manifest.json", "format_version");
}

TEST_F(PackTest, RefusesMissingImage) {
  writePack(root_ / "pack", makePack(4, 4, 0.1f));
  fs::remove(root_ / "pack" / "planar_normal_2.png");
  expectRefused(root_ / "pack", root_ / "pack" / "planar_normal_2.png", "planar.normal_files[2]");
  fs::remove(root_ / "pack" / "planar_depth.exr");
  expectRefused(root_ / "pack", root_ / "pack" / "planar_depth.exr", "planar.depth_file");
}

TEST_F(PackTest, RefusesImageOfWrongSizeOrChannels) {
  writePack(root_ / "pack", makePack(4, 4, 0.1f));
  writePack(root_ / "other", makePack(6, 4, 0.1f));
  fs::copy_file(root_ / "other" / "planar_depth.exr", root_ / "pack" / "planar_depth.exr",
                fs::copy_options::overwrite_existing);
  expectRefused(root_ / "pack", root_ / "pack" / "planar_depth.exr", "planar.resolution");

  writePack(root_ / "pack", makePack(4, 4, 0.1f));
  fs::copy_file(root_ / "pack" / "planar_depth.exr", root_ / "pack" / "planar_normal_0.exr");
  auto json = readJson(root_ / "pack" / "manifest.json");
  json["planar"]["normal_files"][0] = "planar_normal_0.exr";  // 4 channels where 3 belong
  writeJson(root_ / "pack" / "manifest.json", json);
  expectRefused(root_ / "pack", root_ / "pack" / "planar_normal_0.exr", "channels");
}

TEST_F(PackTest, RefusesMalformedManifest) {
  const fs::path dir = root_ / "pack";
  const fs::path manifest = dir / "manifest.json";
  writePack(dir, makePack(4, 4, 0.1f));
  const auto good = readJson(manifest);

  std::ofstream(manifest) << "{ \"format_version\": 1, ";
  expectRefused(dir, manifest, "malformed JSON");

  struct Case {
    const char* field;
    std::function<void(nlohmann::json&)> edit;
  };
  const std::vector<Case> cases = {
      {"planar.axis", [](auto& j) { j["planar"].erase("axis"); }},
      {"planar.axis", [](auto& j) { j["planar"]["axis"] = 3; }},
      {"planar.resolution", [](auto& j) { j["planar"]["resolution"] = "big"; }},
      {"planar.resolution", [](auto& j) { j["planar"]["resolution"] = 0; }},
      {"planar.resolution", [](auto& j) { j["planar"]["resolution"] = 9000; }},
      {"planar.layer_count", [](auto& j) { j["planar"]["layer_count"] = 3; }},
      {"planar.layer_count", [](auto& j) { j["planar"]["layer_count"] = 10; }},
      {"box", [](auto& j) { j["box"]["max"][0] = -5.0; }},
      {"box.min", [](auto& j) { j["box"]["min"] = {1, 2}; }},
      {"source_hash", [](auto& j) { j["source_hash"] = 12; }},
      {"bake_report.lost_surface_fraction", [](auto& j) { j["bake_report"]["lost_surface_fraction"] = 2.0; }},
      {"planar.depth_file", [](auto& j) { j["planar"]["depth_file"] = "../planar_depth.exr"; }},
      {"planar.normal_files[1]", [](auto& j) { j["planar"]["normal_files"][1] = "/etc/passwd"; }},
      {"planar.normal_files", [](auto& j) { j["planar"]["normal_files"].erase(3); }},
      {"format_version", [](auto& j) { j.erase("format_version"); }},
  };
  for (const Case& c : cases) {
    auto json = good;
    c.edit(json);
    writeJson(manifest, json);
    SCOPED_TRACE(c.field);
    expectRefused(dir, manifest, std::string("'") + c.field + "'");
  }
  fs::remove(manifest);
  expectRefused(dir, manifest, "missing");
}

TEST_F(PackTest, FailedWriteKeepsOldPackAndLeavesNoTemporary) {
  const Pack old_pack = makePack(4, 4, 0.2f);
  writePack(root_ / "pack", old_pack);
  Pack broken = makePack(4, 4, 0.9f);
  broken.planar.normal.resize(3);  // fails after the depth file is already written
  EXPECT_THROW(writePack(root_ / "pack", broken), std::invalid_argument);
  expectSamePack(old_pack, readPack(root_ / "pack"));
  EXPECT_FALSE(hasLeftovers(root_));
}

TEST_F(PackTest, ReplacesExistingPack) {
  writePack(root_ / "pack", makePack(4, 4, 0.2f));
  const Pack newer = makePack(6, 4, 0.4f);
  writePack(root_ / "pack", newer);
  expectSamePack(newer, readPack(root_ / "pack"));
  EXPECT_FALSE(hasLeftovers(root_));
}

TEST_F(PackTest, BakeFromBadFileWritesNothing) {
  std::ofstream(root_ / "bad.obj") << "v 0 0 0\n";
  EXPECT_THROW(bakePackFromFile(root_ / "bad.obj", root_ / "pack", PlanarBakeSettings{}), InputError);
  EXPECT_FALSE(fs::exists(root_ / "pack"));
  EXPECT_FALSE(hasLeftovers(root_));
}

}  // namespace
}  // namespace boxcast
