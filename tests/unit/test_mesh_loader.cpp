// Mesh loading: the four formats round-trip, and every kind of bad file is refused with an
// InputError that starts with the file's path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "mesh_checks.h"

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

  // As expectRefused, and the message names the line: "PATH: line N: ...PROBLEM...".
  void expectRefusedAt(const fs::path& path, int line, const std::string& problem) {
    expectRefused(path, ": line " + std::to_string(line) + ": ");
    expectRefused(path, problem);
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
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string stlFacet(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  auto v = [](glm::vec3 p) {
    return "vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) +
           "\n";
  };
  return "facet normal 0 0 0\nouter loop\n" + v(a) + v(b) + v(c) + "endloop\nendfacet\n";
}

// Binary STL: 80-byte header, triangle count, then per triangle normal, 3 vertices, attribute.
std::string binaryStl(const std::vector<std::array<glm::vec3, 3>>& triangles) {
  std::string bytes(80, ' ');
  const auto count = static_cast<uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    const float data[12] = {0,      0,      0,      t[0].x, t[0].y, t[0].z,
                            t[1].x, t[1].y, t[1].z, t[2].x, t[2].y, t[2].z};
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
      EXPECT_GT(glm::dot(loaded.corner_normals[3 * t + k], sphere.corner_normals[3 * t + k]),
                0.99999f);
    }
}

TEST_F(MeshLoaderTest, ReadsObjQuadsAsTriangles) {
  const TriangleMesh cube = loadMesh(
      write("cube.obj",
            "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
            "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n"));
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(cube), 8.0, 1e-5);
}

