// Real meshes look like their meshes. The corpus (baker/mesh_corpus.h: armadillo, a dragon, a camel,
// an elephant, homer, a cactus, a knot, a man, from Debian's libcgal-demo; plus our asteroid) is
// baked with the default settings and drawn with the default search, planar and cube map, and held
// to the mesh rasterised with the same camera:
//
//   * one object, from the 14 directions (6 axes, 8 diagonals), at 256 x 256: the path of a few
//     instances (gl_FragDepth);
//   * a crowd of 64 of them in a 4 x 4 x 4 block, from 6 directions: the nearest-hit pass, each
//     instance a few dozen pixels across, so the search's screen bound is what spaces its samples.
//
// Per view: silhouette IoU, holes (mesh pixels the impostor misses away from the 1-pixel silhouette
// band: a lost leg, ear or horn) and the median depth error over the box diagonal. Every case is
// held to the bar (IoU >= 0.97, holes <= 1 %, median depth <= 0.5 %). Halving the default's samples
// fails these tests (TESTING.md).
//
// The open meshes (baker/mesh_corpus.h) are drawn too, held to the same bar: inside by the
// generalized winding number, which closes each hole with a cap that the search passes through
// (raycast.h, "Caps"), so that through two holes that line up the impostor shows the background,
// as the mesh does. elephant-with-holes (106 holes, 1353 boundary edges) meets it only once the bake
// has grown to 512 planar and 384 cube-map texels: its holes' rims are placed to a texel.
//
// The bake report must measure what the renderer draws: its worst-view IoU (the same views, the
// same search, on the CPU) agrees with the GPU's within 0.01.
#include <algorithm>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "baker/bake_report.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "demo_scenes/asteroid.h"
#include "render_compare.h"
#include "runtime/visibility.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kImageSide = 256;
// The bar (kIouBar, kHoleBar, kDepthErrorBar) is the bake's own, core/accuracy_bar.h: the report and
// this test hold packs to the same one.

fs::path corpusCache() { return BOXCAST_CORPUS_CACHE; }

TriangleMesh corpusMesh(const std::string& name) {
  if (name == "asteroid") return makeAsteroid(7, 5);
  return loadMesh(corpusMeshPath(name, corpusCache()));
}

struct ViewFigures {
  double iou_min = 1.0, holes_max = 0.0, depth_max = 0.0;  // worst views; depth over the diagonal
};

void add(ViewFigures& f, const ImageComparison& c, double diagonal) {
  f.iou_min = std::min(f.iou_min, c.iou);
  f.holes_max = std::max(f.holes_max, c.hole_fraction);
  f.depth_max = std::max(f.depth_max, c.median_depth_error / diagonal);
}

void expectWithin(const ViewFigures& f, const std::string& key) {
  SCOPED_TRACE(key);
  EXPECT_GE(f.iou_min, kIouBar);
  EXPECT_LE(f.holes_max, kHoleBar);
  EXPECT_LE(f.depth_max, kDepthErrorBar);
}

class RealMeshes : public ::testing::TestWithParam<std::tuple<std::string, Representation>> {};

