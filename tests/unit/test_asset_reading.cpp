// One bake reads its asset with assimp once (asset_import.h's AssetScene, counted by
// assimpReadCount), its warnings said once; an MD2's skin found beside it; and the axes 3DS and
// DirectX X files come in with: +Y up, right-handed, wound outward, on files written here whose
// every vertex is known and on assimp's test models that stand on their floor.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/asset_import.h"
#include "baker/bake_pack.h"
#include "baker/mesh_loader.h"
#include "baker/obj_materials.h"
#include "baker/rig_import.h"
#include "core/input_error.h"
#include "tests/test_models.h"

namespace boxcast {
namespace {

namespace fs = std::filesystem;
using test::assimpModel;

class AssetReading : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("boxcast_reading_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setMeshWarningHandler([this](const std::string& line) { warnings_.push_back(line); });
  }
  void TearDown() override {
    setMeshWarningHandler(nullptr);
    fs::remove_all(dir_);
  }
  // Small and quick: what is counted is the reading, not the bake.
  static BakeSettings tinyBake() {
    BakeSettings s;
    s.planar.resolution = 16;
    s.bake_cube = false;
    s.fit_to_mesh = false;
    s.report = false;
    return s;
  }
  size_t warningsSaying(const std::string& text) const {
    return size_t(std::count_if(warnings_.begin(), warnings_.end(),
                                [&](const std::string& w) { return w.find(text) != std::string::npos; }));
  }
  fs::path dir_;
  std::vector<std::string> warnings_;
};

// ---------------------------------------------------------------------------------------------
// One reading per bake.

TEST_F(AssetReading, ABakeOfAStillAssetWithItsBufferAndTextureReadsItOnce) {
  const BakeSource source{assimpModel("glTF2/BoxTextured-glTF/BoxTextured.gltf"), ""};
  const fs::path pack = dir_ / "box.pack";
  unsigned long before = assimpReadCount();
  // No pack yet: nothing to compare, nothing read.
  EXPECT_FALSE(packUpToDate(source, pack, tinyBake()));
  EXPECT_EQ(assimpReadCount() - before, 0u);
  before = assimpReadCount();
  bakePackFromSource(source, pack, tinyBake());
  EXPECT_EQ(assimpReadCount() - before, 1u);
  // The hash the bake wrote from its one reading is the one a later check computes on its own.
  before = assimpReadCount();
  EXPECT_TRUE(packUpToDate(source, pack, tinyBake()));
  EXPECT_EQ(assimpReadCount() - before, 1u);
  // Other settings: the pack is stale without reading the source.
  BakeSettings other = tinyBake();
  other.planar.resolution = 32;
  before = assimpReadCount();
  EXPECT_FALSE(packUpToDate(source, pack, other));
  EXPECT_EQ(assimpReadCount() - before, 0u);
}

TEST_F(AssetReading, ABakeOfAnMd2sClipsTakesTheMeshTheRigAndTheHashFromOneReading) {
  const BakeSource source{assimpModel("MD2/sydney.md2"), ""};
  BakeSettings settings = tinyBake();
  settings.clips = {"run"};
  const unsigned long before = assimpReadCount();
  const Pack pack = bakePackFromSource(source, dir_ / "sydney.pack", settings);
  EXPECT_EQ(assimpReadCount() - before, 1u);
  ASSERT_TRUE(pack.manifest.animation.has_value());
  EXPECT_EQ(pack.manifest.animation->frame_count, 6);
  EXPECT_EQ(pack.manifest.source_hash, sourceHash(source));
}

TEST_F(AssetReading, ASkinnedAssetsRigComesFromTheStaticImportsReading) {
  const fs::path path = assimpModel("X/BCN_Epileptic.X");
  const unsigned long before = assimpReadCount();
  std::shared_ptr<AssetScene> reading;
  const TriangleMesh mesh = loadMesh(path, false, reading);
  ASSERT_TRUE(reading);
  const Rig rig = importRig(*reading);
  EXPECT_EQ(assimpReadCount() - before, 1u);
  // The same rig as a reading of its own.
  const Rig alone = importRig(path, false);
  EXPECT_EQ(rig.bind_mesh.positions, alone.bind_mesh.positions);
  EXPECT_EQ(rig.bind_mesh.triangles, alone.bind_mesh.triangles);
  EXPECT_EQ(rig.joints.size(), alone.joints.size());
  ASSERT_EQ(rig.clips.size(), alone.clips.size());
  for (size_t c = 0; c < rig.clips.size(); ++c) EXPECT_EQ(rig.clips[c].channels.size(), alone.clips[c].channels.size());
  // An OpenMesh format keeps no reading.
  loadMesh(assimpModel("OBJ/box.obj"), false, reading);
  EXPECT_FALSE(reading);
}

TEST_F(AssetReading, WhatAssimpRepairedIsSaidOnceByABakeThatTakesTheRigToo) {
  // IndexOutOfRange.gltf is repaired (its out-of-range indices dropped) and carries no clips: the
  // bake reads its rig too, and said each repair twice when the rig was a second reading.
  const BakeSource source{assimpModel("glTF2/IndexOutOfRange/IndexOutOfRange.gltf"), ""};
  bakePackFromSource(source, dir_ / "repaired.pack", tinyBake());
  const size_t repairs = warningsSaying("assimp repaired it: ");
  EXPECT_GE(repairs, 1u);
  for (const std::string& w : warnings_)
    EXPECT_EQ(std::count(warnings_.begin(), warnings_.end(), w), 1) << w;
  // The same lines as the static import alone says.
  warnings_.clear();
  loadMesh(source.mesh);
  EXPECT_EQ(warningsSaying("assimp repaired it: "), repairs);
}

// ---------------------------------------------------------------------------------------------
// An MD2's skin.

const AlbedoImage* onlyTexture(const TriangleMesh& mesh) {
  for (const SurfaceMaterial& m : mesh.materials)
    if (m.texture) return m.texture.get();
  return nullptr;
}

TEST_F(AssetReading, AnMd2ThatNamesNoSkinTakesTheImageBesideItByItsNameWithAWarning) {
  struct Case {
    const char* model;
    const char* skin;
  };
  for (const Case c : {Case{"MD2/sydney.md2", "sydney.bmp"}, Case{"MD2/faerie.md2", "faerie2.bmp"}}) {
    SCOPED_TRACE(c.model);
    warnings_.clear();
    const fs::path path = assimpModel(c.model);
    const TriangleMesh mesh = loadMesh(path);
    const AlbedoImage* texture = onlyTexture(mesh);
    ASSERT_NE(texture, nullptr);
    const auto skin = readAlbedoImage(path.parent_path() / c.skin);
    EXPECT_EQ(texture->width, skin->width);
    EXPECT_EQ(texture->rgba8, skin->rgba8);
    EXPECT_EQ(mesh.corner_uvs.size(), 3 * mesh.triangles.size());
    EXPECT_EQ(warningsSaying(path.string() + ": names no skin; took " + c.skin + " beside it"), 1u);
    // The bake's hash covers the skin, so that editing it re-bakes.
    const std::vector<fs::path> files = meshDependencies(path);
    EXPECT_NE(std::find(files.begin(), files.end(), path.parent_path() / c.skin), files.end());
    // The rig's bind mesh has it too, without a second warning.
    const Rig rig = importRig(path, false);
    EXPECT_NE(onlyTexture(rig.bind_mesh), nullptr);
  }
}

TEST_F(AssetReading, SydneysAlbedoIsHerSkinsNotGrey) {
  // Read at each triangle's centre: the colours of her skin (sRGB), spread as the image's are, not
  // the one grey of an untextured mesh.
  const TriangleMesh mesh = loadMesh(assimpModel("MD2/sydney.md2"));
  glm::dvec3 sum(0.0), sum2(0.0);
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::dvec3 c(linearToSrgb(mesh.albedoAt(t, 1.0f / 3.0f, 1.0f / 3.0f)));
    sum += c;
    sum2 += c * c;
  }
  const double n = double(mesh.triangles.size());
  const glm::dvec3 mean = sum / n, spread = glm::sqrt(glm::max(sum2 / n - mean * mean, 0.0));
  // Held near the figures measured (docs/results/real_assets.md, "One reading per bake"):
  // untextured, every triangle would read the default grey, with no spread.
  EXPECT_NEAR(mean.x, 0.288, 0.01);
  EXPECT_NEAR(mean.y, 0.281, 0.01);
  EXPECT_NEAR(mean.z, 0.271, 0.01);
  EXPECT_GT(spread.x, 0.24);
  EXPECT_GT(spread.y, 0.21);
  EXPECT_GT(spread.z, 0.20);
}

