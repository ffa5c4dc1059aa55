// Format version 2 packs: cube and animation round trips through writePack / readPack (colour and
// mips included), and hostile packs: sizes checked against the manifest before anything is
// allocated, absurd sizes, names that leave the folder, symlinks out of it, and every missing or
// mis-sized cube / albedo / mip / atlas image refused naming the file and the manifest field.
#include <unistd.h>

#include <chrono>
#include <fstream>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "core/input_error.h"
#include "core/layer_mips.h"
#include "core/pack.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

class PackV2 : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("boxcast_packv2_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A coloured torus, planar 16^2 x 4 and cube 6 x 8^2 x 4 (optionally wobbling over 3 frames).
  Pack bake(const fs::path& dir, bool animated) {
    TriangleMesh torus = makeTorus(1.0f, 0.35f, 24, 12);
    for (size_t c = 0; c < 3 * torus.triangles.size(); ++c)
      torus.corner_colors.push_back(glm::vec3(static_cast<float>(c % 3) / 2.0f, 0.25f, 1.0f));
    BakeSettings s;
    s.planar.resolution = 16;
    s.cube_resolution = 8;
    s.report = false;
    if (animated) {
      s.deform = Deformation::kWobble;
      s.frame_count = 3;
    }
    return bakePackFromMesh(torus, "torus", dir, s);
  }

  json manifest(const fs::path& dir) {
    std::ifstream in(dir / "manifest.json");
    return json::parse(in);
  }
  void setManifest(const fs::path& dir, const json& j) { std::ofstream(dir / "manifest.json") << j.dump(2); }

  // A solid-grey image of the given size and channels (EXR half or PNG by the extension).
  static void writeImage(const fs::path& path, int width, int height, int channels) {
    std::vector<float> pixels(static_cast<size_t>(width) * height * channels, 0.5f);
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    const bool exr = path.extension() == ".exr";
    ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(width, height, channels, exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    out->close();
  }

  fs::path root_;
};

void expectRefused(const fs::path& dir, const fs::path& file, const std::string& field) {
  try {
    readPack(dir);
    ADD_FAILURE() << "accepted a bad pack (" << field << ")";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
  }
}

void expectSameGrid(const PlanarLayers& a, const PlanarLayers& b) {
  ASSERT_EQ(a.resolution, b.resolution);
  ASSERT_EQ(a.layer_count, b.layer_count);
  ASSERT_EQ(a.depth.size(), b.depth.size());
  for (size_t k = 0; k < a.depth.size(); ++k) {
    EXPECT_NEAR(a.depth[k], b.depth[k], 5e-4f) << k;  // half float
    if (a.normal[k] != glm::vec3(0.0f)) {
      EXPECT_GT(glm::dot(a.normal[k], b.normal[k]), 0.99f) << k;
    }
    if (!a.albedo.empty()) {
      EXPECT_LT(glm::length(a.albedo[k] - b.albedo[k]), 0.01f) << k;  // 8 bits
    }
  }
}

// Level 0 as baked; the mips as buildLayerMips makes them from it (writePack builds them).
void expectSameWithMips(const PlanarLayers& baked, const PlanarLayers& read, int max_levels) {
  expectSameGrid(baked, read);
  PlanarLayers expected = baked;
  buildLayerMips(expected, max_levels);
  ASSERT_EQ(read.mips.size(), expected.mips.size());
  ASSERT_GT(read.mips.size(), 0u);
  for (size_t m = 0; m < read.mips.size(); ++m) expectSameGrid(expected.mips[m], read.mips[m]);
}

TEST_F(PackV2, CubeWithColourAndMipsRoundTrips) {
  const Pack baked = bake(root_ / "pack", false);
  const Pack read = readPack(root_ / "pack");
  EXPECT_EQ(read.manifest.format_version, kPackFormatVersion);
  expectSameWithMips(baked.planar, read.planar, 0);
  ASSERT_TRUE(baked.cube && read.cube);
  EXPECT_EQ(read.cube->centre, baked.cube->centre);
  EXPECT_EQ(read.cube->radius, baked.cube->radius);
  for (int f = 0; f < kCubeFaces; ++f) expectSameWithMips(baked.cube->faces[f], read.cube->faces[f], 0);
  // Colour made it: some layer is not grey.
  bool coloured = false;
  for (const glm::vec3& a : read.planar.albedo) coloured |= a.z > 0.9f;
  EXPECT_TRUE(coloured);
  ASSERT_EQ(read.manifest.report.size(), 2u);
  EXPECT_EQ(read.manifest.report[1].representation, "cube");
}

TEST_F(PackV2, AnimationAtlasesRoundTrip) {
  const Pack baked = bake(root_ / "pack", true);
  const Pack read = readPack(root_ / "pack");
  ASSERT_TRUE(read.manifest.animation);
  const Animation& a = *read.manifest.animation;
  EXPECT_EQ(a.frame_count, 3);
  EXPECT_EQ(a.source, "deform wobble");
  ASSERT_EQ(a.clips.size(), 1u);
  EXPECT_EQ(a.clips[0].name, "wobble");
  EXPECT_EQ(a.clips[0].frame_count, 3);
  EXPECT_TRUE(a.clips[0].loop);
  EXPECT_EQ(a.planar_tiles.columns, baked.manifest.animation->planar_tiles.columns);
  EXPECT_EQ(a.planar_tiles.gutter, baked.manifest.animation->planar_tiles.gutter);
  EXPECT_EQ(a.cube_tiles.tile_resolution, 8);
  EXPECT_EQ(read.planar.resolution, 0);  // animated: the frames live in the atlas
  // Atlases keep a gutter texel per level, so they mip as far as the gutter allows.
  auto limit = [](const TileGrid& t) {
    int levels = 1;
    for (int g = t.gutter, r = t.tile_resolution; g >= 2 && g % 2 == 0 && r % 2 == 0; g /= 2, r /= 2) ++levels;
    return levels;
  };
  expectSameGrid(baked.planar_atlas, read.planar_atlas);
  EXPECT_EQ(static_cast<int>(read.planar_atlas.mips.size()) + 1, mipLevelCount(read.planar_atlas.resolution, limit(a.planar_tiles)));
  for (int f = 0; f < kCubeFaces; ++f) expectSameWithMips(baked.cube->faces[f], read.cube->faces[f], limit(a.cube_tiles));
}

TEST_F(PackV2, HugeClaimedResolutionIsRefusedBeforeAllocating) {
  const fs::path dir = root_ / "pack";
  bake(dir, false);
  json j = manifest(dir);
  j.erase("cube");
  j["planar"]["mip_levels"] = 1;
  for (const int claimed : {8192, 2048}) {
    SCOPED_TRACE(claimed);
    j["planar"]["resolution"] = claimed;
    setManifest(dir, j);
    writeImage(dir / "planar_depth.exr", 4, 4, 4);  // a 4x4 EXR where 8192^2 is claimed
    const auto start = std::chrono::steady_clock::now();
    // 8192: over the decoded-size limit, from the manifest alone; 2048: within it, so the first
    // image header is what refuses it, before the layer arrays (~470 MB) are allocated.
    expectRefused(dir, claimed == 8192 ? dir / "manifest.json" : dir / "planar_depth.exr", "planar.resolution");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.2);
  }
}

