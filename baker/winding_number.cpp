#include "baker/winding_number.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "baker/ray_scene.h"

namespace boxcast {
namespace {

constexpr int kLeafTriangles = 8;
constexpr float kFarField = 2.0f;  // Barill et al.'s beta: a node counts as its expansion beyond 2 radii
constexpr int kMaxDepth = 48;
// Cells along the grid's longest side: 4 per square root of the triangles (mesh and caps), 16 to
// 128. A cell holding surface costs a crossing test per triangle in it, an empty cell nothing; 128
// keeps the elephant's and a 50k-triangle mesh's cells to a few triangles each. Fewer cells for
// fewer triangles keep the grid's set-up (the cells each triangle covers, by area) small for a
// mesh of a few large triangles.
constexpr int kGridCellsMin = 16, kGridCellsMax = 128;
constexpr int kGridPadding = 12;  // cells beyond the mesh on every side
// Each cell's reference point, where the scanlines read the closed surface's winding number: off the
// cell's centre by an irrational-looking fraction, so that no scanline runs along an axis-aligned
// mesh's edges or faces (a crossing there would count twice or not at all).
constexpr float kReferenceOffset[3] = {0.6180340f, 0.5772157f, 0.6931472f};
// The caps' winding number is smooth away from the caps (harmonic). In a cell it is read trilinearly
// from the cell's corners (each evaluated by the tree on first use), less the cap triangles that
// touch the cell's 3 x 3 x 3 block, which are summed exactly at the point: what is interpolated then
// lies at least a cell away. Where the corners' values still differ by more than kCapSpread, the
// tree evaluates the point itself.
constexpr float kCapSpread = 0.1f;

// atan2 by a minimax polynomial on [0, 1] after octant reduction, within 1e-5 rad: libm's atan2 was
// a quarter of an open mesh's bake, and "w > 1/2" over a few hundred triangles' angles can spare
// a few thousandths. Branch-free (the octant by arithmetic on 0/1 factors), so that a leaf's loop
// in exactSum vectorises.
inline float fastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = std::max(ax, ay), small = std::min(ax, ay);
  const float q = small / std::max(big, 1e-30f), q2 = q * q;
  float a = q * (0.99997726f + q2 * (-0.33262347f + q2 * (0.19354346f + q2 * (-0.11643287f + q2 * (0.05265332f + q2 * -0.01172120f)))));
  const float steep = static_cast<float>(ay > ax), behind = static_cast<float>(x < 0.0f);
  a += steep * (0.5f * std::numbers::pi_v<float> - 2.0f * a);
  a += behind * (std::numbers::pi_v<float> - 2.0f * a);
  return std::copysign(a, y);
}

}  // namespace

WindingTree::WindingTree(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles) {
  const int n = static_cast<int>(triangles.size());
  order_.resize(size_t(n));
  centroid_.resize(size_t(n));
  for (int t = 0; t < n; ++t) {
    order_[size_t(t)] = t;
    const glm::uvec3 tri = triangles[size_t(t)];
    centroid_[size_t(t)] = (positions[tri.x] + positions[tri.y] + positions[tri.z]) / 3.0f;
  }
  nodes_.reserve(size_t(2 * n / kLeafTriangles + 2));
  if (n > 0) build(positions, triangles, 0, n, 0);
  for (std::vector<float>& c : corner_) c.resize(size_t(n));
  for (int k = 0; k < n; ++k) {
    const glm::uvec3 tri = triangles[size_t(order_[size_t(k)])];
    for (int c = 0; c < 3; ++c)
      for (int axis = 0; axis < 3; ++axis) corner_[3 * c + axis][size_t(k)] = positions[tri[c]][axis];
  }
}

