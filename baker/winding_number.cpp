#include "baker/winding_number.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace boxcast {
namespace {

constexpr int kLeafTriangles = 8;
constexpr float kFarField = 2.0f;  // Barill et al.'s beta: a node counts as a dipole beyond 2 radii
constexpr int kMaxDepth = 48;

}  // namespace

WindingNumber::WindingNumber(const TriangleMesh& mesh) : mesh_(mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  order_.resize(size_t(n));
  centroid_.resize(size_t(n));
  for (int t = 0; t < n; ++t) {
    order_[size_t(t)] = t;
    const glm::uvec3 tri = mesh.triangles[size_t(t)];
    centroid_[size_t(t)] = (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0f;
  }
  nodes_.reserve(size_t(2 * n / kLeafTriangles + 2));
  if (n > 0) build(0, n, 0);
  for (std::vector<float>& c : corner_) c.resize(size_t(n));
  for (int k = 0; k < n; ++k) {
    const glm::uvec3 tri = mesh.triangles[size_t(order_[size_t(k)])];
    for (int c = 0; c < 3; ++c)
      for (int axis = 0; axis < 3; ++axis) corner_[3 * c + axis][size_t(k)] = mesh.positions[tri[c]][axis];
  }
}

int WindingNumber::build(int first, int count, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.first = first;
  node.count = count;
  float area_sum = 0.0f;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (int k = first; k < first + count; ++k) {
    const int t = order_[size_t(k)];
    const glm::uvec3 tri = mesh_.triangles[size_t(t)];
    const glm::vec3 a = mesh_.positions[tri.x], b = mesh_.positions[tri.y], c = mesh_.positions[tri.z];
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
    const glm::uvec3 tri = mesh_.triangles[size_t(order_[size_t(k)])];
    for (int v = 0; v < 3; ++v) node.radius = std::max(node.radius, glm::length(mesh_.positions[tri[v]] - node.centre));
  }
  if (count > kLeafTriangles && depth < kMaxDepth) {
    // Split at the median centroid along the widest axis.
    const glm::vec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const int half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](int x, int y) { return centroid_[size_t(x)][axis] < centroid_[size_t(y)][axis]; });
    node.left = build(first, half, depth + 1);
    node.right = build(first + half, count - half, depth + 1);
  }
  nodes_[size_t(index)] = node;
  return index;
}

namespace {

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

// The solid angle of each triangle at p over 4 pi (Van Oosterom & Strackee, IEEE TBME 1983).
float WindingNumber::exactSum(int first, int count, glm::vec3 p) const {
  const float* __restrict ax = corner_[0].data() + first;
  const float* __restrict ay = corner_[1].data() + first;
  const float* __restrict az = corner_[2].data() + first;
  const float* __restrict bx = corner_[3].data() + first;
  const float* __restrict by = corner_[4].data() + first;
  const float* __restrict bz = corner_[5].data() + first;
  const float* __restrict cx = corner_[6].data() + first;
  const float* __restrict cy = corner_[7].data() + first;
  const float* __restrict cz = corner_[8].data() + first;
  // Per-triangle angles into a block, summed after: a float sum in the loop would not vectorise.
  float angle[kLeafTriangles];
  float sum = 0.0f;
  for (int k0 = 0; k0 < count; k0 += kLeafTriangles) {
    const int n = std::min(kLeafTriangles, count - k0);
    for (int k = k0; k < k0 + n; ++k) {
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
    for (int k = 0; k < n; ++k) sum += angle[k];
  }
  return sum / (2.0f * std::numbers::pi_v<float>);
}

float WindingNumber::at(glm::vec3 p) const {
  if (nodes_.empty()) return 0.0f;
  float w = 0.0f;
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[size_t(stack[--top])];
    const glm::vec3 r = node.centre - p;
    const float distance = glm::length(r);
    if (distance > kFarField * node.radius) {
      // The node's dipole: its vector area seen from p.
      w += glm::dot(r, node.area_normal) / (4.0f * std::numbers::pi_v<float> * distance * distance * distance);
    } else if (node.left < 0) {
      w += exactSum(node.first, node.count, p);
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return w;
}

}  // namespace boxcast
