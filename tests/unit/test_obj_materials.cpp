// An OBJ with several materials: each face takes its own usemtl material, its texture where the
// MTL names one (in place of its Kd), its Kd where not, grey before any usemtl.
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/mesh_loader.h"
#include "core/image_codec.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

class ObjMaterialsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("boxcast_obj_materials_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  void write(const std::string& name, const std::string& text) { std::ofstream(root_ / name, std::ios::binary) << text; }

  // A 2x2 PNG of one colour (8-bit sRGB, as files store it).
  void writeTexture(const std::string& name, std::array<uint8_t, 3> rgb) {
    std::vector<uint8_t> pixels(4 * 3);
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = rgb[i % 3];
    ImageFormat format;
    format.width = format.height = 2;
    format.channels = 3;
    imageCodec().write(root_ / name, root_ / name, format, SampleType::UInt8, pixels.data());
  }

  fs::path root_;
};

glm::vec3 encoded(std::array<uint8_t, 3> rgb) { return glm::vec3(rgb[0], rgb[1], rgb[2]) / 255.0f; }

void expectNear(glm::vec3 actual, glm::vec3 expected, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], 1e-3f) << what << " channel " << c;
}

// A closed cube of six quads (two triangles each, in face order): one before any usemtl, then
// red, blue, blue, plain (Kd only) and red again. The textured materials' Kd is grey: a texture
// replaces it.
TEST_F(ObjMaterialsTest, EachFaceTakesItsOwnMaterialsTextureOrColour) {
  const std::array<uint8_t, 3> red{200, 40, 40}, blue{30, 60, 220};
  writeTexture("red.png", red);
  writeTexture("blue.png", blue);
  write("cube.mtl",
        "newmtl red\nKd 0.5 0.5 0.5\nmap_Kd red.png\n"
        "newmtl blue\nKd 0.5 0.5 0.5\nmap_Kd blue.png\n"
        "newmtl plain\nKd 0.2 0.6 0.4\n");
  write("cube.obj",
        "mtllib cube.mtl\n"
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "f 1/1 4/4 3/3 2/2\n"
        "usemtl red\nf 5/1 6/2 7/3 8/4\n"
        "usemtl blue\nf 1/1 2/2 6/3 5/4\nf 2/1 3/2 7/3 6/4\n"
        "usemtl plain\nf 3/1 4/2 8/3 7/4\n"
        "usemtl red\nf 4/1 1/2 5/3 8/4\n");
  const TriangleMesh mesh = loadMesh(root_ / "cube.obj");
  ASSERT_EQ(mesh.triangles.size(), 12u);

  const glm::vec3 grey(kDefaultAlbedo), plain(0.2f, 0.6f, 0.4f);
  const glm::vec3 per_face[6] = {grey, encoded(red), encoded(blue), encoded(blue), plain, encoded(red)};
  for (uint32_t t = 0; t < 12; ++t) {
    const std::string what = "triangle " + std::to_string(t);
    expectNear(mesh.albedoAt(t, 0.2f, 0.3f), per_face[t / 2], what);
    expectNear(mesh.albedoAt(t, 0.6f, 0.1f), per_face[t / 2], what);
  }

  // One material per MTL entry used (red used twice is one), and the default.
  ASSERT_EQ(mesh.materials.size(), 4u);
  EXPECT_EQ(mesh.materials[0].name, "default");
  EXPECT_EQ(mesh.materials[1].name, "red");
  EXPECT_EQ(mesh.materials[2].name, "blue");
  EXPECT_EQ(mesh.materials[3].name, "plain");
  EXPECT_FALSE(mesh.materials[0].texture);
  EXPECT_TRUE(mesh.materials[1].texture && mesh.materials[2].texture);
  EXPECT_NE(mesh.materials[1].texture, mesh.materials[2].texture);
  EXPECT_FALSE(mesh.materials[3].texture);
  EXPECT_EQ(mesh.triangle_materials, (std::vector<uint32_t>{0, 0, 1, 1, 2, 2, 2, 2, 3, 3, 1, 1}));
}

// Two materials naming one texture file share one image (the GPU uploads it once), each keeping
// its own name.
TEST_F(ObjMaterialsTest, MaterialsNamingOneTextureShareIt) {
  writeTexture("skin.png", {90, 180, 90});
  write("two.mtl", "newmtl a\nmap_Kd skin.png\nnewmtl b\nmap_Kd skin.png\n");
  write("two.obj",
        "mtllib two.mtl\n"
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "usemtl a\nf 1/1 3/3 2/2\nf 1/1 2/2 4/3\n"
        "usemtl b\nf 1/1 4/3 3/2\nf 2/1 3/2 4/3\n");
  const TriangleMesh mesh = loadMesh(root_ / "two.obj");
  ASSERT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.materials[0].name, "a");
  EXPECT_EQ(mesh.materials[1].name, "b");
  ASSERT_TRUE(mesh.materials[0].texture);
  EXPECT_EQ(mesh.materials[0].texture, mesh.materials[1].texture);
  for (uint32_t t = 0; t < 4; ++t) expectNear(mesh.albedoAt(t, 0.3f, 0.3f), encoded({90, 180, 90}), "tetrahedron");
}

}  // namespace
}  // namespace boxcast
