// Caps (shaders/shared/raycast.h, "Caps"): an open mesh's bake flags the layer boundaries that lie
// on no mesh surface, and the shared search passes through them, so that what the mesh shows
// through a hole (the background through two windows that line up, the inner side of the far wall
// through one) is what the impostor shows. The CPU search here is the code the GPU runs; the GPU
// side is tests/gpu/test_open_mesh_caps.cpp.
#include <gtest/gtest.h>

#include "baker/cube_bake.h"
#include "baker/planar_bake.h"
#include "demo_scenes/shapes.h"
#include "shaders/shared/cube_raycast.h"
#include "tests/open_shapes.h"

namespace boxcast {
namespace {

// Layers l0..l0+3 (depth), or their cap flags, as RGBA texels, missing layers empty (1) or 0.
std::vector<glm::vec4> texels(const PlanarLayers& g, bool caps) {
  std::vector<glm::vec4> out(g.texelCount(), glm::vec4(caps ? 0.0f : 1.0f));
  for (size_t t = 0; t < out.size(); ++t)
    for (int c = 0; c < std::min(4, g.layer_count); ++c)
      out[t][c] = caps ? float(g.cap.at(t * g.layer_count + c)) / float(kCapFlag) : g.depth[t * g.layer_count + c];
  return out;
}

// A bake of the windowed box, planar or cube map, searched the way the runtime searches it.
class Baked {
 public:
  Baked(const TriangleMesh& mesh, bool cube) : box_(paddedBox(mesh, 64)), cube_(cube) {
    if (cube) {
      CubeBakeSettings settings;
      settings.resolution = 64;
      settings.centre = glm::vec3(0.0f);  // the shapes' middle
      CubeBakeResult baked = bakeCube(mesh, settings, box_);
      centre_ = box_.toUnit(baked.cube.centre);
      to_radius_ = box_.size() / baked.cube.radius;
      for (int f = 0; f < kCubeFaces; ++f) grids_.push_back(std::move(baked.cube.faces[f]));
    } else {
      PlanarBakeSettings settings;
      settings.resolution = 64;
      settings.axis = 2;
      grids_.push_back(bakePlanarInBox(mesh, settings, box_).layers);
    }
    for (const PlanarLayers& g : grids_) {
      depth_.push_back(texels(g, false));
      caps_.push_back(g.cap.empty() ? std::vector<glm::vec4>(g.texelCount(), glm::vec4(0.0f)) : texels(g, true));
    }
  }
  const PlanarLayers& grid(int k = 0) const { return grids_[size_t(k)]; }
  int gridCount() const { return int(grids_.size()); }

  // The distance along o + s d (model units) to the hit, or -1 on a miss; `caps` false searches as
  // a closed mesh's pack is searched.
  float cast(glm::vec3 o, glm::vec3 d, bool caps) const {
    const glm::vec3 eye = box_.toUnit(o), d_box = d / box_.size();
    const float s_out = shader::boxExitT(eye, d_box);
    const glm::vec3 back = eye + s_out * d_box;
    float t = -1.0f;
    if (cube_) {
      shader::CubeLayerTexture tex, flags;
      for (int f = 0; f < kCubeFaces; ++f) {
        tex.faces[f] = {grids_[f].resolution, grids_[f].resolution, depth_[f].data()};
        flags.faces[f] = {grids_[f].resolution, grids_[f].resolution, caps_[f].data()};
      }
      const shader::CubeHit hit = shader::castCubeImpostorSearchCaps(
          tex, flags, caps, glm::vec4(1, 1, 0, 0), centre_, to_radius_, eye, back, 0.0f, shader::kDefaultSearchMethod,
          shader::kDefaultSearchLinearSteps, shader::kDefaultSearchRefineSteps, 0.0f, box_.size());
      if (hit.hit) t = hit.t;
    } else {
      const int r = grids_[0].resolution;
      const shader::LayerTexture tex{r, r, depth_[0].data()}, flags{r, r, caps_[0].data()};
      const shader::PlanarHit hit = shader::castPlanarImpostorSearchCaps(
          tex, shader::LayerPyramid{}, flags, caps, glm::vec4(1, 1, 0, 0), eye, back, 0.0f, grids_[0].axis,
          shader::kDefaultSearchMethod, shader::kDefaultSearchLinearSteps, shader::kDefaultSearchRefineSteps, 0.0f,
          box_.size());
      if (hit.hit) t = hit.t;
    }
    return t < 0.0f ? -1.0f : t * s_out;
  }