int WindingTree::build(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles, int first,
                       int count, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.first = first;
  node.count = count;
  float area_sum = 0.0f;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (int k = first; k < first + count; ++k) {
    const int t = order_[size_t(k)];
    const glm::uvec3 tri = triangles[size_t(t)];
    const glm::vec3 a = positions[tri.x], b = positions[tri.y], c = positions[tri.z];
    const glm::vec3 n2 = glm::cross(b - a, c - a);  // twice the area times the unit normal
    const float area = 0.5f * glm::length(n2);
    node.area_normal += 0.5f * n2;
    node.centre += area * centroid_[size_t(t)];
    area_sum += area;
    lo = glm::min(lo, centroid_[size_t(t)]);
    hi = glm::max(hi, centroid_[size_t(t)]);
  }
  node.centre = area_sum > 0.0f ? node.centre / area_sum : 0.5f * (lo + hi);
  for (int k = first; k < first + count; ++k) {
    const int t = order_[size_t(k)];
    const glm::uvec3 tri = triangles[size_t(t)];
    const glm::vec3 a = positions[tri.x], b = positions[tri.y], c = positions[tri.z];
    const glm::vec3 area_normal = 0.5f * glm::cross(b - a, c - a);
    const glm::vec3 spread = centroid_[size_t(t)] - node.centre;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) node.moment[3 * i + j] += area_normal[i] * spread[j];
    for (int v = 0; v < 3; ++v) node.radius = std::max(node.radius, glm::length(positions[tri[v]] - node.centre));
  }
  if (count > kLeafTriangles && depth < kMaxDepth) {
    // Split at the median centroid along the widest axis.
    const glm::vec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const int half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int x, int y) { return centroid_[size_t(x)][axis] < centroid_[size_t(y)][axis]; });
    node.left = build(positions, triangles, first, half, depth + 1);
    node.right = build(positions, triangles, first + half, count - half, depth + 1);
  }
  nodes_[size_t(index)] = node;
  return index;
}

namespace {

// The solid angles over 4 pi at p of triangles [first, first + count) whose corners are stored one
// array per coordinate (corner[3 * c + axis]) (Van Oosterom & Strackee, IEEE TBME 1983).
float solidAngleSum(const std::vector<float> (&corner)[9], size_t first, size_t count, glm::vec3 p) {
  const float* __restrict ax = corner[0].data() + first;
  const float* __restrict ay = corner[1].data() + first;
  const float* __restrict az = corner[2].data() + first;
  const float* __restrict bx = corner[3].data() + first;
  const float* __restrict by = corner[4].data() + first;
  const float* __restrict bz = corner[5].data() + first;
  const float* __restrict cx = corner[6].data() + first;
  const float* __restrict cy = corner[7].data() + first;
  const float* __restrict cz = corner[8].data() + first;
  // Per-triangle angles into a block, summed after: a float sum in the loop would not vectorise.
  float angle[kLeafTriangles];
  float sum = 0.0f;
  for (size_t k0 = 0; k0 < count; k0 += kLeafTriangles) {
    const size_t n = std::min(size_t(kLeafTriangles), count - k0);
    for (size_t k = k0; k < k0 + n; ++k) {
      const float a0 = ax[k] - p.x, a1 = ay[k] - p.y, a2 = az[k] - p.z;
      const float b0 = bx[k] - p.x, b1 = by[k] - p.y, b2 = bz[k] - p.z;
      const float c0 = cx[k] - p.x, c1 = cy[k] - p.y, c2 = cz[k] - p.z;
      const float la = std::sqrt(a0 * a0 + a1 * a1 + a2 * a2);
      const float lb = std::sqrt(b0 * b0 + b1 * b1 + b2 * b2);
      const float lc = std::sqrt(c0 * c0 + c1 * c1 + c2 * c2);
      const float numerator = a0 * (b1 * c2 - b2 * c1) + a1 * (b2 * c0 - b0 * c2) + a2 * (b0 * c1 - b1 * c0);
      const float denominator = la * lb * lc + (a0 * b0 + a1 * b1 + a2 * b2) * lc + (b0 * c0 + b1 * c1 + b2 * c2) * la +
                                (c0 * a0 + c1 * a1 + c2 * a2) * lb;
      angle[k - k0] = fastAtan2(numerator, denominator);
    }
    for (size_t k = 0; k < n; ++k) sum += angle[k];
  }
  return sum / (2.0f * std::numbers::pi_v<float>);
}

}  // namespace

float WindingTree::exactSum(int first, int count, glm::vec3 p) const {
  return solidAngleSum(corner_, size_t(first), size_t(count), p);
}