TEST_F(PackV2, AbsurdSizesAreRefusedNamingTheField) {
  const fs::path dir = root_ / "pack";
  bake(dir, false);
  const json good = manifest(dir);
  const struct {
    const char* field;
    std::function<void(json&)> edit;
  } cases[] = {
      {"planar.resolution", [](json& j) { j["planar"]["resolution"] = -16; }},
      {"planar.resolution", [](json& j) { j["planar"]["resolution"] = 1e12; }},
      {"planar.resolution", [](json& j) { j["planar"]["resolution"] = 4000000000ll; }},
      {"cube.resolution", [](json& j) { j["cube"]["resolution"] = 20000; }},
      {"planar.mip_levels", [](json& j) { j["planar"]["mip_levels"] = 40; }},
      {"planar.mip_levels", [](json& j) { j["planar"]["mip_levels"] = 0; }},
      {"cube.layer_count", [](json& j) { j["cube"]["layer_count"] = 1000; }},
      {"cube.radius", [](json& j) { j["cube"]["radius"] = -1.0; }},
      {"cube.face_order", [](json& j) { j["cube"]["face_order"] = "+x +y +z -x -y -z"; }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.field);
    json j = good;
    c.edit(j);
    setManifest(dir, j);
    expectRefused(dir, dir / "manifest.json", std::string("'") + c.field + "'");
  }
}

TEST_F(PackV2, NamesThatLeaveTheFolderAreRefused) {
  const fs::path dir = root_ / "pack";
  bake(dir, false);
  const json good = manifest(dir);
  const struct {
    const char* field;
    std::function<void(json&)> edit;
  } cases[] = {
      {"planar.depth_file", [](json& j) { j["planar"]["depth_file"] = "sub/planar_depth.exr"; }},
      {"planar.depth_file", [](json& j) { j["planar"]["depth_file"] = "..\\planar_depth.exr"; }},
      {"cube.depth_file", [](json& j) { j["cube"]["depth_file"] = "../other/cube_depth.exr"; }},
      {"cube.depth_file", [](json& j) { j["cube"]["depth_file"] = ".."; }},
      {"planar.albedo_files[0]", [](json& j) { j["planar"]["albedo_files"][0] = "/tmp/planar_albedo_0.png"; }},
      {"cube.normal_files[3]", [](json& j) { j["cube"]["normal_files"][3] = ""; }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.field);
    json j = good;
    c.edit(j);
    setManifest(dir, j);
    expectRefused(dir, dir / "manifest.json", std::string("'") + c.field);
  }
}

