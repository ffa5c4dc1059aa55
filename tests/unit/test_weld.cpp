// weldCoincidentPositions (core/weld.h): a mesh written the way exporters write UV spheres (one pole
// vertex per segment, the seam column twice) is closed once welded, with its per-corner data as it was.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/weld.h"

namespace boxcast {
namespace {

enum class Poles {
  kOnePerTriangle,  // a fan at each pole, every triangle with its own copy of the pole vertex
  kRingOfQuads,     // the pole row is a ring of coincident vertices, and quads reach it: each pole
                    // quad's second triangle has two corners on the pole (zero area)
};

// A UV sphere as an exporter writes it: (rows + 1) x (segments + 1) vertices, the seam column at
// phi = 2 pi computed again (a few ulps from phi = 0), every triangle with a distinct corner colour
// and uv, and a material index per triangle.
TriangleMesh exportedSphere(int segments, int rows, Poles poles) {
  constexpr float kPi = std::numbers::pi_v<float>;
  TriangleMesh mesh;
  const auto vertex = [&](int row, int s) { return static_cast<uint32_t>(row * (segments + 1) + s); };
  for (int row = 0; row <= rows; ++row)
    for (int s = 0; s <= segments; ++s) {
      const float theta = kPi * static_cast<float>(row) / static_cast<float>(rows);
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      // sin(pi) in float is not 0: the south pole's copies are exactly (0, 0, -1) as exporters
      // write a pole, not a ring of radius 1e-7 (which welding would close all the same).
      const float r = row == 0 || row == rows ? 0.0f : std::sin(theta);
      mesh.positions.emplace_back(r * std::cos(phi), r * std::sin(phi), std::cos(theta));
    }
  const auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    const uint32_t t = static_cast<uint32_t>(mesh.triangles.size());
    mesh.triangles.emplace_back(a, b, c);
    for (int k = 0; k < 3; ++k) {
      mesh.corner_normals.push_back(glm::normalize(mesh.positions[glm::uvec3(a, b, c)[k]] + glm::vec3(0, 0, 1e-3f)));
      mesh.corner_colors.emplace_back(float(t) / 1e5f, float(k) / 3.0f, 0.5f);
      mesh.corner_uvs.emplace_back(float(t), float(k));
    }
    mesh.triangle_materials.push_back(t % 3);
  };
  for (int row = 0; row < rows; ++row)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = vertex(row, s), b = vertex(row + 1, s), c = vertex(row + 1, s + 1), d = vertex(row, s + 1);
      if (poles == Poles::kOnePerTriangle && row == 0) add(a, b, c);
      else if (poles == Poles::kOnePerTriangle && row == rows - 1) add(a, b, d);
      else {
        add(a, b, c);
        add(a, c, d);
      }
    }
  return mesh;
}

TEST(Weld, DuplicatedPoleVerticesAndSeamCloseTheMesh) {
  constexpr int kSegments = 24, kRows = 12;
  TriangleMesh mesh = exportedSphere(kSegments, kRows, Poles::kOnePerTriangle);
  const TriangleMesh before = mesh;
  ASSERT_GT(boundaryEdgeCount(mesh), 0u);  // both poles' fans and the seam are open
  const WeldResult weld = weldCoincidentPositions(mesh);
  EXPECT_EQ(boundaryEdgeCount(mesh), 0u);
  // A closed UV sphere has segments x (rows - 1) + 2 vertices.
  EXPECT_EQ(mesh.positions.size(), size_t(kSegments * (kRows - 1) + 2));
  EXPECT_EQ(weld.positions_merged, before.positions.size() - mesh.positions.size());
  EXPECT_EQ(weld.triangles_dropped, 0u);
  // Triangles keep their order and their corners' positions; per-corner data is untouched.
  ASSERT_EQ(mesh.triangles.size(), before.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 d = mesh.positions[mesh.triangles[t][k]] - before.positions[before.triangles[t][k]];
      EXPECT_LE(glm::length(d), 1e-6f) << "triangle " << t << " corner " << k;
    }
  EXPECT_EQ(mesh.corner_normals, before.corner_normals);
  EXPECT_EQ(mesh.corner_colors, before.corner_colors);
  EXPECT_EQ(mesh.corner_uvs, before.corner_uvs);
  EXPECT_EQ(mesh.triangle_materials, before.triangle_materials);
}

