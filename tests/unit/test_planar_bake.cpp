// Planar bakes of shapes with analytic answers: sphere depths and normals, torus intervals,
// cube faces, the silhouette dilation, auto axis choice, the shapes themselves, and the CPU
// sampler's shortcut through empty texels.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "mesh_checks.h"
#include "split_mix.h"

#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "shaders/shared/cpu_layer_texture.h"
#include "raycast.h"

namespace boxcast {
namespace {

using test::signedVolume;

// Closed and consistently wound: every directed edge appears once and its reverse once.
bool isClosedAndConsistent(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : edges)
    if (count != 1 || edges.count({edge.second, edge.first}) == 0 || edges.at({edge.second, edge.first}) != 1)
      return false;
  return true;
}

// Model-space centre of texel (i, j) on the two axes across the bake direction.
glm::vec2 texelCentre(const PlanarBakeResult& bake, int i, int j) {
  const int axis = bake.layers.axis, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const float r = static_cast<float>(bake.layers.resolution);
  return {bake.box.min[a1] + (static_cast<float>(i) + 0.5f) / r * bake.box.size()[a1],
          bake.box.min[a2] + (static_cast<float>(j) + 0.5f) / r * bake.box.size()[a2]};
}

float boxDepth(const PlanarBakeResult& bake, float coordinate) {
  const int axis = bake.layers.axis;
  return (coordinate - bake.box.min[axis]) / bake.box.size()[axis];
}

bool pairEmpty(const PlanarLayers& layers, int i, int j, int pair) {
  return layers.depth[layers.index(i, j, 2 * pair)] > layers.depth[layers.index(i, j, 2 * pair + 1)];
}

PlanarBakeResult bake(const TriangleMesh& mesh, int resolution, int axis) {
  PlanarBakeSettings settings;
  settings.resolution = resolution;
  settings.axis = axis;
  return bakePlanar(mesh, settings);
}

std::vector<glm::vec4> rgbaTexels(const PlanarLayers& layers) {
  std::vector<glm::vec4> texels;
  for (size_t t = 0; t < layers.depth.size(); t += 4)
    texels.emplace_back(layers.depth[t], layers.depth[t + 1], layers.depth[t + 2], layers.depth[t + 3]);
  return texels;
}

TEST(Shapes, AreClosedOutwardAndCloseToAnalyticVolume) {
  const float pi = 3.14159265f;
  const TriangleMesh sphere = makeSphere(1.5f, 64);
  EXPECT_TRUE(isClosedAndConsistent(sphere));
  EXPECT_NEAR(signedVolume(sphere), 4.0 / 3.0 * pi * 1.5 * 1.5 * 1.5, 0.01 * 14.14);
  const TriangleMesh cube = makeCube(2.0f);
  EXPECT_TRUE(isClosedAndConsistent(cube));
  EXPECT_NEAR(signedVolume(cube), 8.0, 1e-5);
  const TriangleMesh torus = makeTorus(1.0f, 0.25f, 64, 32);
  EXPECT_TRUE(isClosedAndConsistent(torus));
  EXPECT_NEAR(signedVolume(torus), 2.0 * pi * pi * 1.0 * 0.25 * 0.25, 0.01 * 1.234);
}

TEST(Shapes, SphereNormalsAreSmoothAndCubeNormalsFlat) {
  // Smooth: every corner at a vertex has the same normal, close to the radial direction (a flat
  // face normal of this 16-segment sphere would be up to ~16 degrees off).
  const TriangleMesh sphere = makeSphere(2.0f, 16);
  std::map<uint32_t, glm::vec3> vertex_normal;
  for (size_t t = 0; t < sphere.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = sphere.triangles[t][k];
      const glm::vec3 n = sphere.corner_normals[3 * t + k];
      EXPECT_GT(glm::dot(n, glm::normalize(sphere.positions[v])), 0.995f);
      const auto [it, first] = vertex_normal.emplace(v, n);
      if (!first) {
        EXPECT_GT(glm::dot(it->second, n), 0.99999f);
      }
    }
  const TriangleMesh cube = makeCube(1.0f);
  for (size_t t = 0; t < cube.triangles.size(); ++t) {
    const glm::uvec3 tri = cube.triangles[t];
    const glm::vec3 face = glm::normalize(glm::cross(cube.positions[tri.y] - cube.positions[tri.x],
                                                     cube.positions[tri.z] - cube.positions[tri.x]));
    for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(cube.corner_normals[3 * t + k], face), 0.99999f);
  }
}

