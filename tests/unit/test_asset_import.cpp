// The assimp path of the loader on Debian's assimp-testmodels (read where the package installs them,
// never committed): one test per format, the node hierarchy's transforms against assimp's own
// pre-transform, each format's units and up axis, materials, textures and vertex colours; and the
// colour model itself (sRGB, wrapping) against numbers worked by hand.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "baker/asset_formats.h"
#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/triangle_mesh.h"
#include "tests/test_models.h"

namespace boxcast {
namespace {

namespace fs = std::filesystem;

TriangleMesh load(const std::string& relative) {
  const fs::path path = test::assimpModel(relative);
  return loadMesh(path);
}

glm::vec3 extent(const TriangleMesh& mesh) { return mesh.bounds().size(); }

// The texture's mean colour over a grid of samples, linear.
glm::vec3 meanAlbedo(const TriangleMesh& mesh) {
  glm::vec3 sum(0.0f);
  size_t n = 0;
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    sum += mesh.albedoAt(t, 1.0f / 3.0f, 1.0f / 3.0f);
    ++n;
  }
  return n ? sum / float(n) : sum;
}

TEST(ColourModel, SrgbRoundTripsAndMatchesTheStandardsKnots) {
  EXPECT_NEAR(srgbToLinear(0.5f), 0.2140f, 1e-4f);  // IEC 61966-2-1
  EXPECT_NEAR(srgbToLinear(0.04045f), 0.04045f / 12.92f, 1e-7f);
  EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
  for (float x = 0.0f; x <= 1.0f; x += 1.0f / 64.0f) EXPECT_NEAR(linearToSrgb(srgbToLinear(x)), x, 2e-6f);
}

TEST(ColourModel, TextureWrapsAsVulkanSamplersDo) {
  // A 4x1 texture of codes 0, 85, 170, 255 in red, sampled at texel centres outside [0, 1].
  AlbedoImage image;
  image.width = 4;
  image.height = 1;
  image.rgba8 = {0, 0, 0, 255, 85, 0, 0, 255, 170, 0, 0, 255, 255, 0, 0, 255};
  auto red = [&](float u, TextureWrap wrap) { return image.sampleLinear({u, 0.5f}, wrap, TextureWrap::repeat).r; };
  const float texel = 0.25f;
  // Texel 5 (centre u = 1.375): repeat reads texel 1, clamp texel 3, mirrored repeat texel 2.
  EXPECT_NEAR(red(5.5f * texel, TextureWrap::repeat), srgbToLinear(85 / 255.0f), 1e-6f);
  EXPECT_NEAR(red(5.5f * texel, TextureWrap::clamp_to_edge), 1.0f, 1e-6f);
  EXPECT_NEAR(red(5.5f * texel, TextureWrap::mirrored_repeat), srgbToLinear(170 / 255.0f), 1e-6f);
  // Texel -1: repeat reads texel 3, clamp texel 0, mirrored repeat texel 0.
  EXPECT_NEAR(red(-0.5f * texel, TextureWrap::repeat), 1.0f, 1e-6f);
  EXPECT_NEAR(red(-0.5f * texel, TextureWrap::clamp_to_edge), 0.0f, 1e-6f);
  EXPECT_NEAR(red(-0.5f * texel, TextureWrap::mirrored_repeat), 0.0f, 1e-6f);
  // Halfway between texels 1 and 2, in linear light (not the codes' mean).
  EXPECT_NEAR(red(2.0f * texel, TextureWrap::repeat), 0.5f * (srgbToLinear(85 / 255.0f) + srgbToLinear(170 / 255.0f)),
              1e-6f);
}

TEST(ColourModel, AlbedoMultipliesBaseColourTextureAndVertexColourInLinearLight) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  auto white = std::make_shared<AlbedoImage>();
  white->width = white->height = 1;
  white->rgba8 = {128, 255, 255, 255};
  SurfaceMaterial material;
  material.base_color = {0.5f, 1.0f, 0.25f};
  material.texture = white;
  mesh.materials.push_back(material);
  mesh.corner_uvs.assign(3, glm::vec2(0.5f));
  mesh.corner_colors.assign(3, glm::vec3(linearToSrgb(0.5f), 1.0f, 1.0f));
  const glm::vec3 a = mesh.albedoAt(0, 0.2f, 0.3f);
  EXPECT_NEAR(a.r, linearToSrgb(0.5f * srgbToLinear(128 / 255.0f) * 0.5f), 1e-5f);
  EXPECT_NEAR(a.g, 1.0f, 1e-6f);
  EXPECT_NEAR(a.b, linearToSrgb(0.25f), 1e-5f);
  // Without any colour, the baker's grey.
  TriangleMesh plain;
  plain.positions = mesh.positions;
  plain.triangles = mesh.triangles;
  EXPECT_EQ(plain.albedoAt(0, 0.2f, 0.3f), glm::vec3(kDefaultAlbedo));
}