TEST_F(MeshLoaderTest, ReadsPly) {
  expectUnitTetrahedron(loadMesh(
      write("tet.ply", plyHeader(4, 4) + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")));
}

TEST_F(MeshLoaderTest, ReadsOff) {
  expectUnitTetrahedron(loadMesh(write("tet.off", std::string("OFF\n4 4 0\n") + kTetraVertices +
                                                      "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")));
}

TEST_F(MeshLoaderTest, ReadsAsciiAndBinaryStl) {
  const glm::vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  expectUnitTetrahedron(
      loadMesh(write("tet.stl", "solid tet\n" + stlFacet(o, y, x) + stlFacet(o, x, z) +
                                    stlFacet(x, y, z) + stlFacet(o, z, y) + "endsolid tet\n")));
  expectUnitTetrahedron(
      loadMesh(write("tet_binary.stl", binaryStl({{o, y, x}, {o, x, z}, {x, y, z}, {o, z, y}}))));
}

TEST_F(MeshLoaderTest, KeepsNonManifoldFaces) {
  // Three triangles on one edge: OpenMesh's own importer would split or drop one of them.
  const TriangleMesh fin = loadMesh(write("fin.obj",
                                          "v 0 0 0\nv 0 1 0\nv 1 0 0\nv -1 0 1\nv 0 0 -1\n"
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
  expectRefused(
      write("nan.obj", std::string("v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n") + kTetraFacesOneBased),
      "NaN");
  expectRefused(
      write("inf.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 inf 0\nv 0 0 1\n") + kTetraFacesOneBased),
      "NaN");
  const glm::vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), bad(std::nanf(""), 0, 1);
  expectRefused(write("nan.stl", binaryStl({{o, y, x}, {o, x, bad}, {x, y, bad}, {o, bad, y}})),
                "NaN");
}

TEST_F(MeshLoaderTest, RefusesZeroExtentAndFlatMeshes) {
  expectRefused(write("point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n"), "");
  expectRefused(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"),
                "zero volume");
  expectRefused(write("flat.off", "OFF\n4 2 0\n0 0 5\n1 0 5\n0 1 5\n1 1 5\n3 0 1 2\n3 1 3 2\n"),
                "zero volume");
}

TEST_F(MeshLoaderTest, RefusesIndicesBeyondVertexCount) {
  expectRefused(
      write("oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 9\n"),
      "vertex index");
  expectRefused(write("oob.off", std::string("OFF\n4 4 0\n") + kTetraVertices +
                                     "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 7\n"),
                "vertex index");
  expectRefused(
      write("oob.ply", plyHeader(4, 4) + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 12\n"),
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
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 4\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar "
      "green\n"
      "property uchar blue\nend_header\n" +
      std::string(kTetraVertices) +
      "3 0 2 1 255 0 0\n3 0 1 3 0 255 0\n3 1 2 3 0 0 255\n3 0 3 2 255 255 255\n";
  {
    const TriangleMesh mesh = loadMesh(write("faces.ply", ply));
    expectUnitTetrahedron(mesh);
    ASSERT_EQ(mesh.corner_colors.size(), 12u);
    const glm::vec3 expected[4] = {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1),
                                   glm::vec3(1)};
    for (size_t t = 0; t < 4; ++t) {
      for (size_t c = 0; c < 3; ++c)
        EXPECT_EQ(mesh.corner_colors[3 * t + c], expected[t]) << t << "," << c;
      // What the bake samples anywhere on the face.
      EXPECT_EQ(mesh.albedoAt(static_cast<uint32_t>(t), 0.3f, 0.3f), expected[t]);
    }
  }
}

TEST_F(MeshLoaderTest, PlyWithoutColourIsGrey) {
  const TriangleMesh mesh = loadMesh(write(
      "plain.ply", plyHeader(4, 4) + kTetraVertices + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"));
  EXPECT_TRUE(mesh.corner_colors.empty());
  EXPECT_EQ(mesh.albedoAt(0, 0.3f, 0.3f), glm::vec3(kDefaultAlbedo));
}

// OpenMesh's PLY header reader loops forever once its stream fails (a word it cannot read as a
// number), and reads obj_info's words as header keywords.
TEST_F(MeshLoaderTest, RefusesPlyHeadersOpenMeshWouldLoopOn) {
  const std::string body =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\n";
  const std::string data = std::string(kTetraVertices) + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  expectRefused(write("version.ply", "ply\nformat ascii \x8d.0\n" + body + "end_header\n" + data),
                "header line 2");
  expectRefused(write("late_format.ply",
                      "ply\ncomment first\nformat ascii 1.0\n" + body + "end_header\n" + data),
                "header line 2");
  expectRefused(
      write("obj_info.ply", "ply\nformat ascii 1.0\nobj_info element vertex 99999999999\n" + body +
                                "end_header\n" + data),
      "header line 3");
  expectRefused(write("end_header.ply", "ply\nformat ascii 1.0\n" + body + "end_header 3\n" + data),
                "header line 9");
  // What stays accepted: comments anywhere after the format line, a harmless obj_info.
  expectUnitTetrahedron(
      loadMesh(write("fine.ply", "ply\nformat ascii 1.0\ncomment made by hand\nobj_info by hand\n" +
                                     body + "comment last\nend_header\n" + data)));
}

// OpenMesh reads ASCII PLY data value by value from one stream and never checks a read: a count it
// reads as unsigned ("-9" wraps to billions) or a value it cannot read leaves it looping.
TEST_F(MeshLoaderTest, RefusesPlyDataOpenMeshWouldMisread) {
  const std::string colours =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty float red\nproperty uchar green\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";  // data from line 12
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 1 2 3\n";     // lines 16-18
  const std::string vertices = "0 0 0 0 0\n1 0 0 1 255\n0 1 0 0.5 9\n0 0 1 0 0\n";
  struct Case {
    std::string text;
    int line;
    const char* problem;
  };
  const Case cases[] = {
      {vertices + faces + "-9 0 3 2\n", 19,
       "list 'vertex_indices' has a negative entry count (-9)"},
      {vertices + faces + "3 0 3 9\n", 19, "face vertex index 9 is beyond the vertex count (4)"},
      {vertices + faces + "2 0 3\n3 0 3 2\n", 19, "face with 2 vertices, at least 3 needed"},
      {vertices + faces + "3 0 3 x\n", 19, "value 'x' of 'vertex_indices' is not a whole number"},
      {"0 0 0 0 0\n1 0 0 1 255\n0 1abc 0 0.5 9\n0 0 1 0 0\n" + faces + "3 0 3 2\n", 14,
       "value '1abc' of 'y' is not a number"},
      {"0 0 0 0 0\n1 0 0 1.5 255\n0 1 0 0.5 9\n0 0 1 0 0\n" + faces + "3 0 3 2\n", 13,
       "colour 'red' outside [0, 1]"},
      {"0 0 0 0 0\n1 0 0 1 256\n0 1 0 0.5 9\n0 0 1 0 0\n" + faces + "3 0 3 2\n", 13,
       "colour 'green' outside 0..255"},
      {"0 0 0 0 0\n1 0 0 1 0.5\n0 1 0 0.5 9\n0 0 1 0 0\n" + faces + "3 0 3 2\n", 13,
       "value '0.5' of 'green' is not a whole number"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.problem);
    expectRefusedAt(write("data" + std::to_string(n++) + ".ply", colours + c.text), c.line,
                    c.problem);
  }
  const TriangleMesh mesh = loadMesh(write("good.ply", colours + vertices + faces + "3 0 3 2\n"));
  expectUnitTetrahedron(mesh);
  // A list OpenMesh does not know it skips as one value, misreading all after it.
  expectRefused(
      write("list.ply",
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nproperty list uchar int extra\nelement face 4\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0 1 7\n1 0 0 1 7\n0 1 0 1 7\n0 0 1 1 7\n" +
                faces + "3 0 3 2\n"),
      "list property 'extra' of element 'vertex' is not supported");
}

std::string binaryPly(const std::string& header_tail, int32_t last_face_count) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices" +
      header_tail;
  const float vertices[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  bytes.append(reinterpret_cast<const char*>(vertices), sizeof vertices);
  const int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (int f = 0; f < 4; ++f) {
    bytes.push_back(static_cast<char>(f == 3 ? last_face_count : 3));
    bytes.append(reinterpret_cast<const char*>(faces[f]), sizeof faces[f]);
  }
  return bytes;
}

TEST_F(MeshLoaderTest, ChecksBinaryPlyData) {
  expectUnitTetrahedron(loadMesh(write("binary.ply", binaryPly("\nend_header\n", 3))));
  expectUnitTetrahedron(loadMesh(write("binary_crlf.ply", binaryPly("\r\nend_header\r\n", 3))));
  expectRefused(write("binary_short.ply", binaryPly("\nend_header\n", 200)),
                "the file ends inside a value of 'vertex_indices'");
  // OpenMesh starts the data 12 bytes after the last word it read: a trailing space or a comment
  // before end_header moves it.
  expectRefused(write("binary_space.ply", binaryPly(" \nend_header\n", 3)),
                "OpenMesh would read the binary data from the wrong place");
  expectRefused(write("binary_comment.ply", binaryPly("\ncomment last\nend_header\n", 3)),
                "from the wrong place");
}

// ---- OBJ face references (checked before OpenMesh, which asserts on some of them)
// ----------------

TEST_F(MeshLoaderTest, RefusesBadObjFaceReferencesNamingTheLine) {
  const std::string vertices =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n";  // lines 1-6
  struct Case {
    const char* face;
    const char* problem;
  };
  const Case cases[] = {
      {"f /11/1 2//2 -1", "face corner '/11/1': no vertex index"},  // the CI fuzz finding
      {"f //1 2 3", "no vertex index"},
      {"f 0 1 2", "vertex index 0 (OBJ counts from 1)"},
      {"f 1 2 5", "vertex index 5 is beyond the vertex count (4 so far)"},
      {"f -5 1 2", "vertex index -5 is beyond the vertex count (4 so far)"},
      {"f x 1 2", "vertex index 'x' is not a whole number"},
      {"f 1.5 2 3", "vertex index '1.5' is not a whole number"},
      {"f 1 2 3abc", "vertex index '3abc' is not a whole number"},
      {"f - 2 3", "vertex index '-' is not a whole number"},
      {"f 99999999999999999999 2 3", "is not a whole number"},
      {"f 1/2 2/1 3/1",
       "texture coordinate index 2 is beyond the texture coordinate count (1 so far)"},
      {"f 1/-2 2/1 3/1", "texture coordinate index -2 is beyond"},
      {"f 1/x 2 3", "texture coordinate index 'x' is not a whole number"},
      {"f 1//2 2//1 3//1", "normal index 2 is beyond the normal count (1 so far)"},
      {"f 1/1/ 2 3", "empty normal index"},
      {"f 1/1/1/1 2 3", "more than three '/'-separated indices"},
      {"f 1 2", "face with 2 corner(s), at least 3 needed"},
      {"f", "face with 0 corner(s)"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.face);
    expectRefusedAt(write("face" + std::to_string(n++) + ".obj", vertices + c.face + "\nf 1 2 3\n"),
                    7, c.problem);
  }
  // Indices count what is defined so far: a face before its vertices refers to nothing yet.
  expectRefusedAt(write("early.obj", "f 1 2 3\n" + vertices), 1,
                  "vertex index 1 is beyond the vertex count (0 so far)");
  // Lines OpenMesh skips (comments, blank) still count for the line number.
  expectRefusedAt(write("counted.obj", "# cube\n\n" + vertices + "f 1 2 9\n"), 9,
                  "beyond the vertex count");
}

TEST_F(MeshLoaderTest, RefusesObjVertexLinesOpenMeshWouldSkipOrMisread) {
  expectRefusedAt(
      write("nan.obj", std::string("v 0 0 0\nv 1 0 nan\nv 0 1 0\nv 0 0 1\n") + kTetraFacesOneBased),
      2, "NaN");
  expectRefusedAt(write("big.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1e400 0\nv 0 0 1\n") +
                                       kTetraFacesOneBased),
                  3, "not three finite numbers");
  expectRefusedAt(
      write("two.obj", std::string("v 0 0 0\nv 1 0\nv 0 1 0\nv 0 0 1\n") + kTetraFacesOneBased), 2,
      "not three finite numbers");
  expectRefusedAt(write("colour.obj", std::string("v 0 0 0 0 0 1.5\nv 1 0 0\nv 0 1 0\nv 0 0 1\n") +
                                          kTetraFacesOneBased),
                  1, "vertex colour outside [0, 1]");
  expectRefusedAt(write("vc.obj", std::string("v 0 0 0\nvc 2 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n") +
                                      kTetraFacesOneBased),
                  2, "vertex colour outside [0, 1]");
  expectRefusedAt(write("vt.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt x y\n") +
                                      kTetraFacesOneBased),
                  5, "texture coordinate is not two numbers");
}

TEST_F(MeshLoaderTest, LoadsObjWithRelativeIndicesAndAllCornerForms) {
  // The tetrahedron of kTetraFacesOneBased, written with every corner form and with negative
  // indices counting back from the latest vertex, texture coordinate and normal at each face.
  const TriangleMesh mesh =
      loadMesh(write("forms.obj",
                     "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\n"
                     "f -3/-2 -1/-1 -2/-2\n"  // 1 3 2
                     "v 0 0 1\nvn 1 0 0\n"
                     "f 1//1 2//2 4//-1\n"          // 1 2 4
                     "f\t2/1/1  3/2/2 4/2/-1 \r\n"  // 2 3 4 (tabs, double spaces, CRLF)
                     "f -4/1 -1/2 -2\n"));          // 1 4 3
  expectUnitTetrahedron(mesh);
}

// ---- OFF lines (checked before OpenMesh, whose reader hangs or misreads on some of them)
// ----------

TEST_F(MeshLoaderTest, RefusesBadOffLinesNamingTheLine) {
  const std::string head = std::string("OFF\n4 4 0\n") + kTetraVertices;  // vertices on lines 3-6
  const std::string good_faces = "3 0 2 1\n3 0 1 3\n3 1 2 3\n";           // lines 7-9
  struct Case {
    const char* face;  // line 10
    const char* problem;
  };
  const Case cases[] = {
      {"3 0 3 1.4444444444444444444444444444", "face vertex index '1.4444"},  // the known OFF hang
      {"3 0 3 -2", "face vertex index '-2' is not a whole number"},
      {"3 0 3 7", "face vertex index 7 is beyond the vertex count (4)"},
      {"3 0 3 99999999999999999", "is not a whole number"},
      {"99999999999999999 0 3 2", "face vertex count '99999999999999999' is not a whole number"},
      {"4 0 3 2", "face lists fewer than its 4 vertex indices"},
      {"2 0 3", "face with 2 vertices, at least 3 needed"},
      {"0", "face with 0 vertices"},
      {"3 0 3 2 255 0 0",
       "face lists more than its 3 vertex indices (face colours need a COFF header)"},
      {"# a comment", "comments are not supported inside OFF data"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.face);
    expectRefusedAt(write("face" + std::to_string(n++) + ".off", head + good_faces + c.face + "\n"),
                    10, c.problem);
  }
  const std::string faces = good_faces + "3 0 3 2\n";
  expectRefusedAt(write("nan.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n" + faces), 5,
                  "not three finite numbers");
  expectRefusedAt(write("huge.off", "OFF\n4 4 0\n0 0 0\n1e400 0 0\n0 1 0\n0 0 1\n" + faces), 4,
                  "not three finite numbers");
  expectRefusedAt(write("glued.off", "OFF\n4 4 0\n0 0 0\n1 0x 0\n0 1 0\n0 0 1\n" + faces), 4,
                  "not three finite numbers");
  expectRefusedAt(write("counts.off", std::string("OFF\n4 4\n") + kTetraVertices + faces), 2,
                  "expected the vertex, face and edge counts");
  expectRefusedAt(write("negative.off", std::string("OFF\n-4 4 0\n") + kTetraVertices + faces), 2,
                  "expected the vertex, face and edge counts");
  expectRefused(write("sameline.off", std::string("OFF 4 4 0\n") + kTetraVertices + faces),
                "only the OFF keyword");
  expectRefused(write("4off.off", std::string("4OFF\n4 4 0\n") + kTetraVertices + faces),
                "only 3-D vertices");
  // A count the file cannot hold is refused before OpenMesh loops over it.
  expectRefused(
      write("count.off", std::string("OFF\n4 4000000000 0\n") + kTetraVertices + faces),
      "header claims 4 vertices and 4000000000 faces, the file holds only 8 element lines");
  // Float vertex colours are cast to bytes by OpenMesh: outside [0, 1] that is undefined behaviour.
  expectRefusedAt(
      write("colour.off", "COFF\n4 4 0\n0 0 0 0.5 0.5 0.5\n1 0 0 2.0 0 0\n0 1 0\n0 0 1\n" + faces),
      4, "vertex colour outside [0, 1]");
  expectRefusedAt(
      write("bytes.off", "COFF\n4 4 0\n0 0 0 255 0 0\n1 0 0 256 0 0\n0 1 0\n0 0 1\n" + faces), 4,
      "vertex colour outside 0..255");
}

std::string binaryOff(uint32_t faces_claimed, std::vector<std::array<uint32_t, 3>> faces) {
  std::string bytes = "OFF BINARY\n";
  const auto u32 = [&](uint32_t v) { bytes.append(reinterpret_cast<const char*>(&v), 4); };
  u32(4), u32(faces_claimed), u32(0);
  const float vertices[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  bytes.append(reinterpret_cast<const char*>(vertices), sizeof vertices);
  for (const auto& f : faces) u32(3), u32(f[0]), u32(f[1]), u32(f[2]);
  return bytes;
}

TEST_F(MeshLoaderTest, ReadsOffVariantsAndChecksBinaryOff) {
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  expectUnitTetrahedron(loadMesh(write("crlf.off",
                                       "OFF\r\n4 4 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n"
                                       "3 0 2 1\r\n3 0 1 3\r\n3 1 2 3\r\n3 0 3 2\r\n")));
  expectUnitTetrahedron(loadMesh(
      write("blank.off", std::string("OFF\n\n4 4 0\n\n") + kTetraVertices + "\n" + faces)));
  expectUnitTetrahedron(
      loadMesh(write("coff.off",
                     "COFF\n4 4 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0.5 0.5 0.5 1\n"
                     "0 0 1\n3 0 2 1 255 0 0\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")));
  const std::vector<std::array<uint32_t, 3>> tetra = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  expectUnitTetrahedron(loadMesh(write("binary.off", binaryOff(4, tetra))));
  expectRefused(write("binary_count.off", binaryOff(4000000000u, tetra)),
                "more than the file can hold");
  expectRefused(
      write("binary_index.off", binaryOff(4, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 9}})),
      "vertex index 9 is beyond the vertex count");
}

}  // namespace
}  // namespace boxcast
