// The generalized winding number of a triangle mesh (Jacobson, Kavan & Sorkine-Hornung, "Robust
// Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013): the solid angle
// the surface subtends at a point over 4 pi. It is 1 inside a closed mesh and 0 outside, and on an
// open mesh or a triangle soup it degrades gracefully (about 1/2 across a hole), so "w > 1/2" gives
// an open mesh a sensible inside where crossing parity flips whole rays.
//
// The winding number is linear in the surface, so an open mesh's is that of the mesh closed by caps
// over its holes, minus the caps': w(mesh) = W(mesh + caps) - w(caps). The closed surface's W is an
// integer (its crossings counted along any path from outside), read from a grid that scanlines
// fill once and corrected by the crossings between a cell's reference point and the query where
// the cell holds surface. The caps (a fan from each boundary loop's centroid over its edges: the
// cone over the mesh's boundary, so mesh + caps has no boundary at all) are a few triangles, whose
// winding number a tree evaluates after Barill, Dickson, Schmidt, Levin & Jacobson ("Fast Winding
// Numbers for Soups and Clouds", SIGGRAPH 2018): a bounding-sphere tree over the triangles, where a
// node farther than kFarField (their beta, 2) of its radius away counts as its dipole and second
// order term (the area-weighted normal and its spread about the node's centre), and nearer nodes
// open down to exact per-triangle solid angles (Van Oosterom & Strackee). So a point away from the
// holes gets the exact winding number of the whole mesh for the price of a grid read and a
// few nodes; tests/unit/test_winding_number.cpp measures the difference from the exact sum.
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "core/triangle_mesh.h"

namespace boxcast {

// Barill et al.'s tree over a triangle soup, evaluated to second order: the winding number of any
// set of triangles, as accurate as the tree is (exact at leaves near the point).
class WindingTree {
 public:
  // positions and triangles as in TriangleMesh.
  WindingTree(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles);
  float at(glm::vec3 p) const;
  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    glm::vec3 centre{0.0f};       // area-weighted centroid of its triangles
    float radius = 0.0f;          // bounds every vertex of its triangles about `centre`
    glm::vec3 area_normal{0.0f};  // sum of (area x unit normal): the dipole's moment
    int first = 0, count = 0;     // its triangles in order_[first, first + count)
    int left = -1, right = -1;    // children (-1: a leaf)
    // Second order: sum over triangles of area x unit normal (x) (centroid - centre), row-major
    // (normal index first). Exact for the linear term: a triangle's integral of (x - centre) is its
    // area times (centroid - centre).
    float moment[9] = {};
  };
  int build(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles, int first, int count,
            int depth);
  // The exact solid angles over 4 pi of triangles [first, first + count) of the order at p.
  float exactSum(int first, int count, glm::vec3 p) const;

  std::vector<int> order_;  // triangle indices, grouped by node
  std::vector<glm::vec3> centroid_;
  std::vector<Node> nodes_;
  // The triangles' corners in order_'s order, one array per coordinate (corner[3 * c + axis]): a
  // leaf's triangles lie side by side, so its exact sum runs as one vectorised loop.
  std::vector<float> corner_[9];
};

class WindingNumber {
 public:
  explicit WindingNumber(const TriangleMesh& mesh);
  ~WindingNumber();
  // About 1 inside, 0 outside; thread-safe.
  float at(glm::vec3 p) const;
  // The caps' triangles: 0 where the mesh has no boundary (at() is then the grid's integer).
  size_t capTriangles() const { return cap_triangles_; }

 private:
  struct Grid;
  // The caps' winding number at p, in cell c (f: p in cell units): interpolated or by the tree.
  float capsAt(glm::vec3 p, glm::vec3 f, glm::ivec3 c, size_t cell) const;
  std::unique_ptr<Grid> grid_;  // the closed surface's integer winding number
  std::unique_ptr<WindingTree> caps_;
  size_t cap_triangles_ = 0;
};

}  // namespace boxcast