TEST_P(RealMeshes, LookLikeTheirMeshFromEveryViewAloneAndInACrowd) {
  const auto& [name, representation] = GetParam();
  const char* rep = representation == Representation::cube ? "cube" : "planar";
  const TriangleMesh mesh = corpusMesh(name);
  BakeSettings settings;  // the defaults, but one representation per case
  settings.bake_planar = representation == Representation::planar;
  settings.bake_cube = representation == Representation::cube;
  const auto dir = scratchFolder("real_" + name + "_" + rep);
  const Pack pack = bakePackFromMesh(mesh, name, dir / "pack", settings);
  const Box box = pack.manifest.box;
  const float diagonal = box.diagonal();

  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, kImageSide, kImageSide);
  EXPECT_EQ(renderer.variant().search, kDefaultSearch);
  renderer.addPack(pack, glm::vec3(1.0f), representation);
  const uint32_t mesh_index = renderer.addMesh(mesh);

  // One object.
  ViewFigures one;
  for (const glm::vec3& view : fourteenViewDirections()) {
    const RenderedView impostor = renderImpostorView(renderer, box, view);
    const RenderedView truth = renderMeshView(renderer, box, view, mesh_index);
    EXPECT_FALSE(renderer.nearestHitLastFrame());
    add(one, compareImages(impostor.color, impostor.depth, truth.color, truth.depth), diagonal);
  }

  // A crowd of 64, each rotated its own way, drawn through the nearest-hit pass.
  const float spacing = 1.05f * std::max({box.size().x, box.size().y, box.size().z});
  std::vector<shader::InstanceData> crowd;
  std::vector<MeshDraw> crowd_meshes;
  for (int i = 0; i < 64; ++i) {
    const glm::vec3 at = spacing * (glm::vec3(float(i % 4), float(i / 4 % 4), float(i / 16)) - 1.5f) - box.centre();
    const glm::quat q = glm::angleAxis(0.7f * float(i), glm::normalize(glm::vec3(1.0f, float(i % 3), 0.5f)));
    crowd.push_back({glm::vec4(at, 0.0f), glm::vec4(q.x, q.y, q.z, q.w), glm::vec4(1, 1, 1, 0)});
    crowd_meshes.push_back({mesh_index, glm::translate(glm::mat4(1.0f), at) * glm::mat4_cast(q), glm::vec3(0.75f)});
  }
  const Box block{glm::vec3(-2.0f * spacing), glm::vec3(2.0f * spacing)};
  ViewFigures many;
  VisibilityScratch scratch;
  const std::vector<float> radii = renderer.packRadii();
  for (const glm::vec3& view : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1), glm::vec3(-1, 1, 1),
                                glm::vec3(1, -1, 1), glm::vec3(1, 1, -1)}) {
    FrameInput frame;
    frame.camera = cameraFor(block, view);
    VisibleSet visible;
    const float aspect = 1.0f;
    cullAndSortFrontToBack(crowd, radii, frame.camera.view(), frame.camera.projection(aspect) * frame.camera.view(),
                           visible, scratch);
    ASSERT_EQ(visible.instances.size(), 64u);
    frame.impostors = &visible;
    renderer.render(frame);
    EXPECT_TRUE(renderer.nearestHitLastFrame()) << "64 instances take the nearest-hit pass";
    const ColorImage color = renderer.readColor();
    const std::vector<float> depth = renderer.readViewDepth();
    FrameInput truth;
    truth.camera = frame.camera;
    truth.meshes = crowd_meshes;
    renderer.render(truth);
    add(many, compareImages(color, depth, renderer.readColor(), renderer.readViewDepth()), diagonal);
  }

  const RepresentationReport& report = pack.manifest.report.at(0);
  std::printf("%-20s %-6s one: IoU %.4f holes %.4f depth %.5f | crowd: IoU %.4f holes %.4f depth %.5f | report: IoU "
              "%.4f holes %.4f depth %.5f\n",
              name.c_str(), rep, one.iou_min, one.holes_max, one.depth_max, many.iou_min, many.holes_max,
              many.depth_max, report.silhouette_iou, report.hole_fraction, report.median_depth_error);
  expectWithin(one, name + "/" + rep + "/one");
  expectWithin(many, name + "/" + rep + "/crowd");
  EXPECT_NEAR(report.silhouette_iou, one.iou_min, 0.01) << "the bake report measures what the renderer draws";
  EXPECT_EQ(ctx.validationErrors(), 0u);
  fs::remove_all(dir);
}

// `auto` draws the representation its bake report measures better (core/accuracy_bar.h): on every
// closed corpus mesh baked both ways with the defaults, that one meets the bar (homer's cube map does
// not), and on some of them it is the cube map (knot1 and the dragon measure better as cube maps).
TEST(RealMeshesAuto, DrawsTheRepresentationThatMeasuresBetter) {
  ContextOptions options;
  options.validation = true;
  VulkanContext ctx(options);
  Renderer renderer(ctx, 64, 64);
  std::vector<std::string> cube_drawn;
  for (const std::string& name : corpusMeshes()) {
    SCOPED_TRACE(name);
    const auto dir = scratchFolder("real_auto_" + name);
    const Pack pack = bakePackFromMesh(corpusMesh(name), name, dir / "pack", BakeSettings{});
    ASSERT_EQ(pack.manifest.report.size(), 2u);
    const RepresentationReport& planar = pack.manifest.report[0];
    const RepresentationReport& cube = pack.manifest.report[1];
    const bool drawn_cube = renderer.pack(renderer.addPack(pack, glm::vec3(1.0f), Representation::automatic)).cube;
    const RepresentationReport& drawn = drawn_cube ? cube : planar;
    const RepresentationReport& other = drawn_cube ? planar : cube;
    EXPECT_TRUE(meetsAccuracyBar(drawn)) << (drawn_cube ? "cube" : "planar") << " IoU " << drawn.silhouette_iou;
    if (meetsAccuracyBar(other)) {
      EXPECT_GE(drawn.silhouette_iou, other.silhouette_iou - kRepresentationTie);
    }
    if (drawn_cube) cube_drawn.push_back(name);
    fs::remove_all(dir);
  }
  EXPECT_GE(cube_drawn.size(), 1u) << "no corpus mesh measured better as a cube map";
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

std::vector<std::string> corpusAndAsteroid() {
  std::vector<std::string> names = corpusMeshes();
  names.push_back("asteroid");
  for (const std::string& open : openCorpusMeshes()) names.push_back(open);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Corpus, RealMeshes,
                         ::testing::Combine(::testing::ValuesIn(corpusAndAsteroid()),
                                            ::testing::Values(Representation::planar, Representation::cube)),
                         [](const auto& test_info) {
                           std::string n = std::get<0>(test_info.param) +
                                           (std::get<1>(test_info.param) == Representation::cube ? "_cube" : "_planar");
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace boxcast::test
