// The generalized winding number (baker/winding_number.h) against analytic answers, and the open
// mesh bake that uses it as its inside rule (ray_scene.h, intervalsByWindingNumber).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "baker/cube_bake.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "baker/planar_bake.h"
#include "baker/ray_scene.h"
#include "baker/winding_number.h"
#include "demo_scenes/shapes.h"
#include "shaders/shared/cube_raycast.h"
#include "tests/open_shapes.h"

namespace boxcast {
namespace {

// The cube of side 2 about the origin without its top face (z = +1): open, 4 boundary edges.
TriangleMesh openBox() {
  TriangleMesh mesh = makeCube(2.0f);
  TriangleMesh open;
  open.positions = mesh.positions;
  for (const glm::uvec3& t : mesh.triangles)
    if (!(mesh.positions[t.x].z > 0.99f && mesh.positions[t.y].z > 0.99f && mesh.positions[t.z].z > 0.99f))
      open.triangles.push_back(t);
  computeCornerNormals(open);
  return open;
}

// Exact: every triangle's solid angle, no tree.
double exactWinding(const TriangleMesh& mesh, glm::dvec3 p) {
  double w = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = glm::dvec3(mesh.positions[t.x]) - p, b = glm::dvec3(mesh.positions[t.y]) - p,
                     c = glm::dvec3(mesh.positions[t.z]) - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    w += 2.0 * std::atan2(glm::dot(a, glm::cross(b, c)),
                          la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb);
  }
  return w / (4.0 * std::numbers::pi);
}

TEST(WindingNumber, IsOneInsideAndZeroOutsideAClosedMesh) {
  const TriangleMesh sphere = makeSphere(1.0f, 48);
  const WindingNumber w(sphere);
  // Closed: the grid's exact integer (the tree's first order alone was 0.024 off at the centre).
  EXPECT_NEAR(w.at(glm::vec3(0.0f)), 1.0f, 0.03f);
  EXPECT_NEAR(w.at(glm::vec3(0.3f, -0.5f, 0.2f)), 1.0f, 0.01f);
  EXPECT_NEAR(w.at(glm::vec3(3.0f, 0.0f, 0.0f)), 0.0f, 0.005f);
  EXPECT_NEAR(w.at(glm::vec3(0.0f, 1.2f, 0.1f)), 0.0f, 0.005f);
}

TEST(WindingNumber, TheTreeAgreesWithTheExactSumEverywhere) {
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 64, 32);
  const WindingNumber w(torus);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const glm::vec3 p(u(rng), u(rng), 0.5f * u(rng));
    worst = std::max(worst, std::abs(double(w.at(p)) - exactWinding(torus, glm::dvec3(p))));
  }
  // A closed mesh's winding number is the grid's exact integer; the tree alone (first order, 2
  // radii) was 0.069 off, and to second order 0.024 (FastWindingNumber below).
  EXPECT_LT(worst, 0.08);
}

TEST(WindingNumber, AnOpenBoxHoldsItsInsideByItsSolidAngle) {
  const TriangleMesh box = openBox();
  const WindingNumber w(box);
  // From the centre, the 5 faces left subtend 5/6 of the sphere.
  EXPECT_NEAR(w.at(glm::vec3(0.0f)), 5.0f / 6.0f, 1e-3f);
  EXPECT_GT(w.at(glm::vec3(0.0f, 0.0f, -0.9f)), 0.5f);  // near the bottom: inside
  EXPECT_LT(w.at(glm::vec3(0.0f, 0.0f, 1.5f)), 0.5f);   // above the opening: outside
  EXPECT_NEAR(w.at(glm::vec3(0.0f, 0.0f, 5.0f)), 0.0f, 0.02f);
}

TEST(WindingNumber, AnOpenBoxBakesAClosedVolumeWithACapOverItsHole) {
  // Rays along +z enter through the bottom and leave through the missing top: crossing parity
  // leaves each one open (all its surface lost); the winding number closes it where w = 1/2, near
  // the opening's plane.
  PlanarBakeSettings settings;
  settings.resolution = 32;
  settings.axis = 2;
  const PlanarBakeResult bake = bakePlanar(openBox(), settings);
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
  const PlanarLayers& l = bake.layers;
  const float top = (1.0f - bake.box.min.z) / bake.box.size().z;  // z = +1 in box depth
  const float bottom = (-1.0f - bake.box.min.z) / bake.box.size().z;
  for (int i : {8, 16, 24})
    for (int j : {8, 16, 24}) {
      SCOPED_TRACE(testing::Message() << "texel " << i << ", " << j);
      // One interval, bottom to the cap: in whichever slot the bake matched it to.
      int intervals = 0;
      for (int k = 0; k < l.layer_count / 2; ++k) {
        const float entry = l.depth[l.index(i, j, 2 * k)], exit = l.depth[l.index(i, j, 2 * k + 1)];
        if (entry > exit) continue;
        ++intervals;
        EXPECT_NEAR(entry, bottom, 1e-3f);
        EXPECT_NEAR(exit, top, 0.05f) << "the cap sits near the opening";
        EXPECT_LT(exit, top + 0.1f);
      }
      EXPECT_EQ(intervals, 1);
    }
}

