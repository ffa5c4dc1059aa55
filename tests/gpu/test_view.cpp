// `boxcast view` under a private Xvfb: each mode's screenshot (--mode, --frames, --screenshot)
// shows what it says (impostor and mesh cover what the headless renders cover; the difference is
// grey where both do, red where the impostor misses), for both representations.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "private_x_server.h"
#include "render_compare.h"
#include "tools/contact_sheet.h"

namespace boxcast::test {
namespace {

struct Counts {
  int width = 0, height = 0;
  size_t covered = 0, missing = 0, phantom = 0, other = 0;  // covered: not the background
};

bool is(const uint8_t* p, const uint8_t c[4]) { return p[0] == c[0] && p[1] == c[1] && p[2] == c[2]; }

Counts count(const std::filesystem::path& png) {
  Counts n;
  auto in = OIIO::ImageInput::open(png.string());
  EXPECT_TRUE(in) << png;
  if (!in) return n;
  n.width = in->spec().width;
  n.height = in->spec().height;
  std::vector<uint8_t> px(size_t(n.width) * n.height * 4);
  in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data());
  for (size_t p = 0; p < px.size() / 4; ++p) {
    const uint8_t* c = &px[4 * p];
    if (is(c, cli::kSheetBackground)) continue;
    ++n.covered;
    n.missing += is(c, cli::kMissingColour);
    n.phantom += is(c, cli::kPhantomColour);
    n.other += !is(c, cli::kMissingColour) && !is(c, cli::kPhantomColour) && !is(c, cli::kCoveredColour);
  }
  return n;
}

TEST(View, EveryModeShowsWhatItSaysInBothRepresentations) {
  PrivateXServer x;
  ASSERT_FALSE(x.display().empty()) << "could not start Xvfb (Debian package xvfb)";
  const auto dir = scratchFolder("view");
  writeObj(makeTorus(1.0f, 0.4f, 64, 32), dir / "torus.obj");
  BakeSettings settings;
  settings.planar.resolution = 64;
  settings.cube_resolution = 32;
  bakePackFromSource({dir / "torus.obj", ""}, dir / "torus.pack", settings);
  writeObj(makeTorus(1.0f, 0.15f, 48, 24), dir / "thin.obj");
  BakeSettings thin;
  thin.planar.resolution = 8;
  thin.grow_planar_resolution = false;  // coarse on purpose: its holes are what the test looks for
  thin.bake_cube = false;
  bakePackFromSource({dir / "thin.obj", ""}, dir / "thin.pack", thin);
  const auto view = [&](const std::string& pack, const std::string& args, const std::string& shot) {
    const std::string command = "cd '" + dir.string() + "' && DISPLAY=" + x.display() + " BOXCAST_VALIDATION=1 '" +
                                BOXCAST_EXE + "' view " + pack + " --width 320 --height 240 --frames 3 " + args +
                                " --screenshot " + shot + " 2> view.err";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    return count(dir / shot);
  };
  for (const char* rep : {"planar", "cube"}) {
    SCOPED_TRACE(rep);
    const std::string r = std::string(" --representation ") + rep;
    const Counts impostor = view("torus.pack", "--mode impostor" + r, "impostor.png");
    const Counts mesh = view("torus.pack", "--mode mesh" + r, "mesh.png");
    const Counts difference = view("torus.pack", "--mode difference" + r, "difference.png");
    EXPECT_EQ(impostor.width, 320);
    EXPECT_EQ(impostor.height, 240);
    EXPECT_GT(mesh.covered, 8000u);
    EXPECT_NEAR(double(impostor.covered), double(mesh.covered), 0.02 * double(mesh.covered));
    // Grey where both cover, red where only the mesh does, green where only the impostor does.
    EXPECT_EQ(impostor.covered, difference.covered - difference.missing);
    EXPECT_EQ(mesh.covered, difference.covered - difference.phantom);
    EXPECT_EQ(difference.other, 0u);
    EXPECT_LT(difference.missing + difference.phantom, difference.covered / 50);
  }
  const Counts holed = view("thin.pack", "--mode difference", "thin.png");
  EXPECT_GT(holed.missing, 600u) << "the thin torus's holes show red";  // 732 measured
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boxcast::test