TEST(PaddedBox, PadsEverySideByAtLeastTwoAndAHalfTexels) {
  const TriangleMesh cube = makeCube(2.0f);
  const Box box = paddedBox(cube, 64);
  const float texel = box.size().x / 64.0f;
  EXPECT_NEAR(-1.0f - box.min.x, 2.5f * texel, 1e-5f);
  EXPECT_EQ(box.size(), glm::vec3(box.size().x));
  const Box coarse = paddedBox(cube, 512);
  EXPECT_NEAR(coarse.max.z - 1.0f, 0.02f, 1e-6f);  // 1% of the largest extent wins at high resolution
}

TEST(PlanarBake, SphereDepthsAndNormalsMatchAnalyticSurface) {
  const float radius = 1.0f;
  const PlanarBakeResult result = bake(makeSphere(radius, 128), 128, 2);
  const PlanarLayers& layers = result.layers;
  ASSERT_EQ(layers.axis, 2);
  EXPECT_EQ(result.lost_surface_fraction, 0.0);
  EXPECT_EQ(result.max_depth_complexity, 2);
  int checked = 0;
  for (int j = 0; j < layers.resolution; ++j)
    for (int i = 0; i < layers.resolution; ++i) {
      const glm::vec2 p = texelCentre(result, i, j);
      const float rho = glm::length(p);
      EXPECT_TRUE(pairEmpty(layers, i, j, 1));
      if (rho > 1.02f * radius) {
        EXPECT_TRUE(pairEmpty(layers, i, j, 0)) << i << "," << j;
      }
      if (rho > 0.9f * radius) continue;
      ++checked;
      const float z = std::sqrt(radius * radius - rho * rho);
      EXPECT_NEAR(layers.depth[layers.index(i, j, 0)], boxDepth(result, -z), 1e-3f);
      EXPECT_NEAR(layers.depth[layers.index(i, j, 1)], boxDepth(result, z), 1e-3f);
      EXPECT_GT(glm::dot(layers.normal[layers.index(i, j, 0)], glm::vec3(p, -z) / radius), 0.999f);
      EXPECT_GT(glm::dot(layers.normal[layers.index(i, j, 1)], glm::vec3(p, z) / radius), 0.999f);
    }
  EXPECT_GT(checked, 8000);  // the disc of radius 0.9 covers ~ pi (0.9 * 128 / 2.1)^2 texels
}

TEST(PlanarBake, TorusAlongXHasTwoIntervalsThroughBothTubes) {
  const float major = 1.0f, minor = 0.3f;
  const PlanarBakeResult result = bake(makeTorus(major, minor, 128, 64), 96, 0);
  const PlanarLayers& layers = result.layers;
  EXPECT_EQ(result.max_depth_complexity, 4);
  EXPECT_EQ(result.lost_surface_fraction, 0.0);
  int checked = 0;
  for (int j = 0; j < layers.resolution; ++j)
    for (int i = 0; i < layers.resolution; ++i) {
      const glm::vec2 p = texelCentre(result, i, j);  // (y, z) for a bake along x
      if (std::abs(p.x) > 0.5f || std::abs(p.y) > 0.25f) continue;
      ++checked;
      // The line at (y, z) meets the tube where sqrt(x^2 + y^2) = major -+ sqrt(minor^2 - z^2).
      const float s = std::sqrt(minor * minor - p.y * p.y);
      const float inner = std::sqrt((major - s) * (major - s) - p.x * p.x);
      const float outer = std::sqrt((major + s) * (major + s) - p.x * p.x);
      const float expected[4] = {boxDepth(result, -outer), boxDepth(result, -inner), boxDepth(result, inner),
                                 boxDepth(result, outer)};
      for (int l = 0; l < 4; ++l) EXPECT_NEAR(layers.depth[layers.index(i, j, l)], expected[l], 2e-3f) << i << "," << j;
    }
  EXPECT_GT(checked, 100);
}

