// The volume sphere (core/volume_sphere.h), the tiled pass's proxy: a ray that misses it is not
// marched, so it must hold every point the search can find inside, as the GPU samples the layers
// (half floats, filtered between texels). Checked on corpus meshes baked as the runtime bakes them,
// planar (4 and 8 layers, an open mesh's caps) and cube map: random points in the box, and along
// rays out from the centre the farthest point found inside. The farthest also holds the sphere
// tight, so that a sphere grown to the box fails too.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "animation.h"
#include "baker/animation_atlas.h"
#include "baker/cube_bake.h"
#include "baker/deform.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "baker/planar_bake.h"
#include "core/volume_sphere.h"
#include "cube_raycast.h"
#include "demo_scenes/split_mix.h"
#include "raycast.h"
#include "render_compare.h"

namespace boxcast {
namespace {

struct Reach {
  long inside = 0;        // points found inside
  long outside_sphere = 0;  // of them, beyond the sphere
  float farthest = 0.0f;  // the farthest inside point's distance from the centre, over the radius
};

// Points of the box (box coordinates) inside by `inside_at`, tested against `sphere` (model units).
template <class Inside>
Reach reachOf(const Box& box, const VolumeSphere& sphere, Inside inside_at) {
  Reach r;
  auto visit = [&](const glm::vec3& q) {
    if (!inside_at(q)) return false;
    ++r.inside;
    const float d = glm::length(box.min + q * box.size() - sphere.centre) / sphere.radius;
    r.outside_sphere += d > 1.0f;
    r.farthest = std::max(r.farthest, d);
    return true;
  };
  SplitMix64 rng{0x5fe7e5ull};
  auto unit = [&] { return float(rng.uniform(0.0, 1.0)); };
  for (int i = 0; i < 200000; ++i) visit({unit(), unit(), unit()});
  // Out from the centre in random directions, in fine steps to the box's face.
  const glm::vec3 c = box.toUnit(sphere.centre);
  for (int i = 0; i < 4000; ++i) {
    glm::vec3 d(unit() - 0.5f, unit() - 0.5f, unit() - 0.5f);
    if (glm::length(d) < 1e-3f) continue;
    d = glm::normalize(d);
    for (float t = 0.0f; t < 2.0f; t += 1.0f / 2048.0f) {
      const glm::vec3 q = c + t * d;
      if (glm::any(glm::lessThan(q, glm::vec3(0.0f))) || glm::any(glm::greaterThan(q, glm::vec3(1.0f)))) break;
      visit(q);
    }
  }
  return r;
}

TEST(VolumeSphere, HoldsEveryPointThePlanarSearchFindsInsideOnRealMeshes) {
  struct Case {
    const char* mesh;
    int resolution;
    int layers;
  };
  const Case cases[] = {{"armadillo", 256, 4}, {"camel", 256, 8}, {"elephant-with-holes", 256, 4}, {"ChineseDragon-10kv", 128, 4}};
  for (const Case& k : cases) {
    const TriangleMesh mesh = loadMesh(corpusMeshPath(k.mesh, BOXCAST_CORPUS_CACHE));
    PlanarBakeSettings settings;
    settings.resolution = k.resolution;
    settings.layers = k.layers;
    const PlanarBakeResult bake = bakePlanar(mesh, settings);
    const VolumeSphere sphere = planarVolumeSphere(bake.layers, bake.box);
    std::vector<std::vector<glm::vec4>> texels;
    std::vector<shader::LayerTexture> textures;
    for (int first = 0; first < bake.layers.layer_count; first += 4) texels.push_back(test::halfTexels(bake.layers, first));
    for (const auto& t : texels) textures.push_back({k.resolution, k.resolution, t.data()});
    const glm::vec4 still(1.0f, 1.0f, 0.0f, 0.0f);
    const Reach r = reachOf(bake.box, sphere, [&](const glm::vec3& q) {
      const glm::vec3 s = shader::toLayerSpace(q, bake.layers.axis);
      for (const shader::LayerTexture& tex : textures)
        if (shader::insideMargin(shader::planarLayersAt(tex, still, s), s.z) >= 0.0f) return true;
      return false;
    });
    const float box_radius = 0.5f * bake.box.diagonal();
    std::printf("%s planar: radius %.4f of the box's %.4f, %ld inside, farthest at %.4f of the radius\n", k.mesh,
                sphere.radius, box_radius, r.inside, r.farthest);
    EXPECT_GT(r.inside, 10000) << k.mesh;
    EXPECT_EQ(r.outside_sphere, 0) << k.mesh;
    EXPECT_GT(r.farthest, 0.96f) << k.mesh << ": the sphere should be tight";
    EXPECT_LT(sphere.radius, box_radius) << k.mesh;
  }
}

// An animated pack's atlas: the sphere holds every frame (each read through its own tile, as the
// shader reads it), and stays tighter than the box that bounds them all.
TEST(VolumeSphere, HoldsEveryFrameOfAnAnimationAtlas) {
  const TriangleMesh rest = loadMesh(corpusMeshPath("armadillo", BOXCAST_CORPUS_CACHE));
  constexpr int kFrames = 4, kResolution = 96;
  std::vector<TriangleMesh> frames;
  Box bounds = rest.bounds();
  for (int f = 0; f < kFrames; ++f) {
    frames.push_back(deformFrame(rest, Deformation::kFlap, f, kFrames));  // the limbs swing far
    const Box b = frames.back().bounds();
    bounds = {glm::min(bounds.min, b.min), glm::max(bounds.max, b.max)};
  }
  PlanarBakeSettings settings;
  settings.resolution = kResolution;
  const Box box = paddedBounds(bounds, kResolution);
  std::vector<PlanarLayers> tiles;
  for (const TriangleMesh& f : frames) tiles.push_back(bakePlanarInBox(f, settings, box).layers);
  std::vector<const PlanarLayers*> tile_ptrs;
  for (const PlanarLayers& t : tiles) tile_ptrs.push_back(&t);
  const TileGrid grid = tileGridFor(kFrames, kResolution);
  const PlanarLayers atlas = packAtlas(tile_ptrs, grid);
  const VolumeSphere sphere = planarVolumeSphere(atlas, box, &grid);
  const std::vector<glm::vec4> texels = test::halfTexels(atlas);
  const shader::LayerTexture tex{atlas.resolution, atlas.resolution, texels.data()};
  float farthest = 0.0f;
  for (int f = 0; f < kFrames; ++f) {
    const glm::vec4 tile = shader::animationTileTransform(f, grid.columns, float(grid.tile_resolution), float(grid.gutter));
    const Reach r = reachOf(box, sphere, [&](const glm::vec3& q) {
      const glm::vec3 s = shader::toLayerSpace(q, atlas.axis);
      return shader::insideMargin(shader::planarLayersAt(tex, tile, s), s.z) >= 0.0f;
    });
    EXPECT_GT(r.inside, 10000) << "frame " << f;
    EXPECT_EQ(r.outside_sphere, 0) << "frame " << f;
    farthest = std::max(farthest, r.farthest);
  }
  std::printf("armadillo flapping, %d frames: radius %.4f of the box's %.4f, farthest at %.4f of the radius\n", kFrames,
              sphere.radius, 0.5f * box.diagonal(), farthest);
  EXPECT_GT(farthest, 0.95f) << "the sphere should be tight (two texels of slack at 96 texels)";
  EXPECT_LT(sphere.radius, 0.5f * box.diagonal());
}

TEST(VolumeSphere, HoldsEveryPointTheCubeSearchFindsInsideOnRealMeshes) {
  for (const char* name : {"armadillo", "homer"}) {
    const TriangleMesh mesh = loadMesh(corpusMeshPath(name, BOXCAST_CORPUS_CACHE));
    PlanarBakeSettings planar;
    planar.resolution = 64;
    const PlanarBakeResult box_bake = bakePlanar(mesh, planar);
    CubeBakeSettings settings;
    settings.resolution = 128;
    const CubeBakeResult bake = bakeCube(mesh, settings, box_bake.box);
    const VolumeSphere sphere = cubeVolumeSphere(bake.cube);
    std::vector<std::vector<glm::vec4>> faces;
    shader::CubeLayerTexture tex;
    for (int f = 0; f < 6; ++f) faces.push_back(test::halfTexels(bake.cube.faces[size_t(f)]));
    for (int f = 0; f < 6; ++f) tex.faces[f] = {bake.cube.resolution, bake.cube.resolution, faces[size_t(f)].data()};
    const Box& box = box_bake.box;
    const glm::vec4 still(1.0f, 1.0f, 0.0f, 0.0f);
    const Reach r = reachOf(box, sphere, [&](const glm::vec3& q) {
      return shader::insideCube(tex, still, (box.min + q * box.size() - bake.cube.centre) / bake.cube.radius);
    });
    std::printf("%s cube: radius %.4f of the box's %.4f, %ld inside, farthest at %.4f of the radius\n", name,
                sphere.radius, 0.5f * box.diagonal(), r.inside, r.farthest);
    EXPECT_GT(r.inside, 10000) << name;
    EXPECT_EQ(r.outside_sphere, 0) << name;
    EXPECT_GT(r.farthest, 0.99f) << name << ": the sphere should be tight";
  }
}

}  // namespace
}  // namespace boxcast
