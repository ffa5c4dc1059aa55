// GPU runs of the command line as a user makes them, under validation: every command that draws
// (render, demo, bench) exits 1 when the validation layers report an error, and 0 with none; a
// long headless run prints progress on stderr and keeps its memory flat.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../unit/cli_fixture.h"
#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"

namespace boxcast::test {
namespace {

// The one error the layers' path carries in (vk_context.cpp, BOXCAST_VALIDATION_SELF_TEST).
const char* kInjectOneError = "BOXCAST_VALIDATION_SELF_TEST=1";

class CliRuns : public CliFixture {
 protected:
  void bakeTorus() {
    PlanarBakeSettings settings;
    settings.resolution = 32;
    bakePackFromMesh(makeTorus(1.0f, 0.4f, 32, 16), "torus", dir_ / "torus.pack", settings);
  }
  static size_t countLines(const std::string& text, const std::string& containing) {
    size_t n = 0;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) n += line.find(containing) != std::string::npos;
    return n;
  }
};

TEST_F(CliRuns, AValidationErrorFailsRenderDemoAndBench) {
  bakeTorus();
  const std::string render = "render --pack torus.pack --width 64 --height 48 --out x.png";
  const std::string demo = "demo --instances 200 --frames 1 --width 64 --height 48 --out d.png";
  const std::string bench =
      "bench fill --resolutions 64x48 --budgets 4:2 --methods linear+binary --frames 1 --warmup 0 --csv f.csv";
  for (const std::string& args : {render, demo, bench}) {
    SCOPED_TRACE(args);
    const CliRun clean = boxcast(args);  // the fixture fails the test on any validation error
    EXPECT_EQ(clean.status, 0) << clean.err;
    const CliRun failing = boxcast(args, kInjectOneError);
    EXPECT_EQ(failing.status, 1) << failing.err;
    EXPECT_NE(failing.err.find("vulkan validation error: BOXCAST_VALIDATION_SELF_TEST"), std::string::npos) << failing.err;
    EXPECT_EQ(countLines(failing.err, "boxcast: 1 Vulkan validation errors (see above)"), 1u) << failing.err;
  }
}

// A progress line every --progress-seconds while frames render (3 s by default), never after the
// last frame; the frames' memory is flat once warm.
TEST_F(CliRuns, LongHeadlessRunPrintsProgressAndKeepsMemoryFlat) {
  bakeTorus();
  write("scene.json", R"({
    "camera": {"eye": [0, 8, 40], "target": [0, 0, 0]},
    "image": {"width": 64, "height": 48},
    "packs": [{"path": "torus.pack"}],
    "instances": [{"simulation": "asteroid-ring", "count": 300, "packs": [0]}]
  })");
  // Progress every 0.02 s: 300 frames of 64x48 take a few tenths of a second (the small-instance
  // pass draws these 300 tiny tori in about a millisecond a frame).
  const CliRun r = boxcast("render scene.json --frames 300 --progress-seconds 0.02 --stats-json stats.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const size_t lines = countLines(r.err, "boxcast: frame ");
  EXPECT_GE(lines, 2u) << r.err;
  EXPECT_EQ(countLines(r.err, " of 300 ("), lines) << r.err;
  EXPECT_EQ(r.err.find("frame 300 of 300"), std::string::npos) << r.err;
  const nlohmann::json stats = nlohmann::json::parse(std::ifstream(dir_ / "stats.json"));
  const double warm = stats["rss_mb"]["after_warmup"].get<double>(), end = stats["rss_mb"]["end"].get<double>();
  EXPECT_EQ(stats["rss_mb"]["warmup_frames"], 30);
  EXPECT_GT(warm, 1.0);
  EXPECT_LE(end, warm * 1.01) << "resident memory grew from " << warm << " to " << end << " MiB over 270 frames";
}

}  // namespace
}  // namespace boxcast::test