TEST(PlanarBake, CubeFillsItsIntervalWithFlatNormals) {
  const PlanarBakeResult result = bake(makeCube(1.0f), 32, 1);
  const PlanarLayers& layers = result.layers;
  int covered = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const glm::vec2 p = texelCentre(result, i, j);
      if (std::abs(p.x) > 0.49f || std::abs(p.y) > 0.49f) continue;
      ++covered;
      EXPECT_NEAR(layers.depth[layers.index(i, j, 0)], boxDepth(result, -0.5f), 1e-5f);
      EXPECT_NEAR(layers.depth[layers.index(i, j, 1)], boxDepth(result, 0.5f), 1e-5f);
      EXPECT_GT(glm::dot(layers.normal[layers.index(i, j, 0)], glm::vec3(0, -1, 0)), 0.9999f);
      EXPECT_GT(glm::dot(layers.normal[layers.index(i, j, 1)], glm::vec3(0, 1, 0)), 0.9999f);
      EXPECT_TRUE(pairEmpty(layers, i, j, 1));
    }
  EXPECT_GT(covered, 500);
}

TEST(PlanarBake, DilatedSilhouetteClosesHalfWayUnderBilinearFiltering) {
  const PlanarBakeResult result = bake(makeCube(1.0f), 32, 2);
  const PlanarLayers& layers = result.layers;
  const int j = 16;
  int edge = -1;  // last covered texel of row j
  for (int i = 0; i + 1 < 32; ++i)
    if (!pairEmpty(layers, i, j, 0) && pairEmpty(layers, i + 1, j, 0)) edge = i;
  ASSERT_GT(edge, 0);

  // The dilated neighbour mirrors the interval: (exit, entry), and copies the normals.
  const size_t in = layers.index(edge, j, 0), out = layers.index(edge + 1, j, 0);
  EXPECT_FLOAT_EQ(layers.depth[out], layers.depth[in + 1]);
  EXPECT_FLOAT_EQ(layers.depth[out + 1], layers.depth[in]);
  EXPECT_GT(glm::dot(layers.normal[out], layers.normal[in]), 0.9999f);

  const std::vector<glm::vec4> texels = rgbaTexels(layers);
  const shader::LayerTexture texture{32, 32, texels.data()};
  const float v = (static_cast<float>(j) + 0.5f) / 32.0f;
  const glm::vec4 halfway = shader::sampleLayers(texture, {static_cast<float>(edge + 1) / 32.0f, v});
  EXPECT_NEAR(halfway.x, halfway.y, 1e-6f);  // the interval closes exactly here
  const glm::vec4 inside = shader::sampleLayers(texture, {(static_cast<float>(edge) + 0.75f) / 32.0f, v});
  EXPECT_LT(inside.x, inside.y);
  const glm::vec4 outside = shader::sampleLayers(texture, {(static_cast<float>(edge) + 1.25f) / 32.0f, v});
  EXPECT_GT(outside.x, outside.y);

  // Far from the silhouette: (1, 0) and no normal.
  EXPECT_EQ(layers.depth[layers.index(edge + 3, j, 0)], 1.0f);
  EXPECT_EQ(layers.depth[layers.index(edge + 3, j, 1)], 0.0f);
  EXPECT_EQ(layers.normal[layers.index(edge + 3, j, 0)], glm::vec3(0.0f));
}

TEST(PlanarBake, DiagonalNeighboursDilateCorners) {
  const PlanarBakeResult result = bake(makeCube(1.0f), 32, 2);
  const PlanarLayers& layers = result.layers;
  int corner_i = -1, corner_j = -1;  // the covered texel with the largest i + j
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i)
      if (!pairEmpty(layers, i, j, 0) && i + j > corner_i + corner_j) corner_i = i, corner_j = j;
  const size_t in = layers.index(corner_i, corner_j, 0), diagonal = layers.index(corner_i + 1, corner_j + 1, 0);
  EXPECT_FLOAT_EQ(layers.depth[diagonal], layers.depth[in + 1]);
  EXPECT_FLOAT_EQ(layers.depth[diagonal + 1], layers.depth[in]);
}

