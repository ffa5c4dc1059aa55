// `render --mode raytrace` through the real command line: it writes the image and the depth, for
// a scene file and for a pack; every bad effect, material, environment or flag is one line naming
// it, exit 2; and the passes that draw no optional effect yet refuse one instead of ignoring it.
// The ray tracer runs on the CPU: nothing here renders with Vulkan.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_fixture.h"
#include "core/image_codec.h"
#include "core/input_error.h"
#include "scene_runner/scene_runner.h"

namespace {

namespace fs = std::filesystem;
using boxcast::test::CliRun;

class RaytraceCli : public boxcast::test::CliFixture {
 protected:
  void expectOneLineError(const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }

  std::vector<float> readDepth(const fs::path& path) {
    auto image = boxcast::openImage(path, "test");
    std::vector<float> depth(size_t(image->format().width) * image->format().height);
    boxcast::readImagePixels(*image, path, 1, depth.data(), "test");
    return depth;
  }
};

const char* kSphereScene = R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
  "image": {"width": 64, "height": 48},
  "meshes": [{"source": "procedural:sphere"}, {"source": "procedural:cube", "position": [0, -2, 0], "scale": [8, 0.5, 8]}],
  "effects": ["shadows"]})";

TEST_F(RaytraceCli, SceneFileWritesImageAndDepth) {
  write("scene.json", kSphereScene);
  const CliRun r = boxcast("render scene.json --mode raytrace --out x.png --depth-out d.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("raytraced 64x48"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir_ / "x.png"));
  const std::vector<float> depth = readDepth(dir_ / "d.exr");
  ASSERT_EQ(depth.size(), 64u * 48u);
  // The centre pixel looks at the sphere's nearest point, 3 units away; the top corner at nothing.
  EXPECT_NEAR(depth[24 * 64 + 32], 3.0f, 2e-3f);
  EXPECT_TRUE(std::isinf(depth[0]));
  // --effects replaces the scene's list; --stats-json reports the trace.
  const CliRun s = boxcast("render scene.json --mode raytrace --effects reflection,refraction --stats-json s.json");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(slurp(dir_ / "s.json").find("\"refraction\""), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "s.json").find("\"shadows\""), std::string::npos);
}

