// `inspect PACK --sheet SHEET.png` (tools/contact_sheet.h): the sheet's size, 14 labelled cells
// each with its own label, and a pack with a known hole shows red in its difference images where a
// good one shows next to none. A GPU test: it renders (the sanitizer build runs only the unit tests,
// and lavapipe leaks there).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <set>

#include "../unit/cli_fixture.h"
#include "core/mesh_writer.h"
#include "demo_scenes/shapes.h"
#include "tools/contact_sheet.h"

namespace boxcast::test {
namespace {

struct Sheet {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int x, int y) const { return &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
};

Sheet readSheet(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  Sheet s{in->spec().width, in->spec().height, {}};
  s.rgb.resize(size_t(s.width) * size_t(s.height) * 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, s.rgb.data()));
  return s;
}

bool is(const uint8_t* p, const uint8_t colour[4]) { return p[0] == colour[0] && p[1] == colour[1] && p[2] == colour[2]; }

// Per view: its label strip's pixels (as text) and the missing (red) and covered pixels of its
// difference image.
struct Cell {
  std::string label_pixels;
  int text_pixels = 0, missing = 0, covered = 0;
};

Cell cell(const Sheet& s, int k) {
  Cell c;
  const int x0 = cli::sheetCellX(k), y0 = cli::sheetCellY(k);
  for (int y = y0; y < y0 + cli::kSheetLabel; ++y)
    for (int x = x0; x < x0 + cli::kSheetCellWidth; ++x) {
      const bool text = !is(s.at(x, y), cli::kSheetBackground);
      c.text_pixels += text;
      c.label_pixels += text ? '#' : '.';
    }
  for (int y = y0 + cli::kSheetLabel; y < y0 + cli::kSheetCellHeight; ++y)
    for (int x = x0 + 2 * cli::kSheetImage; x < x0 + 3 * cli::kSheetImage; ++x) {
      c.missing += is(s.at(x, y), cli::kMissingColour);
      c.covered += is(s.at(x, y), cli::kCoveredColour);
    }
  return c;
}

class ContactSheetCli : public CliFixture {};  // the fixture runs with validation on

TEST_F(ContactSheetCli, FourteenLabelledViewsAndRedWhereThePackHasAHole) {
  writeObj(makeSphere(1.0f, 48), dir_ / "ball.obj");
  ASSERT_EQ(boxcast("bake ball.obj -o ball.pack --representation planar --resolution 64").status, 0);
  // A tube a texel thin at 8 texels across: the bake steps over most of it.
  writeObj(makeTorus(1.0f, 0.15f, 48, 24), dir_ / "thin.obj");
  ASSERT_EQ(boxcast("bake thin.obj -o thin.pack --representation planar --resolution 8").status, 0);
  for (const char* pack : {"ball", "thin"}) {
    SCOPED_TRACE(pack);
    const CliRun r = boxcast(std::string("inspect ") + pack + ".pack --sheet " + pack + ".png");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("contact sheet written to"), std::string::npos) << r.err;
  }
  const Sheet good = readSheet(dir_ / "ball.png"), holed = readSheet(dir_ / "thin.png");
  EXPECT_EQ(good.width, cli::kSheetWidth);
  EXPECT_EQ(good.height, cli::kSheetHeight);
  std::set<std::string> labels;
  int good_missing = 0, good_covered = 0, holed_missing = 0, holed_covered = 0;
  for (int k = 0; k < 14; ++k) {
    const Cell g = cell(good, k), h = cell(holed, k);
    EXPECT_GT(g.text_pixels, 60) << "view " << k << " is labelled";
    labels.insert(g.label_pixels);
    good_missing += g.missing;
    good_covered += g.covered;
    holed_missing += h.missing;
    holed_covered += h.covered;
  }
  EXPECT_EQ(labels.size(), 14u) << "every view has its own label";
  ASSERT_GT(good_covered, 14 * 1000);
  // Measured: 120 red pixels of 60896 for the sphere (its silhouette's last pixel here and there);
  // 3832 red for the thin torus, which the bake stepped over almost entirely.
  EXPECT_LT(good_missing, good_covered / 200) << "a good pack shows next to no red";
  EXPECT_GT(holed_missing, 3000) << "the thin torus's holes show red";
  EXPECT_GT(holed_missing, 4 * holed_covered);
}

TEST_F(ContactSheetCli, NeedsTheMeshAndOnePack) {
  writeObj(makeSphere(1.0f, 16), dir_ / "ball.obj");
  ASSERT_EQ(boxcast("bake ball.obj -o ball.pack --representation planar --resolution 16").status, 0);
  std::filesystem::rename(dir_ / "ball.obj", dir_ / "moved.obj");
  CliRun r = boxcast("inspect ball.pack --sheet s.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--sheet: the pack's source mesh"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "s.png"));
  r = boxcast("inspect ball.pack --sheet s.png --mesh moved.obj");
  EXPECT_EQ(r.status, 0) << r.err;
  r = boxcast("inspect ball.pack --mesh moved.obj");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--mesh: only used with --sheet"), std::string::npos) << r.err;
  r = boxcast("inspect ball.pack --sheet s.png --mesh moved.obj --representation cube");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the pack has no cube map"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace boxcast::test