// Three slabs stacked along z: rays along z cross 6 times (one interval lost with 4 layers),
// along x and y twice. z is the thinnest axis, but loses surface; y (2) beats x (4) on the tie.
TEST(PlanarBake, AutoAxisAvoidsLossThenPrefersTheThinnestAxis) {
  TriangleMesh slabs;
  for (int s = 0; s < 3; ++s) {
    const TriangleMesh cube = makeCube(1.0f);
    const auto base = static_cast<uint32_t>(slabs.positions.size());
    for (const glm::vec3& p : cube.positions)
      slabs.positions.push_back(p * glm::vec3(4.0f, 2.0f, 0.2f) + glm::vec3(0.0f, 0.0f, 0.4f * static_cast<float>(s)));
    for (const glm::uvec3& t : cube.triangles) slabs.triangles.push_back(t + base);
  }
  computeCornerNormals(slabs);

  const PlanarBakeResult automatic = bake(slabs, 64, -1);
  EXPECT_EQ(automatic.layers.axis, 1);
  EXPECT_EQ(automatic.lost_surface_fraction, 0.0);
  const PlanarBakeResult along_z = bake(slabs, 64, 2);
  EXPECT_EQ(along_z.max_depth_complexity, 6);
  EXPECT_NEAR(along_z.lost_surface_fraction, 1.0 / 3.0, 1e-9);  // every covered ray loses 2 of 6

  // A single long box loses nothing anywhere: the thinnest axis wins.
  TriangleMesh bar = makeCube(1.0f);
  for (glm::vec3& p : bar.positions) p *= glm::vec3(1.0f, 5.0f, 2.0f);
  computeCornerNormals(bar);
  EXPECT_EQ(bake(bar, 64, -1).layers.axis, 0);
}

TEST(PlanarBake, TorusAutoAxisLooksDownTheHole) {
  const PlanarBakeResult result = bake(makeTorus(1.0f, 0.3f, 48, 24), 64, -1);
  EXPECT_EQ(result.layers.axis, 2);
  EXPECT_EQ(result.max_depth_complexity, 2);
}

TEST(PlanarBake, RefusesBadSettings) {
  const TriangleMesh cube = makeCube(1.0f);
  PlanarBakeSettings odd;
  odd.layers = 3;
  EXPECT_THROW(bakePlanar(cube, odd), std::runtime_error);
  PlanarBakeSettings zero;
  zero.resolution = 0;
  EXPECT_THROW(bakePlanar(cube, zero), std::runtime_error);
}

TEST(PlanarBakeSettings, CanonicalText) {
  PlanarBakeSettings settings;
  EXPECT_EQ(settings.canonical(), "planar r=256 l=4 axis=auto");
  settings.axis = 0;
  settings.resolution = 64;
  EXPECT_EQ(settings.canonical(), "planar r=64 l=4 axis=x");
}

// The bake report's CPU sampler answers a fetch among four empty texels without filtering
// (LayerTexture::empty_cells). On a torus (a hole, empty space all round) every sample is
// bit-identical to full filtering, and the default search hits the same points on rays through the
// whole box.
TEST(PlanarBake, EmptyCellShortcutDecidesAsFullFiltering) {
  const PlanarBakeResult result = bake(makeTorus(1.0f, 0.3f, 48, 24), 64, 2);
  const std::vector<glm::vec4> texels = rgbaTexels(result.layers);
  const std::vector<unsigned char> cells = shader::emptyFilterCells(64, 64, texels.data());
  const shader::LayerTexture full{64, 64, texels.data()};
  const shader::LayerTexture shortcut{64, 64, texels.data(), cells.data()};
  size_t empty = 0, filtered = 0;
  test::SplitMix64 rng(7);
  for (int k = 0; k < 200000; ++k) {
    const glm::vec2 uv(static_cast<float>(rng.unit() * 1.02 - 0.01), static_cast<float>(rng.unit() * 1.02 - 0.01));
    const float d = static_cast<float>(rng.unit());
    const glm::vec4 a = shader::sampleLayers(full, uv), b = shader::sampleLayers(shortcut, uv);
    ASSERT_EQ(a, b) << uv.x << " " << uv.y;
    ASSERT_EQ(shader::insideMargin(a, d), shader::insideMargin(b, d));
    ++(b == shader::kEmptyLayerTexel ? empty : filtered);
  }
  EXPECT_GT(empty, 10000u) << "samples among empty texels";
  EXPECT_GT(filtered, 10000u);
  EXPECT_GT(std::count(cells.begin(), cells.end(), 1), static_cast<long>(cells.size() / 4)) << "the hole and the corners";
  int hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const glm::vec3 eye(rng.unit() * 4.0 - 1.5, rng.unit() * 4.0 - 1.5, -1.0 - rng.unit());
    const glm::vec3 back(rng.unit(), rng.unit(), 1.0f);
    const auto cast = [&](const shader::LayerTexture& tex) {
      return shader::castPlanarImpostorSearch(tex, shader::LayerPyramid{}, glm::vec4(1, 1, 0, 0), eye, back, 0.0f, 2,
                                              shader::kDefaultSearchMethod, shader::kDefaultSearchLinearSteps,
                                              shader::kDefaultSearchRefineSteps, 0.0f, glm::vec3(2.6f, 2.6f, 0.6f));
    };
    const shader::PlanarHit a = cast(full), b = cast(shortcut);
    ASSERT_EQ(a.hit, b.hit) << k;
    if (a.hit) {
      ++hits;
      EXPECT_EQ(a.t, b.t) << k;
    }
  }
  EXPECT_GT(hits, 2000) << "rays that reach the torus";
}

