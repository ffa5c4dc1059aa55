// The GPU's leap over empty space before the planar search (shaders/shared/planar_leap.h), run on
// the CPU over real meshes. The GPU's search starts at the sample the leap returns, so the search
// is unchanged exactly when every sample the leap passes over is one the search would have found
// outside, and the bracket's outside end it hands on is the sample the search would have taken
// there. Both are checked here, on corpus meshes baked as the runtime bakes them, for the default
// (texel) step counts and for Risser's fixed 10, through still textures and through the tiles of
// an animation atlas, with the same pyramid the GPU reads (its mip levels 1..). A last check holds
// the leap to the share of samples it saves, so that a leap that stopped leaping fails too.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "baker/planar_bake.h"
#include "raycast.h"
#include "render_compare.h"
#include "demo_scenes/split_mix.h"

namespace boxcast {
namespace {

constexpr uint64_t kSeed = 0x1ea9f00dull;

struct Random : SplitMix64 {
  float unit() { return float(uniform(0.0, 1.0)); }
  glm::vec3 inUnitBox() { return {unit(), unit(), unit()}; }
};

// 2 x 2 copies of a texture, as an animation atlas of four frames without gutters: filtering at
// a tile's edge reads its neighbour, which the atlas's own pyramid bounds too.
std::vector<glm::vec4> atlasOf(const std::vector<glm::vec4>& tile, int resolution) {
  const int side = 2 * resolution;
  std::vector<glm::vec4> atlas(size_t(side) * size_t(side));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      atlas[size_t(j) * size_t(side) + size_t(i)] = tile[size_t(j % resolution) * size_t(resolution) + size_t(i % resolution)];
  return atlas;
}

struct LeapCounts {
  long rays = 0;
  long samples_before = 0;  // samples the search takes before its first inside one, without the leap
  long leapt = 0;           // of those, the ones the leap passes over
  long false_leaps = 0;     // samples passed over that the search finds inside
  long wrong_ends = 0;      // outside ends (t, g) that differ from the search's at that sample
};

// Random segments through the box (from a face or from inside), in layer space, each searched as
// the closed search samples it, n samples from a to b. With `from_sphere` the leap starts at a
// random point before the search's first inside sample, as the compute passes start it where the
// ray enters the volume's sphere (everything before is outside).
LeapCounts leapOver(const shader::LayerTexture& tex, const shader::LayerPyramid& pyramid, glm::vec4 tile,
                    bool texel_count, bool from_sphere, uint64_t seed, int rays) {
  Random rng{{seed}};
  LeapCounts c;
  for (int r = 0; r < rays; ++r) {
    glm::vec3 a = rng.inUnitBox(), b = rng.inUnitBox();
    // Most rays start on a face, as the box pass's do.
    if (r % 4 != 0) a[int(rng.next() % 3)] = (rng.next() & 1) ? 1.0f : 0.0f;
    if (glm::length(b - a) < 1e-3f) continue;
    const int n = texel_count ? shader::planarSearchSteps(tex, tile, a, b, shader::kSearchTexelSecant, 10, 0.0f,
                                                          glm::vec3(1.0f))
                              : 10;
    int before = 0;  // the search's samples before its first inside one
    while (before <= n) {
      const glm::vec3 p = glm::mix(a, b, float(before) / float(n));
      if (shader::insideMargin(shader::planarLayersAt(tex, tile, p), p.z) >= 0.0f) break;
      ++before;
    }
    const float t_sure = from_sphere ? rng.inUnitBox().x * float(before) / float(n) : 0.0f;
    float t_out = -1.0f, g_out = 1.0f;
    const int first = shader::leapPlanarSamples(tex, pyramid, tile, a, b, n, glm::vec2(t_sure, 2.0f), t_out, g_out);
    ++c.rays;
    c.samples_before += before;
    c.leapt += std::max(0, first - 1);  // the sample before `first` is fetched for the bracket
    if (first > before) c.false_leaps += first - before;
    if (first > 0) {
      const float t = float(first - 1) / float(n);
      const glm::vec3 p = glm::mix(a, b, t);
      const float g = shader::insideMargin(shader::planarLayersAt(tex, tile, p), p.z);
      if (t_out != t || g_out != g) ++c.wrong_ends;
    }
  }
  return c;
}

TEST(PlanarLeap, PassesOverOnlySamplesTheSearchFindsOutsideOnRealMeshes) {
  struct Case {
    const char* mesh;
    int resolution;
  };
  // The armadillo (fingers, ears), the camel (thin legs; 8 layers, two textures), the elephant with
  // holes (caps), and the dragon's scales at the asteroids' resolution.
  const Case cases[] = {{"armadillo", 256}, {"camel", 256}, {"elephant-with-holes", 256}, {"ChineseDragon-10kv", 128}};
  long all_before = 0, all_leapt = 0;
  for (const Case& k : cases) {
    const TriangleMesh mesh = loadMesh(corpusMeshPath(k.mesh, BOXCAST_CORPUS_CACHE));
    PlanarBakeSettings settings;
    settings.resolution = k.resolution;
    settings.layers = std::string(k.mesh) == "camel" ? 8 : 4;
    const PlanarBakeResult bake = bakePlanar(mesh, settings);
    for (int first = 0; first < bake.layers.layer_count; first += 4) {
      const std::vector<glm::vec4> texels = test::halfTexels(bake.layers, first);
      const std::vector<glm::vec4> atlas = atlasOf(texels, k.resolution);
      const shader::LayerTexture still{k.resolution, k.resolution, texels.data()};
      const shader::LayerTexture tiles{2 * k.resolution, 2 * k.resolution, atlas.data()};
      const shader::LayerPyramid still_pyramid = shader::buildLayerPyramid(still);
      const shader::LayerPyramid tiles_pyramid = shader::buildLayerPyramid(tiles);
      for (int variant = 0; variant < 6; ++variant) {
        const bool texel_count = variant % 2 == 0;
        const bool animated = variant == 2 || variant == 3;
        const bool from_sphere = variant >= 4;
        // Frame 3 of 4: the atlas's lower right tile.
        const glm::vec4 tile = animated ? glm::vec4(0.5f, 0.5f, 0.5f, 0.5f) : glm::vec4(1, 1, 0, 0);
        const LeapCounts c = leapOver(animated ? tiles : still, animated ? tiles_pyramid : still_pyramid, tile,
                                      texel_count, from_sphere, kSeed + uint64_t(variant), 20000);
        std::printf("%-20s layers %d-%d %-8s %-6s %-11s rays %ld: samples before the hit %ld, leapt %ld (%.3f)\n",
                    k.mesh, first, first + 3, animated ? "atlas" : "still", texel_count ? "texel" : "10",
                    from_sphere ? "from inside" : "from a", c.rays, c.samples_before, c.leapt,
                    double(c.leapt) / double(std::max(1L, c.samples_before)));
        EXPECT_EQ(c.false_leaps, 0) << k.mesh << " variant " << variant;
        EXPECT_EQ(c.wrong_ends, 0) << k.mesh << " variant " << variant;
        if (texel_count && !from_sphere) {
          all_before += c.samples_before;
          all_leapt += c.leapt;
        }
      }
    }
  }
  // What the leap saves at the default step count, over every case (measured 0.192 with kLeapCells
  // = 8; random rays, many of which miss, leap 8 cells at the most).
  const double share = double(all_leapt) / double(all_before);
  std::printf("texel step counts: the leap passes over %.3f of the samples before the hit\n", share);
  EXPECT_GE(share, 0.18);
}

}  // namespace
}  // namespace boxcast