// Appends the axis-aligned box [lo, hi] to `mesh`, outward-facing, without the faces `skip` names
// (0..5: -x, +x, -y, +y, -z, +z).
void addBox(TriangleMesh& mesh, glm::vec3 lo, glm::vec3 hi, std::vector<int> skip = {}) {
  const TriangleMesh unit = makeCube(2.0f);  // [-1, 1]^3, outward
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  for (const glm::vec3& p : unit.positions) mesh.positions.push_back(lo + (p + 1.0f) * 0.5f * (hi - lo));
  for (const glm::uvec3& t : unit.triangles) {
    const glm::vec3 c = (unit.positions[t.x] + unit.positions[t.y] + unit.positions[t.z]) / 3.0f;
    int face = -1;
    for (int a = 0; a < 3; ++a)
      if (std::abs(c[a]) > 0.99f) face = 2 * a + (c[a] > 0.0f ? 1 : 0);
    if (std::find(skip.begin(), skip.end(), face) != skip.end()) continue;
    mesh.triangles.push_back(t + glm::uvec3(base));
  }
}

TEST(WindingNumber, ALoneSheetKeepsItsSurfaceAsAShell) {
  // Two lone squares at z = -1 (facing +z) and z = +1 (facing -z), facing each other: open sheets
  // whose winding number stays under 1/2 everywhere (the gap sees both fronts, each outer side one
  // back and one front), so the volume alone has no inside and dropped them, though a renderer of
  // the mesh shows both. Each is kept as a shell two depth cells thick on its back side.
  TriangleMesh sheets;
  for (float z : {-1.0f, 1.0f}) {
    const uint32_t b = static_cast<uint32_t>(sheets.positions.size());
    for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
      sheets.positions.emplace_back(c.x, c.y, z);
    if (z < 0.0f) {
      sheets.triangles.push_back({b, b + 1, b + 2});
      sheets.triangles.push_back({b, b + 2, b + 3});
    } else {
      sheets.triangles.push_back({b, b + 2, b + 1});
      sheets.triangles.push_back({b, b + 3, b + 2});
    }
  }
  computeCornerNormals(sheets);
  PlanarBakeSettings settings;
  settings.resolution = 32;
  settings.axis = 2;
  const PlanarBakeResult bake = bakePlanar(sheets, settings);
  EXPECT_EQ(bake.lost_surface_fraction, 0.0);
  const PlanarLayers& l = bake.layers;
  const float shell = kSurfaceShellCells / static_cast<float>(settings.resolution);
  const float bottom = (-1.0f - bake.box.min.z) / bake.box.size().z, top = (1.0f - bake.box.min.z) / bake.box.size().z;
  for (int i : {8, 16, 24})
    for (int j : {8, 16, 24}) {
      SCOPED_TRACE(testing::Message() << "texel " << i << ", " << j);
      std::vector<std::pair<float, float>> pairs;
      for (int k = 0; k < l.layer_count / 2; ++k) {
        const float entry = l.depth[l.index(i, j, 2 * k)], exit = l.depth[l.index(i, j, 2 * k + 1)];
        if (entry <= exit) pairs.emplace_back(entry, exit);
      }
      std::sort(pairs.begin(), pairs.end());
      ASSERT_EQ(pairs.size(), 2u);
      EXPECT_NEAR(pairs[0].first, bottom - shell, 1e-4f);  // the ray leaves the bottom sheet's back
      EXPECT_NEAR(pairs[0].second, bottom, 1e-4f);
      EXPECT_NEAR(pairs[1].first, top, 1e-4f);  // and enters the top sheet's
      EXPECT_NEAR(pairs[1].second, top + shell, 1e-4f);
    }
}