float WindingTree::at(glm::vec3 p) const {
  if (nodes_.empty()) return 0.0f;
  float w = 0.0f;
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[size_t(stack[--top])];
    const glm::vec3 r = node.centre - p;  // from p to the node: x - p = r + (x - centre)
    const float distance2 = glm::dot(r, r);
    if (distance2 > kFarField * kFarField * node.radius * node.radius) {
      // The node's expansion (Barill et al. eq. 11): n . G(r + d) with G(r) = r / |r|^3 and its
      // Jacobian J = I / |r|^3 - 3 r r^T / |r|^5, summed over the triangles' (area normal, spread d).
      const float inv = 1.0f / std::sqrt(distance2), inv3 = inv * inv * inv, inv5 = inv3 * inv * inv;
      const float* m = node.moment;
      const float trace = m[0] + m[4] + m[8];
      const glm::vec3 mr(m[0] * r.x + m[1] * r.y + m[2] * r.z, m[3] * r.x + m[4] * r.y + m[5] * r.z,
                         m[6] * r.x + m[7] * r.y + m[8] * r.z);
      w += (glm::dot(r, node.area_normal) * inv3 + trace * inv3 - 3.0f * glm::dot(r, mr) * inv5) /
           (4.0f * std::numbers::pi_v<float>);
    } else if (node.left < 0) {
      w += exactSum(node.first, node.count, p);
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return w;
}

// The closed surface (mesh + caps) as a grid of its integer winding number at each cell's reference
// point, and per cell the triangles that may cross it (conservatively: every cell a piece of the
// triangle's bounding box touches).
struct WindingNumber::Grid {
  glm::vec3 lo{0.0f};
  float cell = 1.0f;
  glm::ivec3 dims{0};
  std::vector<int16_t> winding;         // per cell, at its reference point
  std::vector<uint32_t> first;          // per cell + 1: its triangles in list[first[c], first[c + 1])
  std::vector<uint32_t> list;
  std::vector<glm::vec3> positions;     // the closed surface
  std::vector<glm::uvec3> triangles;
  // Cells within a cell of a cap triangle: each has a slot, with the cap triangles that touch its
  // 3 x 3 x 3 block (summed exactly at the point) and the rest of the caps' winding number at its
  // corners (NaN until first read): the rest lies a cell away, so it is smooth across the cell.
  std::vector<int32_t> near_slot;       // per cell: its slot, or -1
  std::vector<uint32_t> near_first;     // per slot + 1: its triangles in near_list
  std::vector<uint32_t> near_list;
  std::vector<float> near_corner[9];    // near_list's triangles' corners, one array per coordinate
  mutable std::vector<std::atomic<float>> near_rest;  // 8 per slot
  // The caps' winding number at each cell corner ((dims + 1)^3, x fastest), NaN until first read.
  mutable std::vector<std::atomic<float>> corner_caps;

  size_t index(glm::ivec3 c) const { return (size_t(c.z) * size_t(dims.y) + size_t(c.y)) * size_t(dims.x) + size_t(c.x); }
  size_t cornerIndex(glm::ivec3 c) const {
    return (size_t(c.z) * size_t(dims.y + 1) + size_t(c.y)) * size_t(dims.x + 1) + size_t(c.x);
  }
  glm::vec3 reference(glm::ivec3 c) const {
    return lo + cell * (glm::vec3(c) + glm::vec3(kReferenceOffset[0], kReferenceOffset[1], kReferenceOffset[2]));
  }
};

namespace {

// Marks the cells the triangle (a, b, c) may touch: split in four until a piece spans at most one
// cell on each axis, then every cell its bounding box (grown by a thousandth of a cell) touches.
void coverTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 lo, float cell, glm::ivec3 dims, uint32_t triangle,
                   std::vector<uint64_t>& out, int depth = 0) {
  const glm::vec3 pad(1e-3f * cell);
  const glm::vec3 lo_cell = (glm::min(a, glm::min(b, c)) - pad - lo) / cell;
  const glm::vec3 hi_cell = (glm::max(a, glm::max(b, c)) + pad - lo) / cell;
  const glm::vec3 span = hi_cell - lo_cell;
  if (std::max(span.x, std::max(span.y, span.z)) > 1.0f && depth < 16) {
    const glm::vec3 ab = 0.5f * (a + b), bc = 0.5f * (b + c), ca = 0.5f * (c + a);
    coverTriangle(a, ab, ca, lo, cell, dims, triangle, out, depth + 1);
    coverTriangle(ab, b, bc, lo, cell, dims, triangle, out, depth + 1);
    coverTriangle(ca, bc, c, lo, cell, dims, triangle, out, depth + 1);
    coverTriangle(ab, bc, ca, lo, cell, dims, triangle, out, depth + 1);
    return;
  }
  const glm::ivec3 from = glm::clamp(glm::ivec3(glm::floor(lo_cell)), glm::ivec3(0), dims - 1);
  const glm::ivec3 to = glm::clamp(glm::ivec3(glm::floor(hi_cell)), glm::ivec3(0), dims - 1);
  for (int z = from.z; z <= to.z; ++z)
    for (int y = from.y; y <= to.y; ++y)
      for (int x = from.x; x <= to.x; ++x)
        out.push_back(uint64_t((uint32_t(z) * uint32_t(dims.y) + uint32_t(y)) * uint32_t(dims.x) + uint32_t(x)) << 32 |
                      triangle);
}

// +1 where the segment from r to p enters the triangle (crosses it against its normal), -1 where
// it leaves, 0 where it misses (Moller & Trumbore, in double precision).
int signedCrossing(glm::dvec3 r, glm::dvec3 e, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 ab = b - a, ac = c - a;
  const glm::dvec3 pv = glm::cross(e, ac);
  const double det = glm::dot(ab, pv);
  if (det == 0.0) return 0;
  const double inv = 1.0 / det;
  const glm::dvec3 s = r - a;
  const double u = glm::dot(s, pv) * inv;
  if (u < 0.0 || u > 1.0) return 0;
  const glm::dvec3 q = glm::cross(s, ab);
  const double v = glm::dot(e, q) * inv;
  if (v < 0.0 || u + v > 1.0) return 0;
  const double t = glm::dot(ac, q) * inv;
  if (t <= 0.0 || t > 1.0) return 0;
  // det = (b - a) . (e x (c - a)) = -e . ((b - a) x (c - a)): positive where e runs against the normal.
  return det > 0.0 ? 1 : -1;
}

}  // namespace

