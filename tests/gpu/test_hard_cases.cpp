// Hard views on lavapipe, validation on: exact axis views, grazing views along a face, the camera
// inside a box (outside and inside the object), and the near plane cutting through a box. For each
// the impostor image must have no NaN (depth NaN, or a covered pixel shaded pure black although
// the ambient term alone gives every lit or unlit pixel > 0) and no holes.
//
// A hole is a pixel the mesh (the ground truth, `render --mode mesh`) covers whose 3x3 neighbourhood
// has no impostor coverage: the impostor silhouette may differ from the mesh's by up to about one
// texel (the bake resolution here is 128 over a 128 px image, so a texel is about a pixel), so one
// pixel of slack at silhouettes is allowed, and no more.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"
#include "runtime/vk_context.h"

namespace boxcast::test {
namespace {

constexpr uint32_t kSize = 128;

struct Frame {
  ColorImage color;
  std::vector<float> depth;
};

struct ImageCheck {
  size_t mesh_pixels = 0, impostor_pixels = 0, holes = 0, nan_depth = 0, black = 0;
};

ImageCheck check(const Frame& impostor, const Frame& mesh) {
  ImageCheck r;
  auto covered = [&](const Frame& f, int x, int y) {
    if (x < 0 || y < 0 || x >= int(kSize) || y >= int(kSize)) return false;
    return f.color.rgba[(size_t(y) * kSize + x) * 4 + 3] > 0;
  };
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      const size_t p = size_t(y) * kSize + x;
      r.nan_depth += std::isnan(impostor.depth[p]);
      if (covered(impostor, x, y)) {
        ++r.impostor_pixels;
        const uint8_t* c = &impostor.color.rgba[p * 4];
        r.black += c[0] == 0 && c[1] == 0 && c[2] == 0;
      }
      if (!covered(mesh, x, y)) continue;
      ++r.mesh_pixels;
      bool near_impostor = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near_impostor |= covered(impostor, x + dx, y + dy);
      r.holes += !near_impostor;
    }
  return r;
}

class HardViews : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(scratchFolder("hard_views"));
    PlanarBakeSettings settings;
    settings.resolution = 128;
    sphere_mesh_ = new TriangleMesh(makeSphere(1.0f, 96));
    cube_mesh_ = new TriangleMesh(makeCube(1.5f));
    sphere_ = new Pack(bakePackFromMesh(*sphere_mesh_, "sphere", *dir_ / "sphere", settings));
    cube_ = new Pack(bakePackFromMesh(*cube_mesh_, "cube", *dir_ / "cube", settings));
    ContextOptions options;
    options.validation = true;
    ctx_ = new VulkanContext(options);
    renderer_ = new Renderer(*ctx_, kSize, kSize);
    renderer_->addPack(*sphere_);
    renderer_->addPack(*cube_);
    meshes_[0] = renderer_->addMesh(*sphere_mesh_);
    meshes_[1] = renderer_->addMesh(*cube_mesh_);
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(ctx_->validationErrors(), 0u);
    delete renderer_;
    delete ctx_;
    delete sphere_;
    delete cube_;
    delete sphere_mesh_;
    delete cube_mesh_;
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }

  // Renders object `which` (0 sphere, 1 cube) as impostor and as mesh with `camera`.
  static std::pair<Frame, Frame> renderBoth(int which, const Camera& camera) {
    VisibleSet one;
    one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, float(which))});
    one.pack_offsets = which == 0 ? std::vector<uint32_t>{0, 1, 1} : std::vector<uint32_t>{0, 0, 1};
    FrameInput frame;
    frame.camera = camera;
    frame.impostors = &one;
    renderer_->render(frame);
    Frame impostor{renderer_->readColor(), renderer_->readViewDepth()};
    frame.impostors = nullptr;
    frame.meshes = {{meshes_[which], glm::mat4(1.0f), glm::vec3(0.75f)}};
    renderer_->render(frame);
    Frame mesh{renderer_->readColor(), renderer_->readViewDepth()};
    return {std::move(impostor), std::move(mesh)};
  }

  // `compare_depth`: where both cover a pixel, the median view-depth difference is under 1% of the
  // box diagonal (not where the near plane cuts the object: the mesh then shows its inside).
  static void expectClean(const char* what, int which, const Camera& camera, size_t min_mesh_pixels,
                          bool compare_depth = true) {
    const auto [impostor, mesh] = renderBoth(which, camera);
    const ImageCheck c = check(impostor, mesh);
    const ViewComparison v = compareViews(impostor.color, impostor.depth, mesh.color, mesh.depth);
    const double diagonal = (which == 0 ? sphere_ : cube_)->manifest.box.diagonal();
    std::printf("%s: %zu mesh px, %zu impostor px, %zu holes, %zu NaN depths, %zu black, median depth error %.2e "
                "of the diagonal\n", what, c.mesh_pixels, c.impostor_pixels, c.holes, c.nan_depth, c.black,
                v.median_depth_error / diagonal);
    if (compare_depth) {
      EXPECT_LE(v.median_depth_error, 0.01 * diagonal) << what;
    }
    SCOPED_TRACE(what);
    EXPECT_GE(c.mesh_pixels, min_mesh_pixels);
    EXPECT_EQ(c.nan_depth, 0u);
    EXPECT_EQ(c.black, 0u);
    EXPECT_EQ(c.holes, 0u);
  }

  static std::filesystem::path* dir_;
  static TriangleMesh *sphere_mesh_, *cube_mesh_;
  static Pack *sphere_, *cube_;
  static VulkanContext* ctx_;
  static Renderer* renderer_;
  static uint32_t meshes_[2];
};
std::filesystem::path* HardViews::dir_ = nullptr;
TriangleMesh* HardViews::sphere_mesh_ = nullptr;
TriangleMesh* HardViews::cube_mesh_ = nullptr;
Pack* HardViews::sphere_ = nullptr;
Pack* HardViews::cube_ = nullptr;
VulkanContext* HardViews::ctx_ = nullptr;
Renderer* HardViews::renderer_ = nullptr;
uint32_t HardViews::meshes_[2] = {0, 0};

