// Geometry checks the mesh tests share.
#pragma once

#include <map>
#include <utility>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/triangle_mesh.h"

namespace boxcast::test {

// Divergence theorem: the enclosed volume, positive for a closed mesh wound counter-clockwise
// from outside.
inline double signedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return volume;
}

// Closed and consistently wound, facing out: each directed edge appears once and its reverse
// once, and the enclosed volume is positive.
inline void expectClosedAndOutward(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const glm::uvec3& t : mesh.triangles) {
    ++directed[{t.x, t.y}];
    ++directed[{t.y, t.z}];
    ++directed[{t.z, t.x}];
  }
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "edge used twice in one direction";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge with one triangle";
  }
  EXPECT_GT(signedVolume(mesh), 0.0);
}

}  // namespace boxcast::test