WindingNumber::WindingNumber(const TriangleMesh& mesh) : grid_(std::make_unique<Grid>()) {
  Grid& g = *grid_;
  g.positions = mesh.positions;
  g.triangles = mesh.triangles;
  if (mesh.triangles.empty()) return;

  // The boundary as a chain: each edge's net count of uses a -> b minus b -> a. Edges that cancel
  // (two triangles on either side, wound alike) are interior; what is left, with its multiplicity,
  // is the boundary, a set of closed loops (the boundary of a boundary is empty) even where the mesh
  // is non-manifold or wound inconsistently. Edges are compared by their ends' positions, not
  // their indices: the winding number is the geometry's, and an unwelded seam (each side with its
  // own copies of bit-identical positions) cancels as it would welded, instead of being capped on
  // both sides by caps that cancel each other at a high price.
  std::vector<uint32_t> same(mesh.positions.size());  // the first index with the bit-identical position
  {
    std::unordered_map<uint64_t, std::vector<uint32_t>> by_hash;
    by_hash.reserve(mesh.positions.size());
    for (uint32_t v = 0; v < uint32_t(mesh.positions.size()); ++v) {
      const glm::vec3 q = mesh.positions[v] + glm::vec3(0.0f);  // -0 as +0
      uint32_t bits[3];
      std::memcpy(bits, &q, sizeof bits);
      const uint64_t hash = (uint64_t(bits[0]) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(bits[1]) * 0xC2B2AE3D27D4EB4Full) ^
                            (uint64_t(bits[2]) * 0x165667B19E3779F9ull);
      std::vector<uint32_t>& bucket = by_hash[hash];
      same[v] = v;
      for (const uint32_t u : bucket)
        if (mesh.positions[u] == q) {
          same[v] = u;
          break;
        }
      if (same[v] == v) bucket.push_back(v);
    }
  }
  std::vector<uint64_t> uses;  // (lower << 32 | higher) << 1 | (1: used higher -> lower)
  uses.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = same[t[k]], b = same[t[(k + 1) % 3]];
      if (a != b) uses.push_back((uint64_t(std::min(a, b)) << 32 | std::max(a, b)) << 1 | uint64_t(a > b));
    }
  std::sort(uses.begin(), uses.end());
  std::vector<std::pair<std::pair<uint32_t, uint32_t>, int>> net;  // (lower, higher), uses lower -> higher net
  for (size_t i = 0; i < uses.size();) {
    const uint64_t edge = uses[i] >> 1;
    int count = 0;
    for (; i < uses.size() && uses[i] >> 1 == edge; ++i) count += uses[i] & 1 ? -1 : 1;
    if (count != 0) net.push_back({{uint32_t(edge >> 32), uint32_t(edge)}, count});
  }
  // Loops joined at their vertices (union-find), each capped by a fan from its vertices' centroid:
  // triangle (apex, b, a) for every boundary edge a -> b, which cancels the edge, and whose spokes
  // cancel one another around the loop.
  std::vector<uint32_t> parent(mesh.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<std::pair<uint32_t, uint32_t>> boundary;  // directed a -> b, once per unit of multiplicity
  for (const auto& [edge, count] : net) {
    for (int k = 0; k < std::abs(count); ++k)
      boundary.push_back(count > 0 ? edge : std::make_pair(edge.second, edge.first));
    parent[root(edge.first)] = root(edge.second);
  }
  std::map<uint32_t, uint32_t> apex_of;  // loop's root vertex -> apex index in g.positions
  {
    std::map<uint32_t, std::pair<glm::dvec3, int>> sum;
    std::vector<uint8_t> seen(mesh.positions.size(), 0);
    for (const auto& [a, b] : boundary)
      for (uint32_t v : {a, b})
        if (!seen[v]) {
          seen[v] = 1;
          auto& s = sum[root(v)];
          s.first += glm::dvec3(mesh.positions[v]);
          ++s.second;
        }
    for (const auto& [r, s] : sum) {
      apex_of[r] = static_cast<uint32_t>(g.positions.size());
      g.positions.push_back(glm::vec3(s.first / double(s.second)));
    }
  }
  std::vector<glm::uvec3> caps;
  caps.reserve(boundary.size());
  for (const auto& [a, b] : boundary) caps.emplace_back(apex_of[root(a)], b, a);
  cap_triangles_ = caps.size();
  g.triangles.insert(g.triangles.end(), caps.begin(), caps.end());
  if (!caps.empty()) caps_ = std::make_unique<WindingTree>(g.positions, caps);

  // The grid over the closed surface, kGridPadding cells beyond it on every side (the caps' apexes
  // lie inside the mesh's bounds): outside the grid the winding number of the closed surface is 0.
  // The padding holds the bake's rays between their start (a margin outside the box) and the mesh,
  // where the caps' winding number is read from the grid's corners instead of the tree.
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : g.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float longest = std::max(hi.x - lo.x, std::max(hi.y - lo.y, hi.z - lo.z));
  const int grid_cells =
      std::clamp(int(4.0 * std::sqrt(double(g.triangles.size()))), kGridCellsMin, kGridCellsMax);
  g.cell = longest > 0.0f ? longest / float(grid_cells) : 1.0f;
  g.lo = lo - float(kGridPadding) * g.cell;
  g.dims = glm::ivec3(glm::ceil((hi - lo) / g.cell)) + 2 * kGridPadding;
  g.dims = glm::clamp(g.dims, glm::ivec3(1), glm::ivec3(grid_cells + 2 * kGridPadding + 1));
  const size_t cells = size_t(g.dims.x) * size_t(g.dims.y) * size_t(g.dims.z);

  std::vector<uint64_t> touched;  // cell << 32 | triangle
  touched.reserve(8 * g.triangles.size());
  for (size_t t = 0; t < g.triangles.size(); ++t) {
    const glm::uvec3 tri = g.triangles[t];
    coverTriangle(g.positions[tri.x], g.positions[tri.y], g.positions[tri.z], g.lo, g.cell, g.dims, uint32_t(t), touched);
  }
  // By cell, each cell's triangles in ascending order and once: a counting sort, since the pairs
  // come triangle by triangle (a cell's run is already in order, its repeats side by side), where a
  // comparison sort of the pairs cost an animation's bake a share of every frame's set-up.
  g.first.assign(cells + 1, 0);
  for (const uint64_t k : touched) ++g.first[(k >> 32) + 1];
  std::partial_sum(g.first.begin(), g.first.end(), g.first.begin());
  {
    std::vector<uint32_t> by_cell(touched.size()), next(g.first.begin(), g.first.end() - 1);
    for (const uint64_t k : touched) by_cell[next[k >> 32]++] = uint32_t(k);
    g.list.clear();
    g.list.reserve(by_cell.size());
    uint32_t begin = 0;
    for (size_t c = 0; c < cells; ++c) {
      const uint32_t end = g.first[c + 1];
      for (uint32_t k = begin; k < end; ++k)
        if (k == begin || by_cell[k] != by_cell[k - 1]) g.list.push_back(by_cell[k]);
      begin = end;
      g.first[c + 1] = uint32_t(g.list.size());
    }
  }
  if (caps_) {
    const uint32_t first_cap = uint32_t(mesh.triangles.size());
    std::vector<uint8_t> touches_caps(cells, 0), near(cells, 0);
    for (const uint64_t k : touched)
      if (uint32_t(k) >= first_cap) touches_caps[size_t(k >> 32)] = 1;
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x)
          if (touches_caps[g.index({x, y, z})])
            for (int dz = std::max(z - 1, 0); dz <= std::min(z + 1, g.dims.z - 1); ++dz)
              for (int dy = std::max(y - 1, 0); dy <= std::min(y + 1, g.dims.y - 1); ++dy)
                for (int dx = std::max(x - 1, 0); dx <= std::min(x + 1, g.dims.x - 1); ++dx) near[g.index({dx, dy, dz})] = 1;
    g.near_slot.assign(cells, -1);
    g.near_first.push_back(0);
    std::vector<uint32_t> local;
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x) {
          if (!near[g.index({x, y, z})]) continue;
          local.clear();
          for (int dz = std::max(z - 1, 0); dz <= std::min(z + 1, g.dims.z - 1); ++dz)
            for (int dy = std::max(y - 1, 0); dy <= std::min(y + 1, g.dims.y - 1); ++dy)
              for (int dx = std::max(x - 1, 0); dx <= std::min(x + 1, g.dims.x - 1); ++dx) {
                const size_t n = g.index({dx, dy, dz});
                if (!touches_caps[n]) continue;
                for (uint32_t k = g.first[n]; k < g.first[n + 1]; ++k)
                  if (g.list[k] >= first_cap) local.push_back(g.list[k]);
              }
          if (local.empty()) continue;
          std::sort(local.begin(), local.end());
          local.erase(std::unique(local.begin(), local.end()), local.end());
          g.near_slot[g.index({x, y, z})] = int32_t(g.near_first.size() - 1);
          g.near_list.insert(g.near_list.end(), local.begin(), local.end());
          g.near_first.push_back(uint32_t(g.near_list.size()));
        }
    for (std::vector<float>& c : g.near_corner) c.resize(g.near_list.size());
    for (size_t k = 0; k < g.near_list.size(); ++k) {
      const glm::uvec3 tri = g.triangles[g.near_list[k]];
      for (int c = 0; c < 3; ++c)
        for (int axis = 0; axis < 3; ++axis) g.near_corner[3 * c + axis][k] = g.positions[tri[c]][axis];
    }
    g.near_rest = std::vector<std::atomic<float>>(8 * (g.near_first.size() - 1));
    for (std::atomic<float>& v : g.near_rest) v.store(std::numeric_limits<float>::quiet_NaN(), std::memory_order_relaxed);
    g.corner_caps = std::vector<std::atomic<float>>(size_t(g.dims.x + 1) * size_t(g.dims.y + 1) * size_t(g.dims.z + 1));
    for (std::atomic<float>& v : g.corner_caps) v.store(std::numeric_limits<float>::quiet_NaN(), std::memory_order_relaxed);
  }

  // The winding number at every reference point, by scanlines along +x through each row of
  // reference points: +1 for each entry the row has passed, -1 for each exit (surface events, as
  // the bake counts them: crossings at one point along the ray are one event).
  g.winding.assign(cells, 0);
  const RayScene closed_scene = [&] {
    TriangleMesh closed;
    closed.positions = g.positions;
    closed.triangles = g.triangles;
    return RayScene(closed);
  }();
  std::vector<glm::vec3> face_normal;
  face_normal.reserve(g.triangles.size());
  for (const glm::uvec3& t : g.triangles)
    face_normal.push_back(glm::cross(g.positions[t.y] - g.positions[t.x], g.positions[t.z] - g.positions[t.x]));
  CrossingCollector collector;
  std::vector<SurfaceEvent> events;
  const glm::vec3 d(1.0f, 0.0f, 0.0f);
  const float t_far = float(g.dims.x + 2) * g.cell;
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y) {
      const glm::vec3 origin = g.reference({-1, y, z});
      const std::vector<Crossing>& crossings = allCrossings(closed_scene, collector, origin, d, t_far);
      surfaceEvents(crossings, face_normal, d, 1e-7f * t_far, events);
      int w = 0;
      size_t e = 0;
      for (int x = 0; x < g.dims.x; ++x) {
        const float t = float(x + 1) * g.cell;  // the reference point of cell x along the row
        for (; e < events.size() && events[e].crossing->t < t; ++e) w -= events[e].side;
        g.winding[g.index({x, y, z})] = static_cast<int16_t>(std::clamp(w, -32768, 32767));
      }
    }
}