TEST(WindingNumber, ACubeMapRayThroughAHoleDoesNotFillTheGapItCrosses) {
  // A closed cube about the cube map's centre and, beyond a gap along +x, a cup open towards it.
  // The ray along +x leaves the cube, enters the cup through its opening (no surface) and leaves
  // through its far wall: two exits and no entry, which balance as "started inside twice" and
  // filled the gap 0.2 .. 1.0 between them. The winding number says the gap is outside.
  TriangleMesh mesh;
  addBox(mesh, glm::vec3(-0.2f), glm::vec3(0.2f));
  addBox(mesh, glm::vec3(1.0f, -0.3f, -0.3f), glm::vec3(1.5f, 0.3f, 0.3f), {0});
  computeCornerNormals(mesh);
  Box box{glm::vec3(1e30f), glm::vec3(-1e30f)};
  for (const glm::vec3& p : mesh.positions) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  CubeBakeSettings settings;
  settings.resolution = 32;
  settings.centre = glm::vec3(0.0f);
  const CubeBakeResult bake = bakeCube(mesh, settings, box);
  int face = -1;
  for (int f = 0; f < kCubeFaces; ++f)
    if (shader::cubeDirection(f, glm::vec2(0.5f)).x > 0.9f) face = f;
  ASSERT_GE(face, 0);
  const PlanarLayers& l = bake.cube.faces[size_t(face)];
  const float r = bake.cube.radius;
  for (int i : {14, 16, 18})
    for (int j : {14, 16, 18}) {
      SCOPED_TRACE(testing::Message() << "texel " << i << ", " << j);
      const glm::vec3 d = glm::normalize(shader::cubeDirection(
          face, glm::vec2((float(i) + 0.5f) / float(settings.resolution), (float(j) + 0.5f) / float(settings.resolution))));
      std::vector<std::pair<float, float>> pairs;
      for (int k = 0; k < l.layer_count / 2; ++k) {
        const float entry = l.depth[l.index(i, j, 2 * k)], exit = l.depth[l.index(i, j, 2 * k + 1)];
        if (entry <= exit) pairs.emplace_back(entry * r, exit * r);  // radial distances
      }
      std::sort(pairs.begin(), pairs.end());
      ASSERT_EQ(pairs.size(), 2u) << "the cube, then the cup";
      EXPECT_NEAR(pairs[0].first, 0.0f, 1e-3f);
      EXPECT_NEAR(pairs[0].second, 0.2f / d.x, 2e-3f) << "the cube's wall ends the first interval";
      EXPECT_GT(pairs[1].first, 0.9f / d.x) << "nothing in the gap";
      EXPECT_NEAR(pairs[1].second, 1.5f / d.x, 2e-3f) << "the cup's far wall";
    }
}

// Seeded points where the bake asks: near the surface (a point of a random triangle moved along its
// normal by `offset` of the box diagonal, either side) or anywhere in the box grown by half.
std::vector<glm::vec3> queryPoints(const TriangleMesh& mesh, float offset, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Box box = mesh.bounds();
  std::vector<glm::vec3> points;
  for (int i = 0; i < count; ++i) {
    if (offset <= 0.0f) {
      points.push_back(box.min - 0.25f * box.size() + 1.5f * box.size() * glm::vec3(u(rng), u(rng), u(rng)));
      continue;
    }
    const glm::uvec3 t = mesh.triangles[size_t(u(rng) * float(mesh.triangles.size())) % mesh.triangles.size()];
    float a = u(rng), b = u(rng);
    if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
    const glm::vec3 p0 = mesh.positions[t.x], p1 = mesh.positions[t.y], p2 = mesh.positions[t.z];
    const glm::vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    const float side = u(rng) < 0.5f ? -1.0f : 1.0f;
    points.push_back(p0 + a * (p1 - p0) + b * (p2 - p0) + side * offset * box.diagonal() * n);
  }
  return points;
}

struct Agreement {
  double worst = 0.0, median = 0.0;
  int decisions_differ = 0;  // (w > 1/2) unlike the exact sum's
};
template <typename Winding>
Agreement agreement(const Winding& w, const TriangleMesh& mesh, const std::vector<glm::vec3>& points) {
  std::vector<double> errors;
  Agreement a;
  for (const glm::vec3& p : points) {
    const double exact = exactWinding(mesh, glm::dvec3(p)), fast = w.at(p);
    errors.push_back(std::abs(fast - exact));
    a.decisions_differ += (fast > 0.5) != (exact > 0.5);
  }
  std::sort(errors.begin(), errors.end());
  a.worst = errors.back();
  a.median = errors[errors.size() / 2];
  return a;
}

TEST(FastWindingNumber, AClosedMeshGetsTheExactIntegerEverywhere) {
  // No boundary, no caps: the grid's integer, corrected by the crossings inside a surface cell.
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 64, 32);
  const WindingNumber w(torus);
  EXPECT_EQ(w.capTriangles(), 0u);
  for (float offset : {0.0f, 1e-3f, 1e-2f}) {
    const Agreement a = agreement(w, torus, queryPoints(torus, offset, 2000, 11));
    EXPECT_LT(a.worst, 1e-6) << "offset " << offset;  // measured 7e-15: the exact sum's own rounding
    EXPECT_EQ(a.decisions_differ, 0);
  }
}