// The bake report's CPU march also skips samples that are sure to be outside (empty_distance,
// depth_bounds, block_bounds; raycast.h, skipEmptyPlanarSamples). It must take the search to the
// same hit, bit for bit: on two tori stacked along the bake axis (two layer pairs, a gap between
// them, a hole through both) and a thin plate, from rays in every direction, grazing ones included.
TEST(PlanarBake, SkippingSureOutsideSamplesKeepsEveryHit) {
  TriangleMesh mesh = makeTorus(1.0f, 0.3f, 48, 24);
  const TriangleMesh upper = makeTorus(0.8f, 0.15f, 40, 16);
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  for (const glm::vec3& p : upper.positions) mesh.positions.push_back(p + glm::vec3(0.0f, 0.0f, 0.7f));
  for (const glm::uvec3& t : upper.triangles) mesh.triangles.push_back(t + glm::uvec3(base));
  mesh.corner_normals.insert(mesh.corner_normals.end(), upper.corner_normals.begin(), upper.corner_normals.end());
  const PlanarBakeResult result = bake(mesh, 96, 2);
  const std::vector<glm::vec4> texels = rgbaTexels(result.layers);
  const std::vector<unsigned char> cells = shader::emptyFilterCells(96, 96, texels.data());
  const std::vector<unsigned char> distance = shader::emptyCellDistance(96, 96, cells);
  const std::vector<glm::vec4> bounds = shader::cellDepthBounds(96, 96, texels.data());
  const shader::LayerTexture full{96, 96, texels.data(), cells.data()};
  shader::LayerTexture skipping{96, 96, texels.data(), cells.data(), distance.data(), bounds.data()};
  const std::vector<glm::vec4> blocks = shader::blockDepthBounds(skipping, bounds);
  skipping.block_bounds = blocks.data();
  EXPECT_GT(std::count_if(distance.begin(), distance.end(), [](unsigned char d) { return d >= 8; }), 500)
      << "empty space wide enough to skip";
  test::SplitMix64 rng(11);
  int hits = 0;
  for (int k = 0; k < 40000; ++k) {
    // Eyes all round the box (its layer space is [0,1]^3), through random points of it; a quarter
    // of the rays nearly parallel to the texture plane (the long walks through empty space).
    const glm::vec3 target(rng.unit(), rng.unit(), rng.unit());
    glm::vec3 dir = glm::normalize(glm::vec3(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5));
    if (k % 4 == 0) dir.z *= 1e-3f;
    const glm::vec3 eye = target - 2.5f * glm::normalize(dir);
    const glm::vec3 back = target + 2.5f * glm::normalize(dir);
    const auto cast = [&](const shader::LayerTexture& tex) {
      return shader::castPlanarImpostorSearch(tex, shader::LayerPyramid{}, glm::vec4(1, 1, 0, 0), eye, back, 0.0f, 2,
                                              shader::kDefaultSearchMethod, shader::kDefaultSearchLinearSteps,
                                              shader::kDefaultSearchRefineSteps, 0.0f, glm::vec3(2.6f, 2.6f, 1.3f));
    };
    const shader::PlanarHit a = cast(full), b = cast(skipping);
    ASSERT_EQ(a.hit, b.hit) << k;
    if (a.hit) {
      ++hits;
      ASSERT_EQ(a.t, b.t) << k;
      ASSERT_EQ(a.layer, b.layer) << k;
    }
  }
  EXPECT_GT(hits, 8000) << "rays that reach the tori";
}

}  // namespace
}  // namespace boxcast