WindingNumber::~WindingNumber() = default;

float WindingNumber::capsAt(glm::vec3 p, glm::vec3 f, glm::ivec3 c, size_t cell) const {
  const Grid& g = *grid_;
  const int32_t near = g.near_slot[cell];
  // Near caps: the cap triangles of the cell's block exactly, plus the rest from the corners.
  const auto local = [&](glm::vec3 q) {
    const size_t first = g.near_first[size_t(near)];
    return solidAngleSum(g.near_corner, first, g.near_first[size_t(near) + 1] - first, q);
  };
  float v[8];
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 corner = c + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    std::atomic<float>& slot = near >= 0 ? g.near_rest[8 * size_t(near) + size_t(k)] : g.corner_caps[g.cornerIndex(corner)];
    v[k] = slot.load(std::memory_order_relaxed);
    if (std::isnan(v[k])) {  // two threads may both evaluate it: they store the same value
      const glm::vec3 q = g.lo + g.cell * glm::vec3(corner);
      v[k] = caps_->at(q) - (near >= 0 ? local(q) : 0.0f);
      slot.store(v[k], std::memory_order_relaxed);
    }
  }
  const float lo = std::min({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  const float hi = std::max({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  if (hi - lo > kCapSpread) return caps_->at(p);
  const glm::vec3 s = f - glm::vec3(c);
  const float x00 = v[0] + s.x * (v[1] - v[0]), x10 = v[2] + s.x * (v[3] - v[2]);
  const float x01 = v[4] + s.x * (v[5] - v[4]), x11 = v[6] + s.x * (v[7] - v[6]);
  const float y0 = x00 + s.y * (x10 - x00), y1 = x01 + s.y * (x11 - x01);
  return y0 + s.z * (y1 - y0) + (near >= 0 ? local(p) : 0.0f);
}

float WindingNumber::at(glm::vec3 p) const {
  const Grid& g = *grid_;
  if (g.triangles.empty()) return 0.0f;
  const glm::vec3 f = (p - g.lo) / g.cell;
  if (!(f.x >= 0.0f && f.y >= 0.0f && f.z >= 0.0f && f.x < float(g.dims.x) && f.y < float(g.dims.y) &&
        f.z < float(g.dims.z)))
    return caps_ ? -caps_->at(p) : 0.0f;  // outside every surface of the closed mesh
  const glm::ivec3 c = glm::min(glm::ivec3(f), g.dims - 1);
  const size_t cell = g.index(c);
  const float caps = caps_ ? capsAt(p, f, c, cell) : 0.0f;
  int w = g.winding[cell];
  if (g.first[cell] != g.first[cell + 1]) {
    const glm::dvec3 r(g.reference(c)), e = glm::dvec3(p) - r;
    for (uint32_t k = g.first[cell]; k < g.first[cell + 1]; ++k) {
      const glm::uvec3 t = g.triangles[g.list[k]];
      w += signedCrossing(r, e, g.positions[t.x], g.positions[t.y], g.positions[t.z]);
    }
  }
  return float(w) - caps;
}

}  // namespace boxcast