TEST(Weld, ZeroAreaPoleTrianglesAreDroppedWithTheirCornersInStep) {
  constexpr int kSegments = 16, kRows = 8;
  TriangleMesh mesh = exportedSphere(kSegments, kRows, Poles::kRingOfQuads);
  const TriangleMesh before = mesh;
  ASSERT_GT(boundaryEdgeCount(mesh), 0u);
  const WeldResult weld = weldCoincidentPositions(mesh);
  EXPECT_EQ(boundaryEdgeCount(mesh), 0u);
  // One triangle of each quad touching a pole has two corners there.
  EXPECT_EQ(weld.triangles_dropped, size_t(2 * kSegments));
  ASSERT_EQ(mesh.triangles.size(), before.triangles.size() - weld.triangles_dropped);
  ASSERT_EQ(mesh.corner_normals.size(), 3 * mesh.triangles.size());
  ASSERT_EQ(mesh.corner_colors.size(), 3 * mesh.triangles.size());
  ASSERT_EQ(mesh.corner_uvs.size(), 3 * mesh.triangles.size());
  ASSERT_EQ(mesh.triangle_materials.size(), mesh.triangles.size());
  // Each kept triangle carries the data it was written with: its uv says which triangle it was.
  size_t previous = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const size_t was = static_cast<size_t>(mesh.corner_uvs[3 * t].x);
    EXPECT_TRUE(t == 0 || was > previous) << "triangles keep their order";
    previous = was;
    EXPECT_EQ(mesh.triangle_materials[t], before.triangle_materials[was]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(mesh.corner_uvs[3 * t + k], before.corner_uvs[3 * was + k]);
      EXPECT_EQ(mesh.corner_colors[3 * t + k], before.corner_colors[3 * was + k]);
      EXPECT_EQ(mesh.corner_normals[3 * t + k], before.corner_normals[3 * was + k]);
      const glm::vec3 d = mesh.positions[mesh.triangles[t][k]] - before.positions[before.triangles[was][k]];
      EXPECT_LE(glm::length(d), 1e-6f);
    }
  }
}

TEST(Weld, OnlyPositionsWithinTheToleranceMerge) {
  // Four triangles of a unit-diagonal-scale square; copies of one corner at 0.5 and at 2 tolerances
  // away (of the box's diagonal, sqrt 2): the first welds, the second stays apart.
  TriangleMesh mesh;
  const float tolerance = kWeldTolerance * std::sqrt(2.0f);
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1 + 0.5f * tolerance, 1, 0}, {1, 1 + 2 * tolerance, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 4, 3}, {0, 1, 5}};
  const WeldResult weld = weldCoincidentPositions(mesh);
  EXPECT_EQ(weld.positions_merged, 1u);
  EXPECT_EQ(mesh.positions.size(), 5u);
  EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));  // 4 joined 2
  EXPECT_EQ(mesh.triangles[2], glm::uvec3(0, 1, 4));  // 5 kept, renumbered
  // Signed zeros are one position.
  TriangleMesh zeros;
  zeros.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0f, -0.0f, -0.0f}};
  zeros.triangles = {{0, 1, 2}, {3, 2, 1}};
  EXPECT_EQ(weldCoincidentPositions(zeros).positions_merged, 1u);
  EXPECT_EQ(zeros.triangles[1], glm::uvec3(0, 2, 1));
}

TEST(Weld, AWeldedOrReallyOpenMeshIsLeftAsItIs) {
  TriangleMesh closed = exportedSphere(12, 6, Poles::kOnePerTriangle);
  weldCoincidentPositions(closed);
  const TriangleMesh welded = closed;
  const WeldResult again = weldCoincidentPositions(closed);
  EXPECT_EQ(again.positions_merged, 0u);
  EXPECT_EQ(again.triangles_dropped, 0u);
  EXPECT_EQ(closed.positions, welded.positions);
  EXPECT_EQ(closed.triangles, welded.triangles);
  // A real hole stays: drop a triangle of the welded sphere.
  closed.triangles.erase(closed.triangles.begin() + 20);
  const size_t open = boundaryEdgeCount(closed);
  EXPECT_EQ(open, 3u);
  weldCoincidentPositions(closed);
  EXPECT_EQ(boundaryEdgeCount(closed), open);
  // Nothing to weld in an empty mesh or one point.
  TriangleMesh empty;
  EXPECT_EQ(weldCoincidentPositions(empty).positions_merged, 0u);
}

}  // namespace
}  // namespace boxcast
