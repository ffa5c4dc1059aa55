// Mesh loading: the four formats round-trip, and every kind of bad file is refused with an
// InputError that starts with the file's path.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "mesh_checks.h"

#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

class MeshLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("boxcast_mesh_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = root_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  void expectRefused(const fs::path& path, const std::string& problem) {
    try {
      loadMesh(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(problem), std::string::npos) << message;
    }
  }

  fs::path root_;
};

using test::signedVolume;

void expectUnitTetrahedron(const TriangleMesh& mesh) {
  EXPECT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(mesh.corner_normals.size(), 12u);
  EXPECT_NEAR(signedVolume(mesh), 1.0 / 6.0, 1e-6);
  EXPECT_EQ(mesh.bounds().min, glm::vec3(0.0f));
  EXPECT_EQ(mesh.bounds().max, glm::vec3(1.0f));
}

constexpr const char* kTetraFacesOneBased = "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
constexpr const char* kTetraVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

std::string plyHeader(int vertices, int faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string stlFacet(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  auto v = [](glm::vec3 p) {
    return "vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  };
  return "facet normal 0 0 0\nouter loop\n" + v(a) + v(b) + v(c) + "endloop\nendfacet\n";
}

// Binary STL: 80-byte header, triangle count, then per triangle normal, 3 vertices, attribute.
std::string binaryStl(const std::vector<std::array<glm::vec3, 3>>& triangles) {
  std::string bytes(80, ' ');
  const auto count = static_cast<uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    const float data[12] = {0, 0, 0, t[0].x, t[0].y, t[0].z, t[1].x, t[1].y, t[1].z, t[2].x, t[2].y, t[2].z};
    bytes.append(reinterpret_cast<const char*>(data), sizeof data);
    bytes.append(2, '\0');
  }
  return bytes;
}

TEST_F(MeshLoaderTest, ObjRoundTripThroughWriteObj) {
  const TriangleMesh sphere = makeSphere(2.0f, 24);
  writeObj(sphere, root_ / "sphere.obj");
  const TriangleMesh loaded = loadMesh(root_ / "sphere.obj");
  ASSERT_EQ(loaded.triangles.size(), sphere.triangles.size());
  EXPECT_EQ(loaded.positions.size(), sphere.positions.size());
  // The loader may renumber vertices; each triangle's corners must be the same points, in order.
  for (size_t t = 0; t < sphere.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(loaded.positions[loaded.triangles[t][k]], sphere.positions[sphere.triangles[t][k]]);
      EXPECT_GT(glm::dot(loaded.corner_normals[3 * t + k], sphere.corner_normals[3 * t + k]), 0.99999f);
    }
}

TEST_F(MeshLoaderTest, ReadsObjQuadsAsTriangles) {
  const TriangleMesh cube = loadMesh(write("cube.obj",
                                           "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                                           "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n"));
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(cube), 8.0, 1e-5);
}

TEST_F(MeshLoaderTest, ReadsPly) {
  expectUnitTetrahedron(loadMesh(write("tet.ply", plyHeader(4, 4) + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")));
}

TEST_F(MeshLoaderTest, ReadsOff) {
  expectUnitTetrahedron(loadMesh(write("tet.off", std::string("OFF\n4 4 0\n") + kTetraVertices +
                                                      "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")));
}

TEST_F(MeshLoaderTest, ReadsAsciiAndBinaryStl) {
  const glm::vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  expectUnitTetrahedron(loadMesh(write(
      "tet.stl", "solid tet\n" + stlFacet(o, y, x) + stlFacet(o, x, z) + stlFacet(x, y, z) + stlFacet(o, z, y) + "endsolid tet\n")));
  expectUnitTetrahedron(loadMesh(write("tet_binary.stl", binaryStl({{o, y, x}, {o, x, z}, {x, y, z}, {o, z, y}}))));
}

TEST_F(MeshLoaderTest, KeepsNonManifoldFaces) {
  // Three triangles on one edge: OpenMesh's own importer would split or drop one of them.
  const TriangleMesh fin = loadMesh(write("fin.obj", "v 0 0 0\nv 0 1 0\nv 1 0 0\nv -1 0 1\nv 0 0 -1\n"
                                                     "f 1 2 3\nf 1 2 4\nf 2 1 5\n"));
  EXPECT_EQ(fin.triangles.size(), 3u);
}

TEST_F(MeshLoaderTest, RefusesMissingEmptyAndUnknownFiles) {
  expectRefused(root_ / "missing.obj", "no such file");
  expectRefused(write("empty.obj", ""), "empty");
  expectRefused(write("mesh.xyz", "1 2 3\n"), "unknown mesh format");
}

TEST_F(MeshLoaderTest, RefusesGarbage) {
  const std::string noise("\x01\xff\x7f garbage \x02\x03 not a mesh\n");
  expectRefused(write("garbage.obj", noise), "no triangles");
  expectRefused(write("garbage.ply", noise), "cannot parse");
  expectRefused(write("garbage.off", noise), "");
  expectRefused(write("garbage.stl", noise), "");
}

TEST_F(MeshLoaderTest, RefusesFilesWithoutTriangles) {
  expectRefused(write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no triangles");
  expectRefused(write("points.ply", plyHeader(3, 0) + "0 0 0\n1 0 0\n0 1 0\n"), "no triangles");
  expectRefused(write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"), "no triangles");
}

TEST_F(MeshLoaderTest, RefusesNonFiniteCoordinates) {
  expectRefused(write("nan.obj", std::string("v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n") + kTetraFacesOneBased), "NaN");
  expectRefused(write("inf.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 inf 0\nv 0 0 1\n") + kTetraFacesOneBased), "NaN");
  const glm::vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), bad(std::nanf(""), 0, 1);
  expectRefused(write("nan.stl", binaryStl({{o, y, x}, {o, x, bad}, {x, y, bad}, {o, bad, y}})), "NaN");
}

TEST_F(MeshLoaderTest, RefusesZeroExtentAndFlatMeshes) {
  expectRefused(write("point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n"), "");
  expectRefused(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"), "zero volume");
  expectRefused(write("flat.off", "OFF\n4 2 0\n0 0 5\n1 0 5\n0 1 5\n1 1 5\n3 0 1 2\n3 1 3 2\n"), "zero volume");
}

TEST_F(MeshLoaderTest, RefusesIndicesBeyondVertexCount) {
  expectRefused(write("oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 9\n"), "vertex index");
  expectRefused(write("oob.off", std::string("OFF\n4 4 0\n") + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 7\n"),
                "vertex index");
  expectRefused(write("oob.ply", plyHeader(4, 4) + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 12\n"),
                "vertex index");
}

TEST_F(MeshLoaderTest, RefusesFilesShorterThanTheirHeader) {
  expectRefused(write("short.ply", plyHeader(9, 4) + kTetraVertices + "3 0 2 1\n"), "");
  expectRefused(write("short.off", std::string("OFF\n8 4 0\n") + kTetraVertices + "3 0 2 1\n"), "");
  std::string stl = binaryStl({{glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}});
  const uint32_t claimed = 50;
  std::memcpy(stl.data() + 80, &claimed, 4);
  expectRefused(write("short.stl", stl), "");
}

TEST_F(MeshLoaderTest, ReadsPerFaceColoursOfPly) {
  // Face colour properties after the index list; every corner of a face gets that face's colour.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nend_header\n" + std::string(kTetraVertices) +
      "3 0 2 1 255 0 0\n3 0 1 3 0 255 0\n3 1 2 3 0 0 255\n3 0 3 2 255 255 255\n";
  {
    const TriangleMesh mesh = loadMesh(write("faces.ply", ply));
    expectUnitTetrahedron(mesh);
    ASSERT_EQ(mesh.corner_colors.size(), 12u);
    const glm::vec3 expected[4] = {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1)};
    for (size_t t = 0; t < 4; ++t) {
      for (size_t c = 0; c < 3; ++c) EXPECT_EQ(mesh.corner_colors[3 * t + c], expected[t]) << t << "," << c;
      // What the bake samples anywhere on the face.
      EXPECT_EQ(mesh.albedoAt(static_cast<uint32_t>(t), 0.3f, 0.3f), expected[t]);
    }
  }
}

TEST_F(MeshLoaderTest, PlyWithoutColourIsGrey) {
  const TriangleMesh mesh = loadMesh(write("plain.ply", plyHeader(4, 4) + kTetraVertices +
                                                         "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"));
  EXPECT_TRUE(mesh.corner_colors.empty());
  EXPECT_EQ(mesh.albedoAt(0, 0.3f, 0.3f), glm::vec3(kDefaultAlbedo));
}

}  // namespace
}  // namespace boxcast
