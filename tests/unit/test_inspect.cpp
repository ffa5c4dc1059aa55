// `inspect` for people (tools/pack_summary.h): the summary's figures against the manifest, ok and
// warn against the accuracy bar, an animation, a folder of packs as a table, and --json.
#include <cstdio>
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "baker/mesh_loader.h"
#include "cli_fixture.h"
#include "core/accuracy_bar.h"
#include "core/mesh_writer.h"
#include "core/pack.h"
#include "demo_scenes/shapes.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

std::string fmt(const char* f, auto... args) {
  char text[256];
  std::snprintf(text, sizeof text, f, args...);
  return text;
}

class Inspect : public CliFixture {};

TEST_F(Inspect, SummaryShowsWhatTheManifestSays) {
  writeObj(makeTorus(1.0f, 0.3f, 48, 24), dir_ / "torus.obj");
  ASSERT_EQ(boxcast("bake torus.obj -o torus.pack --resolution 32 --cube-resolution 16").status, 0);
  const Pack pack = readPack(dir_ / "torus.pack");
  const CliRun r = boxcast("inspect torus.pack");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string& out = r.out;
  EXPECT_NE(out.find(fmt("  planar       32 x 32 texels, %d layers, axis %c; ", pack.planar.layer_count,
                         "xyz"[pack.planar.axis])),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  cube         6 faces of 16 x 16 texels, 4 layers, centre ("), std::string::npos) << out;
  EXPECT_NE(out.find("  animation    none\n"), std::string::npos) << out;
  const size_t triangles = loadMesh(dir_ / "torus.obj").triangles.size();
  EXPECT_NE(out.find(pack.manifest.source_mesh + ": " + std::to_string(triangles) + " triangles, "), std::string::npos)
      << out;
  EXPECT_NE(out.find("  surface      closed\n"), std::string::npos) << out;
  ASSERT_EQ(pack.manifest.report.size(), 2u);
  for (const RepresentationReport& rep : pack.manifest.report) {
    SCOPED_TRACE(rep.representation);
    const char* iou = rep.silhouette_iou >= kIouBar ? "ok" : "warn";
    const char* holes = rep.hole_fraction <= kHoleBar ? "ok" : "warn";
    EXPECT_NE(out.find(fmt("%-7s IoU %.4f %s, holes %.2f %% %s, depth %.5f ", (rep.representation + ":").c_str(),
                           rep.silhouette_iou, iou, 100.0 * rep.hole_fraction, holes, rep.median_depth_error)),
              std::string::npos)
        << out;
  }
  EXPECT_NE(out.find("  auto draws   " + automaticRepresentation(pack.manifest.report, true, true) + "\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  settings     " + pack.manifest.settings + "\n"), std::string::npos) << out;
}

TEST_F(Inspect, APackShortOfTheBarIsMarkedWarn) {
  // 8 texels across a torus: the tube is a texel thin, so the silhouettes fall short.
  writeObj(makeTorus(1.0f, 0.15f, 48, 24), dir_ / "thin.obj");
  ASSERT_EQ(boxcast("bake thin.obj -o thin.pack --representation planar --resolution 8").status, 0);
  const Pack pack = readPack(dir_ / "thin.pack");
  ASSERT_LT(pack.manifest.report.at(0).silhouette_iou, kIouBar);
  const CliRun r = boxcast("inspect thin.pack");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(fmt("planar: IoU %.4f warn", pack.manifest.report[0].silhouette_iou)), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("auto draws"), std::string::npos) << "one representation: nothing to choose";
}

TEST_F(Inspect, SummaryOfAnAnimation) {
  writeObj(makeSphere(1.0f, 12), dir_ / "fish.obj");
  ASSERT_EQ(boxcast("bake fish.obj -o fish.pack --representation planar --resolution 16 --deform swim --frame-count 4 "
                    "--fps 12")
                .status,
            0);
  const CliRun r = boxcast("inspect fish.pack");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("  animation    4 frames in 1 clip (deform swim)\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    clip       swim             frames 0..3, 12 fps, 0.333 s, loops; "), std::string::npos) << r.out;
}

TEST_F(Inspect, AFolderOfPacksIsATableAndJsonIsTheManifest) {
  writeObj(makeSphere(1.0f, 12), dir_ / "ball.obj");
  writeObj(makeTorus(1.0f, 0.3f, 24, 12), dir_ / "ring.obj");
  ASSERT_EQ(boxcast("bake ball.obj ring.obj -o assets --resolution 32 --cube-resolution 16").status, 0);
  const CliRun r = boxcast("inspect assets");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("pack ", 0), 0u) << r.out;  // the header
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;
  for (const char* name : {"ball", "ring"}) {
    SCOPED_TRACE(name);
    const Pack pack = readPack(dir_ / "assets" / name);
    const std::string drawn = automaticRepresentation(pack.manifest.report, true, true);
    const RepresentationReport& rep = pack.manifest.report.at(drawn == "cube" ? 1 : 0);
    EXPECT_TRUE(std::regex_search(r.out, std::regex(std::string("\n") + name + " +planar\\+cube +32\\^2 x 4 [xyz] +6 x 16\\^2 x 4 +" +
                                                    drawn + " +" + fmt("%.4f", rep.silhouette_iou))))
        << r.out;
  }
  const CliRun json = boxcast("inspect assets/ball --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out), nlohmann::json::parse(slurp(dir_ / "assets/ball/manifest.json")));
  const CliRun folder_json = boxcast("inspect assets --json");
  EXPECT_EQ(folder_json.status, 2);
  EXPECT_NE(folder_json.err.find("--json: takes one pack, not a folder of packs"), std::string::npos) << folder_json.err;
}

}  // namespace
}  // namespace boxcast::test
