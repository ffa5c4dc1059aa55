// The generalized winding number of a triangle mesh (Jacobson, Kavan & Sorkine-Hornung, "Robust
// Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013): the solid angle
// the surface subtends at a point over 4 pi. It is 1 inside a closed mesh and 0 outside, and on an
// open mesh or a triangle soup it degrades gracefully (about 1/2 across a hole), so "w > 1/2" gives
// an open mesh a sensible inside where crossing parity flips whole rays.
//
// Evaluated hierarchically after Barill, Dickson, Schmidt, Levin & Jacobson ("Fast Winding Numbers
// for Soups and Clouds", SIGGRAPH 2018): a bounding-sphere tree over the triangles, where a node
// farther than kFarField of its radius away counts as one dipole (its area-weighted normal at its
// area-weighted centre), and nearer nodes open down to exact per-triangle solid angles (Van
// Oosterom & Strackee). At 2 radii the first-order expansion is off by a few hundredths at worst
// (tests/unit/test_winding_number.cpp measures it), which "w > 1/2" can spare.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/triangle_mesh.h"

namespace boxcast {

class WindingNumber {
 public:
  explicit WindingNumber(const TriangleMesh& mesh);
  // About 1 inside, 0 outside; thread-safe.
  float at(glm::vec3 p) const;

 private:
  struct Node {
    glm::vec3 centre{0.0f};       // area-weighted centroid of its triangles
    glm::vec3 area_normal{0.0f};  // sum of (area x unit normal): the dipole's moment
    float radius = 0.0f;          // bounds every vertex of its triangles about `centre`
    int first = 0, count = 0;     // its triangles in order_[first, first + count)
    int left = -1, right = -1;    // children (-1: a leaf)
  };
  int build(int first, int count, int depth);
  // The exact solid angles over 4 pi of triangles [first, first + count) of the order at p.
  float exactSum(int first, int count, glm::vec3 p) const;

  const TriangleMesh& mesh_;
  std::vector<int> order_;  // triangle indices, grouped by node
  std::vector<glm::vec3> centroid_;
  std::vector<Node> nodes_;
  // The triangles' corners in order_'s order, one array per coordinate (corner[3 * c + axis]): a
  // leaf's triangles lie side by side, so its exact sum runs as one vectorised loop.
  std::vector<float> corner_[9];
};

}  // namespace boxcast