TEST(AssetFormats, EveryFormatHasAReaderAndTheListNamesIt) {
  const std::string list = assetFormatList();
  for (const AssetFormat& f : assetFormats()) EXPECT_NE(list.find(f.extension), std::string::npos) << f.extension;
  EXPECT_NE(assetFormatOf("A.GLB"), nullptr);
  EXPECT_EQ(assetFormatOf("a.blend"), nullptr);
}

// One asset of each assimp format loads as a closed-enough triangle mesh with its colour.
struct FormatCase {
  const char* path;
  size_t min_triangles;
  bool textured;
};

class EachFormat : public ::testing::TestWithParam<FormatCase> {};

TEST_P(EachFormat, LoadsTrianglesAndColour) {
  const FormatCase& c = GetParam();
  const TriangleMesh mesh = load(c.path);
  EXPECT_GE(mesh.triangles.size(), c.min_triangles);
  EXPECT_EQ(mesh.corner_normals.size(), 3 * mesh.triangles.size());
  EXPECT_TRUE(mesh.hasColour());
  const bool textured = std::any_of(mesh.materials.begin(), mesh.materials.end(),
                                    [](const SurfaceMaterial& m) { return m.texture != nullptr; });
  EXPECT_EQ(textured, c.textured);
  if (c.textured) {
    EXPECT_EQ(mesh.corner_uvs.size(), 3 * mesh.triangles.size());
  }
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, EachFormat,
    ::testing::Values(FormatCase{"glTF2/BoxTextured-glTF/BoxTextured.gltf", 12, true},
                      FormatCase{"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 12, true},
                      FormatCase{"glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 12, true},
                      FormatCase{"Collada/duck.dae", 4000, true}, FormatCase{"Collada/duck.zae", 4000, true},
                      FormatCase{"FBX/box.fbx", 12, false}, FormatCase{"3DS/cube_with_diffuse_texture.3DS", 12, true},
                      FormatCase{"X/test_cube_text.x", 12, false}, FormatCase{"3MF/box.3mf", 12, false}),
    [](const ::testing::TestParamInfo<FormatCase>& param) {
      std::string name = fs::path(param.param.path).filename().string();
      std::replace_if(name.begin(), name.end(), [](char ch) { return !std::isalnum((unsigned char)ch); }, '_');
      return name + "_" + std::to_string(param.index);
    });

// The node hierarchy's transforms, against assimp's own flattening of the same file.
TEST(AssetImport, NodeTransformsPlaceEveryMeshAsAssimpsPreTransformDoes) {
  const fs::path path = test::assimpModel("glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
  const TriangleMesh mesh = loadMesh(path);
  Assimp::Importer importer;
  const aiScene* flat = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices);
  ASSERT_NE(flat, nullptr);
  Box expected{glm::vec3(1e30f), glm::vec3(-1e30f)};
  size_t triangles = 0;
  for (unsigned m = 0; m < flat->mNumMeshes; ++m) {
    const aiMesh& part = *flat->mMeshes[m];
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const glm::vec3 p(part.mVertices[v].x, part.mVertices[v].y, part.mVertices[v].z);
      expected.min = glm::min(expected.min, p);
      expected.max = glm::max(expected.max, p);
    }
    // Triangles whose corners share a position have no area: the weld drops them (core/weld.h).
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const aiVector3D a = part.mVertices[face.mIndices[0]], b = part.mVertices[face.mIndices[1]],
                       c = part.mVertices[face.mIndices[2]];
      triangles += !(a == b || b == c || a == c);
    }
  }
  EXPECT_EQ(mesh.triangles.size(), triangles);
  const Box got = mesh.bounds();
  const float tolerance = 1e-4f * glm::length(expected.size());
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.min[a], expected.min[a], tolerance) << a;
    EXPECT_NEAR(got.max[a], expected.max[a], tolerance) << a;
  }
  // The engine's parts sit in many nodes: a walk that dropped the transforms would stack them.
  EXPECT_GT(mesh.materials.size(), 1u);
}