TEST(FastWindingNumber, AClosedSurfaceWrittenAsASoupNeedsNoCaps) {
  // Every triangle with its own copies of its corners (bit-identical positions): every edge is
  // used once by index, but the surface is closed, and its edges cancel by position.
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 32, 16);
  TriangleMesh soup;
  for (const glm::uvec3& t : torus.triangles) {
    const uint32_t base = static_cast<uint32_t>(soup.positions.size());
    for (int k = 0; k < 3; ++k) soup.positions.push_back(torus.positions[t[k]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  ASSERT_EQ(boundaryEdgeCount(soup), 3 * soup.triangles.size());
  const WindingNumber w(soup);
  EXPECT_EQ(w.capTriangles(), 0u);
  const Agreement a = agreement(w, soup, queryPoints(soup, 1e-2f, 1000, 12));
  EXPECT_LT(a.worst, 1e-6);
  EXPECT_EQ(a.decisions_differ, 0);
}

TEST(FastWindingNumber, TheTreeAloneToSecondOrderAgreesWithTheExactSum) {
  // Barill et al.'s tree over the whole mesh at beta = 2 (what WindingNumber evaluates the caps with).
  const TriangleMesh torus = makeTorus(1.0f, 0.4f, 64, 32);
  const WindingTree tree(torus.positions, torus.triangles);
  const Agreement anywhere = agreement(tree, torus, queryPoints(torus, 0.0f, 1000, 7));
  const Agreement near = agreement(tree, torus, queryPoints(torus, 1e-2f, 1000, 8));
  // First order measured 0.069 worst anywhere; the second order term: 0.024 anywhere (median
  // 0.0037), 0.029 at 1 % of the diagonal from the surface.
  EXPECT_LT(anywhere.worst, 0.03);
  EXPECT_LT(near.worst, 0.035);
  EXPECT_LT(anywhere.median, 5e-3);
}

TEST(FastWindingNumber, OpenShapesAgreeWithTheExactSumNearAndFar) {
  const TriangleMesh shapes[] = {openBox(), test::windowedBox(0.5f, 45.0f), test::windowedBox(0.8f, 10.0f)};
  for (size_t s = 0; s < std::size(shapes); ++s) {
    const TriangleMesh& mesh = shapes[s];
    const WindingNumber w(mesh);
    EXPECT_GT(w.capTriangles(), 0u);
    for (float offset : {0.0f, 1e-3f, 1e-2f, 1e-1f}) {
      const Agreement a = agreement(w, mesh, queryPoints(mesh, offset, 1500, uint32_t(20 + s)));
      // Measured 0.0045-0.0048 worst (the caps' tree), medians 1e-5 .. 4e-5 (the interpolation).
      EXPECT_LT(a.worst, 0.006) << "shape " << s << ", offset " << offset;
      EXPECT_LT(a.median, 1e-4) << "shape " << s << ", offset " << offset;
      EXPECT_EQ(a.decisions_differ, 0) << "shape " << s << ", offset " << offset;
    }
    // Far away the whole open mesh is a small dipole.
    for (const glm::vec3 p : {glm::vec3(20, 3, -4), glm::vec3(-50, 0, 0), glm::vec3(0, 0, 400)})
      EXPECT_NEAR(w.at(p), exactWinding(mesh, glm::dvec3(p)), 1e-4);
  }
}

TEST(FastWindingNumber, TheElephantWithHolesAgreesWithTheExactSum) {
  // 106 holes, 1353 boundary edges (the corpus, baker/mesh_corpus.h).
  const TriangleMesh mesh = loadMesh(corpusMeshPath("elephant-with-holes", defaultCorpusCache()));
  const WindingNumber w(mesh);
  const WindingTree tree(mesh.positions, mesh.triangles);
  for (float offset : {0.0f, 2e-3f, 2e-2f}) {
    const std::vector<glm::vec3> points = queryPoints(mesh, offset, 600, 31);
    const Agreement fast = agreement(w, mesh, points), by_tree = agreement(tree, mesh, points);
    SCOPED_TRACE(testing::Message() << "offset " << offset << ": fast worst " << fast.worst << " median " << fast.median
                                    << " differ " << fast.decisions_differ << "; tree worst " << by_tree.worst
                                    << " median " << by_tree.median << " differ " << by_tree.decisions_differ);
    // Measured worst 0.0036 / 0.019 / 0.0065 (anywhere, 0.2 %, 2 % of the diagonal from the
    // surface), medians 2e-4 .. 8e-4, no decision unlike the exact sum's; the tree over the whole
    // mesh alone: worst 0.017, medians 1e-3 .. 3e-3.
    EXPECT_LT(fast.worst, 0.025);
    EXPECT_LT(fast.median, 1.5e-3);
    EXPECT_EQ(fast.decisions_differ, 0);
  }
}

}  // namespace
}  // namespace boxcast