TEST_F(PackV2, SymlinkOutOfThePackIsRefused) {
  const fs::path dir = root_ / "pack";
  bake(dir, false);
  // A valid image of the right size, but outside the pack: following it would read any file.
  fs::copy_file(dir / "planar_albedo_1.png", root_ / "outside.png");
  fs::remove(dir / "planar_albedo_1.png");
  fs::create_symlink(root_ / "outside.png", dir / "planar_albedo_1.png");
  expectRefused(dir, dir / "planar_albedo_1.png", "symlink pointing outside the pack");
  fs::remove(dir / "planar_albedo_1.png");
  fs::create_symlink("../outside.png", dir / "planar_albedo_1.png");  // relative, same thing
  expectRefused(dir, dir / "planar_albedo_1.png", "symlink pointing outside the pack");
  // A link within the pack is fine.
  fs::remove(dir / "planar_albedo_1.png");
  fs::copy_file(root_ / "outside.png", dir / "copy.png");
  fs::create_symlink("copy.png", dir / "planar_albedo_1.png");
  EXPECT_NO_THROW(readPack(dir));
}

TEST_F(PackV2, MissingOrMisSizedImagesNameTheFileAndField) {
  const fs::path dir = root_ / "pack";
  bake(dir, false);
  const fs::path keep = root_ / "keep";
  fs::copy(dir, keep);
  const struct {
    const char* file;
    const char* field;
    int width, height, channels;  // 0: delete the file instead
  } cases[] = {
      {"cube_depth.exr", "cube.depth_file", 0, 0, 0},
      {"cube_depth.exr", "cube.resolution", 8, 8, 4},  // one face where six belong
      {"cube_normal_2.png", "cube.normal_files[2]", 0, 0, 0},
      {"cube_albedo_3.png", "cube.resolution", 8, 40, 3},
      {"planar_albedo_2.png", "planar.albedo_files[2]", 0, 0, 0},
      {"planar_albedo_0.png", "planar.resolution", 15, 16, 3},
      {"planar_albedo_0.png", "planar.albedo_files[0]", 16, 16, 4},  // RGBA where RGB belongs
      {"planar_depth.mip1.exr", "planar.mip_levels", 0, 0, 0},
      {"planar_normal_1.mip2.png", "planar.mip_levels (level 2)", 3, 3, 3},
      {"cube_albedo_0.mip1.png", "cube.mip_levels", 0, 0, 0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.file) + " " + c.field);
    fs::remove_all(dir);
    fs::copy(keep, dir);
    if (c.width == 0) fs::remove(dir / c.file);
    else writeImage(dir / c.file, c.width, c.height, c.channels);
    expectRefused(dir, dir / c.file, c.field);
  }
}

TEST_F(PackV2, AnimationTilesMustMatchTheAtlas) {
  const fs::path dir = root_ / "pack";
  bake(dir, true);
  const json good = manifest(dir);
  const struct {
    const char* field;
    std::function<void(json&)> edit;
  } cases[] = {
      {"planar.tiles.columns", [](json& j) { j["planar"]["tiles"].erase("columns"); }},
      {"planar.tiles", [](json& j) { j["planar"]["tiles"]["gutter"] = j["planar"]["tiles"]["gutter"].get<int>() + 1; }},
      // More frames than tiles, the clip table agreeing with the frame count.
      {"planar.tiles", [](json& j) { j["animation"]["frame_count"] = 99, j["animation"]["clips"][0]["frame_count"] = 99; }},
      {"cube.tiles",
       [](json& j) { j.erase("planar"), j["animation"]["frame_count"] = 99, j["animation"]["clips"][0]["frame_count"] = 99; }},
      // A clip table that disagrees with the atlas, or with itself.
      {"animation.clips", [](json& j) { j["animation"]["frame_count"] = 4; }},  // a frame no clip holds
      {"animation.clips", [](json& j) { j["animation"]["clips"] = json::array(); }},
      {"animation.clips[0].frame_count", [](json& j) { j["animation"]["clips"][0]["frame_count"] = 4; }},
      {"animation.clips[0].first_frame", [](json& j) { j["animation"]["clips"][0]["first_frame"] = 1; }},
      {"animation.clips[0].frames_per_second", [](json& j) { j["animation"]["clips"][0]["frames_per_second"] = 0; }},
      {"animation.clips[0].frames_per_second", [](json& j) { j["animation"]["clips"][0]["frames_per_second"] = "24"; }},
      {"animation.clips[0].loop", [](json& j) { j["animation"]["clips"][0].erase("loop"); }},
      {"animation.clips[0].name", [](json& j) { j["animation"]["clips"][0]["name"] = ""; }},
      {"animation.clips[1].name",
       [](json& j) {
         json second = j["animation"]["clips"][0];
         j["animation"]["clips"][0]["frame_count"] = 1;
         second["first_frame"] = 1, second["frame_count"] = 2;
         j["animation"]["clips"].push_back(second);  // the same name twice
       }},
      {"animation.clips[1].first_frame",
       [](json& j) {
         json second = j["animation"]["clips"][0];
         j["animation"]["clips"][0]["frame_count"] = 2;
         second["name"] = "other", second["first_frame"] = 1, second["frame_count"] = 1;
         j["animation"]["clips"].push_back(second);  // overlaps the first
       }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.field);
    json j = good;
    c.edit(j);
    setManifest(dir, j);
    expectRefused(dir, dir / "manifest.json", std::string("'") + c.field);
  }
}

}  // namespace
}  // namespace boxcast