 private:
  Box box_;
  bool cube_;
  glm::vec3 centre_{0.0f}, to_radius_{1.0f};
  std::vector<PlanarLayers> grids_;
  std::vector<std::vector<glm::vec4>> depth_, caps_;
};

size_t capCount(const PlanarLayers& g) { return size_t(std::count(g.cap.begin(), g.cap.end(), kCapFlag)); }

TEST(OpenMeshCaps, OnlyAnOpenMeshsBakeFlagsCaps) {
  for (bool cube : {false, true}) {
    SCOPED_TRACE(cube ? "cube" : "planar");
    const Baked closed(makeCube(2.0f), cube);
    for (int k = 0; k < closed.gridCount(); ++k) EXPECT_TRUE(closed.grid(k).cap.empty()) << "closed: no cap flags";
    const Baked open(test::windowedBox(), cube);
    size_t caps = 0;
    for (int k = 0; k < open.gridCount(); ++k) {
      ASSERT_EQ(open.grid(k).cap.size(), open.grid(k).depth.size());
      caps += capCount(open.grid(k));
    }
    EXPECT_GT(caps, 100u) << "the windows' caps";
  }
}

// Rays along the windows' axis, offset (y, across) from the box centre in the window's plane.
struct Probe {
  glm::vec3 o, d;
};
Probe probe(float y, float across) {
  const glm::vec3 axis = test::windowAxis(), side = glm::normalize(glm::cross(axis, glm::vec3(0, 1, 0)));
  return {-4.0f * axis + y * glm::vec3(0, 1, 0) + across * side, axis};
}

// Planar only: a cube map's rays from the middle of the box that leave through a window meet no
// surface, so its volume has a void cone there and no cap; a ray through both windows passes the
// middle beside those cones, through volume whose rays from the centre end on the walls.
TEST(OpenMeshCaps, TheSearchSeesThroughWindowsThatLineUp) {
  {
    const Baked baked(test::windowedBox(), false);
    int through = 0, through_without_caps = 0, rays = 0;
    for (float y = -0.35f; y <= 0.351f; y += 0.07f)
      for (float across = -0.35f; across <= 0.351f; across += 0.07f) {
        const Probe p = probe(y, across);
        ++rays;
        through += baked.cast(p.o, p.d, true) < 0.0f;
        through_without_caps += baked.cast(p.o, p.d, false) < 0.0f;
      }
    // Through both windows the mesh shows the background, and so must the impostor; without caps
    // the search stops on the first cap.
    EXPECT_EQ(through, rays);
    EXPECT_LT(through_without_caps, rays / 4);
  }
}

TEST(OpenMeshCaps, TheWallsRoundTheWindowsStayWhereTheyAre) {
  // Beside the windows (|y| in 0.6..0.9: the face's frame) the ray meets the near face at distance 3.
  for (bool cube : {false, true}) {
    SCOPED_TRACE(cube ? "cube" : "planar");
    const Baked baked(test::windowedBox(), cube);
    for (float y : {-0.85f, -0.7f, 0.7f, 0.85f})
      for (float across = -0.8f; across <= 0.81f; across += 0.2f) {
        const Probe p = probe(y, across);
        EXPECT_NEAR(baked.cast(p.o, p.d, true), 3.0f, 0.05f) << y << ", " << across;
        EXPECT_NEAR(baked.cast(p.o, p.d, false), 3.0f, 0.05f) << y << ", " << across;
      }
  }
}

TEST(OpenMeshCaps, ThroughOneHoleTheFarWallShowsFromInside) {
  // The box without its top face (z = +1), seen from above through the opening: the mesh shows the
  // inside of the bottom face, 2 units below the opening; without caps the search stops on the
  // cap over the opening (planar), or on the side of the void that the cube map's rays from the
  // middle leave through the opening by (that side's boundary is the start of the rays beside it,
  // at the centre: no surface either).
  TriangleMesh open;
  const TriangleMesh closed = makeCube(2.0f);
  open.positions = closed.positions;
  for (const glm::uvec3& t : closed.triangles)
    if (!(closed.positions[t.x].z > 0.99f && closed.positions[t.y].z > 0.99f && closed.positions[t.z].z > 0.99f))
      open.triangles.push_back(t);
  computeCornerNormals(open);
  for (bool cube : {false, true}) {
    SCOPED_TRACE(cube ? "cube" : "planar");
    const Baked baked(open, cube);
    for (float x : {-0.3f, 0.0f, 0.25f})
      for (float y : {-0.3f, 0.1f, 0.3f}) {
        const glm::vec3 o(x, y, 3.0f), down(0.0f, 0.0f, -1.0f);
        EXPECT_NEAR(baked.cast(o, down, true), 4.0f, 0.05f) << x << ", " << y;
        EXPECT_LT(baked.cast(o, down, false), 3.0f) << "without caps: the cap over the opening";
      }
  }
}

}  // namespace
}  // namespace boxcast
