// `demo crystals`: the glass-and-ice scene runs through the command line with its three effects
// (reflection, refraction, absorption), and they change what the crystals show, not where they are.
#include <cmath>

#include <gtest/gtest.h>

#include "../unit/cli_fixture.h"
#include "render_compare.h"

namespace boxcast::test {
namespace {

class CrystalDemo : public CliFixture {};

TEST_F(CrystalDemo, RunsWithItsEffectsAndTheyShow) {
  const std::string size = " --frames 1 --width 320 --height 240";
  ASSERT_EQ(boxcast("demo crystals" + size + " --out all.png --depth-out all.exr").status, 0);
  ASSERT_EQ(boxcast("demo crystals" + size + " --effects absorption --out straight.png --depth-out straight.exr").status, 0);
  const RenderFiles all = readRenderFiles(dir_ / "all.png", dir_ / "all.exr");
  const RenderFiles straight = readRenderFiles(dir_ / "straight.png", dir_ / "straight.exr");
  size_t covered = 0, same_cover = 0;
  double difference = 0.0;
  for (size_t p = 0; p < all.depth.size(); ++p) {
    const bool a = std::isfinite(all.depth[p]), b = std::isfinite(straight.depth[p]);
    same_cover += a == b;
    if (!a || !b) continue;
    ++covered;
    for (int c = 0; c < 3; ++c) difference += std::abs(int(all.color.rgba[4 * p + c]) - int(straight.color.rgba[4 * p + c]));
  }
  EXPECT_GT(covered, all.depth.size() / 8) << "the cluster fills a good part of the frame";
  EXPECT_EQ(same_cover, all.depth.size()) << "the effects change no crystal's outline";
  const double mean = difference / (3.0 * double(covered));
  std::printf("crystals: %zu px covered; refraction and reflection change them by %.1f levels on average\n", covered,
              mean);
  // Seen 41.9 levels at 320x240.
  EXPECT_GT(mean, 30.0) << "bent and reflected light must show";
  const CliRun bad = boxcast("demo crystals --instances 5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--instances"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace boxcast::test