// A copy of sydney.md2 whose header names `skin` (Quake's own 64-byte path), in `dir`.
fs::path sydneyNamingSkin(const fs::path& dir, const std::string& skin) {
  std::ifstream in(assimpModel("MD2/sydney.md2"), std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto field = [&](int index) -> uint32_t* { return reinterpret_cast<uint32_t*>(bytes.data() + 4 * index); };
  // Header: ident, version, skin size, frame size, num_skins (5) ... ofs_skins (11) .. ofs_end (16).
  const uint32_t at = *field(11);
  *field(5) = 1;
  for (int f = 12; f <= 16; ++f) *field(f) += 64;
  std::vector<uint8_t> name(64, 0);
  std::memcpy(name.data(), skin.data(), std::min<size_t>(skin.size(), 63));
  bytes.insert(bytes.begin() + at, name.begin(), name.end());
  const fs::path path = dir / "sydney.md2";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

TEST_F(AssetReading, AnMd2sQuakeSkinPathIsLookedUpBesideItInAnotherFormat) {
  const fs::path path = sydneyNamingSkin(dir_, "models/players/sydney/sydney.pcx");
  // Alone: the skin it names is missing, and so is any other.
  const TriangleMesh bare = loadMesh(path);
  EXPECT_EQ(onlyTexture(bare), nullptr);
  EXPECT_EQ(warningsSaying("sydney.pcx: texture named by " + path.string() + " is missing"), 1u);
  EXPECT_THROW(loadMesh(path, true), InputError);
  // With the BMP beside it: taken, and said.
  warnings_.clear();
  fs::copy_file(assimpModel("MD2/sydney.bmp"), dir_ / "sydney.bmp");
  const TriangleMesh mesh = loadMesh(path, true);
  EXPECT_NE(onlyTexture(mesh), nullptr);
  EXPECT_EQ(warningsSaying(path.string() + ": its skin models/players/sydney/sydney.pcx is missing; took sydney.bmp "
                           "beside it (the same name in another format)"),
            1u);
}

TEST_F(AssetReading, AnMd2AloneWithoutASkinIsUntexturedAndSaysNothingOfIt) {
  fs::copy_file(assimpModel("MD2/sydney.md2"), dir_ / "sydney.md2");
  const TriangleMesh mesh = loadMesh(dir_ / "sydney.md2", true);
  EXPECT_EQ(onlyTexture(mesh), nullptr);
  EXPECT_EQ(warningsSaying("skin"), 0u);
}

// ---------------------------------------------------------------------------------------------
// Up axes and handedness.

double signedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const glm::uvec3& t : mesh.triangles)
    volume += glm::dot(glm::dvec3(mesh.positions[t.x]),
                       glm::cross(glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z])));
  return volume / 6.0;
}