TEST(AssetImport, ColladaUnitsAndUpAxisBecomeMetresWithYUp) {
  // duck.dae: centimetres, Y up; the duck is about 1.6 m long in its file's 160 units.
  const glm::vec3 duck = extent(load("Collada/duck.dae"));
  EXPECT_GT(std::max({duck.x, duck.y, duck.z}), 1.0f);
  EXPECT_LT(std::max({duck.x, duck.y, duck.z}), 2.5f);
  // kwxport_test_vcolors.dae: inches, Z up.
  const TriangleMesh cube = load("Collada/kwxport_test_vcolors.dae");
  const glm::vec3 e = extent(cube);
  EXPECT_LT(std::max({e.x, e.y, e.z}), 10.0f);
}

TEST(AssetImport, FbxUnitsFromItsGlobalSettingsBecomeMetres) {
  // assimp reads FBX in the file's units and keeps UnitScaleFactor (centimetres per unit) as
  // metadata: global_settings.fbx says 500 (5 m a unit) over a cube 11.413 units wide, box.fbx 100
  // (metres) over one 0.5106 wide.
  const glm::vec3 big = extent(load("FBX/global_settings.fbx"));
  EXPECT_NEAR(big.x, 5.0f * 11.4131f, 0.01f);
  EXPECT_NEAR(big.y, 5.0f * 11.4131f, 0.01f);
  const glm::vec3 box = extent(load("FBX/box.fbx"));
  EXPECT_NEAR(box.x, 0.510557f, 1e-4f);
}

TEST(AssetImport, VertexColoursAreKept) {
  const TriangleMesh mesh = load("Collada/kwxport_test_vcolors.dae");
  ASSERT_EQ(mesh.corner_colors.size(), 3 * mesh.triangles.size());
  // Its corners are not all one colour.
  const auto [lo, hi] = std::minmax_element(mesh.corner_colors.begin(), mesh.corner_colors.end(),
                                            [](glm::vec3 a, glm::vec3 b) { return a.r + a.g + a.b < b.r + b.g + b.b; });
  EXPECT_GT((hi->r + hi->g + hi->b) - (lo->r + lo->g + lo->b), 0.3f);
}

TEST(AssetImport, GltfTextureIsTheSameWhetherEmbeddedOrBinaryAndKeepsItsSampler) {
  const TriangleMesh beside = load("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  const TriangleMesh binary = load("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  const TriangleMesh embedded = load("glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf");
  const glm::vec3 b = meanAlbedo(binary), c = meanAlbedo(embedded);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], c[k], 1e-6f);
  for (const TriangleMesh* mesh : {&beside, &binary, &embedded}) {
    ASSERT_EQ(mesh->materials.size(), 1u);
    ASSERT_TRUE(mesh->materials[0].texture);
    EXPECT_EQ(mesh->materials[0].texture->width, 211);
  }
  // The same PNG, but the .gltf's sampler mirrors along s (33648) and clamps along t (33071), the
  // .glb's repeats (10497): the texture lands differently where the uvs leave [0, 1].
  EXPECT_EQ(beside.materials[0].wrap_u, TextureWrap::mirrored_repeat);
  EXPECT_EQ(beside.materials[0].wrap_v, TextureWrap::clamp_to_edge);
  EXPECT_EQ(binary.materials[0].wrap_u, TextureWrap::repeat);
  EXPECT_EQ(binary.materials[0].wrap_v, TextureWrap::repeat);
  EXPECT_GT(glm::length(meanAlbedo(beside) - b), 0.01f);
  // glTF's base colour factor defaults to white: the texture alone.
  EXPECT_EQ(binary.materials[0].base_color, glm::vec3(1.0f));
}

TEST(AssetImport, DependenciesNameTheBufferAndTheTexture) {
  const std::vector<fs::path> files = meshDependencies(test::assimpModel("glTF2/BoxTextured-glTF/BoxTextured.gltf"));
  auto has = [&](const std::string& name) {
    return std::any_of(files.begin(), files.end(), [&](const fs::path& f) { return f.filename() == name; });
  };
  EXPECT_TRUE(has("BoxTextured0.bin"));
  EXPECT_TRUE(has("CesiumLogoFlat.png"));
  EXPECT_TRUE(meshDependencies(test::assimpModel("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb")).empty());
}

}  // namespace
}  // namespace boxcast