TEST_F(HardViews, ExactAxisViewsHaveNoHoles) {
  for (int which = 0; which < 2; ++which)
    for (const glm::vec3& dir : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1)}) {
      const Pack& pack = which == 0 ? *sphere_ : *cube_;
      expectClean(which == 0 ? "sphere, axis view" : "cube, axis view", which, cameraFor(pack.manifest.box, dir), 2000);
    }
}

TEST_F(HardViews, GrazingViewsAlongACubeFaceHaveNoHoles) {
  // The eye level with the cube's top face (y = 0.75) and with the box's top face, looking along
  // them: both planes are exactly edge-on; then 0.005 degrees above and below the face.
  const float box_top = cube_->manifest.box.max.y;
  for (const float y : {0.75f, box_top, 0.75f + 5.0f * std::tan(glm::radians(0.005f)), 0.75f - 4e-4f}) {
    Camera c;
    c.eye = glm::vec3(0.3f, y, 5.0f);
    c.target = glm::vec3(0.3f, y, 0.0f);
    c.near_plane = 0.01f;
    expectClean("cube, grazing its top face", 1, c, 1000);
  }
  // Grazing the sphere's silhouette: the view ray of the image centre is tangent to the sphere.
  Camera s;
  s.eye = glm::vec3(1.0f, 0.0f, 5.0f);
  s.target = glm::vec3(1.0f, 0.0f, 0.0f);
  expectClean("sphere, centre ray tangent", 0, s, 1000);
}

TEST_F(HardViews, CameraInsideTheBoxOutsideTheObject) {
  // In the corner of the sphere's box (outside the sphere) and just outside the cube's face
  // inside its padded box, looking at the centre.
  Camera c;
  c.eye = sphere_->manifest.box.min * 0.97f;
  c.target = glm::vec3(0.0f);
  c.fov_y_degrees = 90.0f;
  c.near_plane = 0.001f;
  expectClean("sphere, eye inside the box corner", 0, c, 4000);
  Camera k;
  k.eye = glm::vec3(0.2f, -0.1f, 0.5f * (0.75f + cube_->manifest.box.max.z));
  k.target = glm::vec3(0.0f);
  k.fov_y_degrees = 90.0f;
  k.near_plane = 0.001f;
  expectClean("cube, eye inside the box padding", 1, k, 4000);
}

TEST_F(HardViews, NearPlaneCuttingThroughTheBoxShowsTheCap) {
  // The near plane 0.3 in front of an eye 0.1 outside the box cuts the box and the sphere: the mesh
  // shows its inside through the cut; the impostor shows the cut face, so it covers at least that.
  Camera c;
  c.eye = glm::vec3(0.05f, 0.1f, sphere_->manifest.box.max.z + 0.1f);
  c.target = glm::vec3(0.05f, 0.1f, 0.0f);
  c.near_plane = 0.3f;
  expectClean("sphere, near plane through the box", 0, c, 4000, false);
}

TEST_F(HardViews, CameraInsideTheObjectSeesTheNearPlaneEverywhere) {
  // At the sphere's centre every view ray starts in solid: the impostor hits at t_near, so every
  // pixel is covered at view depth = near plane (analytic), as the cut face of the volume.
  Camera c;
  c.eye = glm::vec3(0.1f, -0.05f, 0.0f);
  c.target = glm::vec3(0.3f, 0.2f, -1.0f);
  c.near_plane = 0.05f;
  const auto [impostor, mesh] = renderBoth(0, c);
  const ImageCheck k = check(impostor, mesh);
  EXPECT_EQ(k.impostor_pixels, size_t(kSize) * kSize);
  EXPECT_EQ(k.holes, 0u);
  EXPECT_EQ(k.black, 0u);
  double worst = 0.0;
  for (const float d : impostor.depth) worst = std::max(worst, std::abs(double(d) - c.near_plane));
  std::printf("eye inside the sphere: worst |view depth - near| = %.3g\n", worst);
  EXPECT_LE(worst, 1e-3 * c.near_plane);
}

}  // namespace
}  // namespace boxcast::test