bool hasVertex(const TriangleMesh& mesh, glm::vec3 p) {
  return std::any_of(mesh.positions.begin(), mesh.positions.end(),
                     [&](const glm::vec3& q) { return glm::length(q - p) < 1e-5f; });
}

// DirectX is left-handed, +Y up, +Z away from the viewer, front faces clockwise: a tetrahedron at
// the origin with its corners on +X (right), +Y (up) and +Z (ahead), wound clockwise seen from
// outside, as Direct3D culls (the fuzz seed x_tetrahedron is wound the other way: inside out).
constexpr const char* kDirectXTetrahedron = R"(xof 0303txt 0032
Mesh tetra {
 4;
 0.0;0.0;0.0;,
 1.0;0.0;0.0;,
 0.0;1.0;0.0;,
 0.0;0.0;1.0;;
 4;
 3;0,2,1;,
 3;0,1,3;,
 3;0,3,2;,
 3;1,2,3;;
}
)";

TEST_F(AssetReading, DirectXComesInRightHandedWithYUpAndAheadAtMinusZWoundOutward) {
  const fs::path path = dir_ / "tetra.x";
  std::ofstream(path) << kDirectXTetrahedron;
  const TriangleMesh mesh = importAsset(path, true);
  // glTF's frame: right stays +X, up +Y, and DirectX's ahead (+Z, into the screen) is -Z.
  EXPECT_TRUE(hasVertex(mesh, {1, 0, 0}));
  EXPECT_TRUE(hasVertex(mesh, {0, 1, 0}));
  EXPECT_TRUE(hasVertex(mesh, {0, 0, -1}));
  // Counter-clockwise from outside: the enclosed volume is positive, with nothing turned.
  EXPECT_NEAR(signedVolume(mesh), 1.0 / 6.0, 1e-6);
  EXPECT_EQ(warningsSaying("inside out"), 0u);
}