TEST_F(RaytraceCli, PackRenderTracesItsSourceMesh) {
  write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  ASSERT_EQ(boxcast("bake tet.obj -o p.pack --resolution 16 --cube-resolution 8").status, 0);
  const CliRun r = boxcast("render --pack p.pack --mode raytrace --width 40 --height 30 --effects refraction,absorption "
                           "--out x.png --depth-out d.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  size_t covered = 0;
  for (float d : readDepth(dir_ / "d.exr")) covered += std::isfinite(d);
  EXPECT_GT(covered, 40u);
}

// A scene's packs are traced as their source meshes placed by each instance's transform
// (position, then rotation, then scale, as the impostor's box is placed): a unit cube stretched 4
// along z shows its front face 2 in front of its centre, and 0.5 once turned 90 degrees about x.
TEST_F(RaytraceCli, ScenePacksAreTracedWithTheirInstancesTransforms) {
  write("cube.obj",
        "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
        "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
        "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
        "f 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n");
  ASSERT_EQ(boxcast("bake cube.obj -o cube.pack --resolution 16 --cube-resolution 8").status, 0);
  for (const bool turned : {false, true}) {
    SCOPED_TRACE(turned ? "turned" : "straight");
    write("scene.json", std::string(R"({"camera": {"eye": [0.5, 0, 5], "target": [0.5, 0, 0]},
      "image": {"width": 33, "height": 33}, "packs": [{"path": "cube.pack", "material": {"ior": 1.2}}],
      "instances": [{"list": [{"pack": 0, "position": [0.5, 0, 0], "scale": [1, 1, 4], "rotation": )") +
                              (turned ? "[0.70710678, 0, 0, 0.70710678]" : "[0, 0, 0, 1]") + "}]}]}");
    const CliRun r = boxcast("render scene.json --mode raytrace --depth-out d.exr");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(readDepth(dir_ / "d.exr")[16 * 33 + 16], turned ? 4.5f : 3.0f, 1e-4f);
  }
}

// The demo's packs name procedural sources (tools/asteroid_packs.cpp, flock_packs.cpp): the tracer
// builds their meshes again, so scenes of the demo's packs can be traced.
TEST(RaytraceSources, DemoPacksProceduralSourcesAreMeshes) {
  for (const char* source : {"procedural:asteroid:0", "procedural:asteroid:2", "procedural:fish_slender",
                             "procedural:fish_deep", "procedural:bird", "procedural:torus"}) {
    SCOPED_TRACE(source);
    EXPECT_GT(boxcast::sceneMesh(source).triangles.size(), 100u);
  }
  for (const char* unknown : {"procedural:asteroid:x", "procedural:asteroid:", "procedural:whale"}) {
    SCOPED_TRACE(unknown);
    try {
      boxcast::sceneMesh(unknown);
      ADD_FAILURE() << "accepted";
    } catch (const boxcast::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(unknown, 0), 0u) << e.what();
    }
  }
}

TEST_F(RaytraceCli, BadEffectsMaterialsEnvironmentsAndFlagsAreNamed) {
  write("scene.json", kSphereScene);
  write("plain.json", R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]}, "image": {"width": 8, "height": 8}})");
  write("no_env.json", R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]}, "environment": {"image": "sky.exr"}})");
  write("junk.exr", "not an image at all");
  write("junk_env.json", R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]}, "image": {"width": 8, "height": 8},
    "meshes": [{"source": "procedural:sphere"}], "environment": {"image": "junk.exr"}})");
  write("bad_ior.json", R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
    "packs": [{"path": "p", "material": {"ior": 0.9}}]})");
  write("bad_key.json", R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
    "packs": [{"path": "p", "material": {"roughness": 0.2}}]})");
  fs::create_directories(dir_ / "p");
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      {"render scene.json --mode raytrace --effects glow --out x.png", "boxcast: --effects: unknown effect 'glow'"},
      {"render scene.json --mode raytrace --effects shadows,shadows --out x.png", "boxcast: --effects"},
      {"render no_env.json --mode raytrace --out x.png", "no_env.json: field 'environment.image': no such file"},
      {"render junk_env.json --mode raytrace --out x.png", "junk.exr: cannot read the environment image"},
      {"render bad_ior.json --mode raytrace --out x.png", "bad_ior.json: field 'packs[0].material.ior'"},
      {"render bad_key.json --mode raytrace --out x.png", "field 'packs[0].material': unknown key 'roughness'"},
      {"render scene.json --mode raytrace --window", "boxcast: --window: not with --mode raytrace"},
      {"render scene.json --mode raytrace --frames 3 --out x.png", "boxcast: --frames: not with --mode raytrace"},
      {"render scene.json --mode raytrace --frag-depth --out x.png", "boxcast: --frag-depth"},
      {"render scene.json --mode raytrace --count-fragments --out x.png", "boxcast: --count-fragments"},
      {"render --pack p --mode rays --out x.png", "boxcast: --mode: expected impostor, mesh or raytrace"},
      {"render --pack p --mode mesh --out x.png --effects reflection", "effect 'reflection' is drawn by --mode impostor and raytrace, not by --mode mesh"},
      // the impostor's effects read the environment: a bad file is named as the tracer names it
      {"render junk_env.json --out x.png --effects reflection", "junk.exr: cannot read the environment image"},
      {"render junk_env.json --out x.png --effects refraction,absorption", "junk.exr: cannot read the environment image"},
      // an environment nothing reads is refused, not dropped
      {"render junk_env.json --out x.png", "environment.image: nothing reads it without reflection, refraction or absorption"},
      {"render junk_env.json --mode mesh --out x.png --effects shadows", "environment.image: --mode mesh reflects nothing"},
      {"render --pack p --mode mesh --out x.png --effects absorption,animation", "boxcast: --effects: effect 'absorption'"},
      {"render --pack p --mode mesh --out x.png --effects self-shadowing", "effect 'self-shadowing' is drawn by --mode impostor and raytrace, not by --mode mesh"},
      {"demo --effects glow", "boxcast: --effects: unknown effect 'glow'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    expectOneLineError(boxcast(c.args), c.names);
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
}

}  // namespace
