// `boxcast render SCENE.json` end to end: packs, a procedural mesh, listed and simulated
// instances, several frames to a pattern, and the statistics the issue lists. Validation is on:
// an error from the layers makes render exit 1, which fails the test.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "render_compare.h"

namespace boxcast::test {
namespace {

TEST(SceneRender, SceneFileRendersEveryFrameAndReportsStatistics) {
  const auto dir = scratchFolder("scene_render");
  bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "torus.pack", PlanarBakeSettings{});
  std::ofstream(dir / "scene.json") << R"({
    "camera": {"eye": [0, 8, 40], "target": [0, 0, 0]},
    "image": {"width": 160, "height": 120},
    "meshes": [{"source": "procedural:sphere", "scale": [10, 10, 10]}],
    "packs": [{"path": "torus.pack", "albedo": [1, 0.8, 0.6]}],
    "instances": [{"list": [{"position": [0, 12, 0]}, {"position": [3, 12, 0], "scale": [2, 1, 1]}]},
                  {"simulation": "asteroid-ring", "count": 300, "packs": [0]}]
  })";
  const std::string cmd = std::string("cd '") + dir.string() + "' && BOXCAST_VALIDATION=1 '" + BOXCAST_EXE +
                          "' render scene.json --frames 3 --out 'f_%02d.png' --stats-json stats.json "
                          "--count-fragments --search linear+secant --linear-steps 12 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* f : {"f_00.png", "f_01.png", "f_02.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const nlohmann::json stats = nlohmann::json::parse(std::ifstream(dir / "stats.json"));
  for (const char* key : {"device", "width", "height", "frame_ms_median", "passes", "instances_total",
                          "instances_drawn", "small_instances", "covered_pixels", "shaded_fragments"})
    EXPECT_TRUE(stats.contains(key)) << key;
  EXPECT_EQ(stats["width"], 160);
  EXPECT_EQ(stats["instances_total"], 302);
  EXPECT_GT(stats["instances_drawn"].get<int>(), 100);
  EXPECT_LE(stats["instances_drawn"].get<int>(), 302);
  EXPECT_LE(stats["small_instances"].get<int>(), stats["instances_drawn"].get<int>());
  EXPECT_GT(stats["covered_pixels"].get<int>(), 2000);  // the planet alone covers more
  EXPECT_GT(stats["shaded_fragments"].get<int>(), 0);
  EXPECT_GT(stats["passes"]["impostor_ms"].get<double>(), 0.0);
  // The flags override the scene's (default) march; the CPU's cull + sort is timed.
  EXPECT_EQ(stats["search"], "linear+secant");
  EXPECT_EQ(stats["linear_steps"], 12);
  EXPECT_EQ(stats["refine_steps"], kDefaultRefineSteps);
  EXPECT_GT(stats["cpu_visibility_ms"].get<double>(), 0.0);
}

TEST(SceneRender, BadSceneFieldIsOneLineNamingFileAndField) {
  const auto dir = scratchFolder("scene_bad");
  std::ofstream(dir / "bad.json") << R"({"camera": {"eye": [0, 8, 40], "target": [0, 0, 0]},
                                        "packs": [{"path": "none.pack"}]})";
  const std::string cmd = std::string("cd '") + dir.string() + "' && BOXCAST_VALIDATION=1 '" + BOXCAST_EXE +
                          "' render bad.json --out x.png 2> err.txt";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream in(dir / "err.txt");
  std::string line, rest;
  std::getline(in, line);
  EXPECT_NE(line.find("none.pack"), std::string::npos) << line;
  EXPECT_FALSE(std::getline(in, rest)) << "more than one line: " << rest;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace boxcast::test