// 3D Studio (3ds Max) is right-handed with +Z up and +Y away from the viewer of its front view.
std::vector<uint8_t> threeDsTetrahedron() {
  auto chunk = [](uint16_t id, const std::vector<uint8_t>& body) {
    std::vector<uint8_t> out(6);
    const uint32_t length = uint32_t(6 + body.size());
    std::memcpy(out.data(), &id, 2);
    std::memcpy(out.data() + 2, &length, 4);
    out.insert(out.end(), body.begin(), body.end());
    return out;
  };
  auto put = [](std::vector<uint8_t>& out, const auto& value) {
    const auto* bytes = reinterpret_cast<const uint8_t*>(&value);
    out.insert(out.end(), bytes, bytes + sizeof(value));
  };
  std::vector<uint8_t> vertices, faces;
  put(vertices, uint16_t(4));
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) put(vertices, v);
  // Counter-clockwise seen from outside, as Max winds its faces.
  put(faces, uint16_t(4));
  for (uint16_t i : {0, 2, 1, 0, 0, 3, 2, 0, 0, 1, 3, 0, 1, 2, 3, 0}) put(faces, i);
  std::vector<uint8_t> trimesh = chunk(0x4110, vertices);
  const std::vector<uint8_t> face_list = chunk(0x4120, faces);
  trimesh.insert(trimesh.end(), face_list.begin(), face_list.end());
  std::vector<uint8_t> object = {'t', 'e', 't', 'r', 'a', 0};
  const std::vector<uint8_t> mesh = chunk(0x4100, trimesh);
  object.insert(object.end(), mesh.begin(), mesh.end());
  return chunk(0x4D4D, chunk(0x3D3D, chunk(0x4000, object)));
}

TEST_F(AssetReading, ThreeDsZUpComesInWithYUpAndItsBackAtMinusZWoundOutward) {
  const fs::path path = dir_ / "tetra.3ds";
  const std::vector<uint8_t> bytes = threeDsTetrahedron();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const TriangleMesh mesh = importAsset(path, false);
  // A quarter turn about X, no mirror: Max's up (+Z) is +Y, its back (+Y) is -Z, right stays.
  EXPECT_TRUE(hasVertex(mesh, {1, 0, 0}));
  EXPECT_TRUE(hasVertex(mesh, {0, 1, 0}));
  EXPECT_TRUE(hasVertex(mesh, {0, 0, -1}));
  EXPECT_NEAR(signedVolume(mesh), 1.0 / 6.0, 1e-6);
}

TEST_F(AssetReading, AssimpsThreeDsAndDirectXModelsStandOnTheirFloorUpright) {
  // CameraRollAnim's box rests on 3ds Max's ground plane (z = 0): at y = 0, above it.
  // fromtruespace_bin32.x stands on DirectX's (y = 0) as exported.
  for (const char* model : {"3DS/CameraRollAnim.3ds", "X/fromtruespace_bin32.x"}) {
    SCOPED_TRACE(model);
    const TriangleMesh mesh = importAsset(assimpModel(model), false);
    const Box box = mesh.bounds();
    const float height = box.size().y;
    EXPECT_GT(height, 0.0f);
    EXPECT_LT(std::abs(box.min.y), 0.01f * height) << box.min.y;
    EXPECT_GT(signedVolume(mesh), 0.0);
  }
  // kwxport's cube names its faces' textures: top.tga's faces look up (+Y), bottom.tga's down.
  const TriangleMesh cube = importAsset(assimpModel("X/kwxport_test_cubewithvcolors.x"), false);
  EXPECT_GT(signedVolume(cube), 0.0);
  for (const auto& [name, up] : {std::pair<const char*, float>{"top", 1.0f}, {"bottom", -1.0f}}) {
    SCOPED_TRACE(name);
    glm::vec3 facing(0.0f);
    for (size_t t = 0; t < cube.triangles.size(); ++t) {
      if (cube.materials[cube.triangle_materials[t]].name != name) continue;
      const glm::uvec3 tri = cube.triangles[t];
      facing += glm::cross(cube.positions[tri.y] - cube.positions[tri.x], cube.positions[tri.z] - cube.positions[tri.x]);
    }
    ASSERT_GT(glm::length(facing), 0.0f);
    EXPECT_GT(glm::normalize(facing).y * up, 0.999f);
  }
}

}  // namespace
}  // namespace boxcast
