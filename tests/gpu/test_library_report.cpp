// `inspect LIBRARY/ --html report.html` (tools/library_report.h): a library of three baked meshes
// gives one self-contained page (no http:// or https:// reference) that headless Chromium draws
// (the screenshot shows the inlined difference images) with three cards, which its script sorts by
// worst IoU and by worst colour error, worst first, in the order of the packs' own reports. Bad
// input is one error line naming the file, exit 2, and leaves the page that was there. A GPU test:
// it renders. Chromium is required (Debian `chromium`; `./boxcast test` installs it): without it
// the test fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <regex>

#include "../unit/cli_fixture.h"
#include "core/accuracy_bar.h"
#include "core/image_codec.h"
#include "core/mesh_writer.h"
#include "core/pack.h"
#include "core/pack_index.h"
#include "demo_scenes/shapes.h"
#include "tools/contact_sheet.h"

namespace boxcast::test {
namespace {

namespace fs = std::filesystem;

class LibraryReportCli : public CliFixture {
 protected:
  // Runs headless Chromium on the page with `args`; its stdout goes to `out`.
  bool chromium(const std::string& args, const fs::path& out) {
    const std::string cmd =
        "cd '" + dir_.string() +
        "' && timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
        "--user-data-dir='" +
        (dir_ / "chromium_profile").string() + "' " + args + " > '" + out.string() +
        "' 2> chromium_stderr.txt";
    const int raw = std::system(cmd.c_str());
    if (raw != 0) ADD_FAILURE() << cmd << "\n" << slurp(dir_ / "chromium_stderr.txt");
    return raw == 0;
  }

  // The cards' names in the order the DOM holds them after the page's script sorted by `key`.
  std::vector<std::string> cardOrder(const std::string& key) {
    const fs::path dom = dir_ / ("dom_" + key + ".html");
    if (!chromium("--dump-dom 'file://" + (dir_ / "report.html").string() + "#sort=" + key + "'",
                  dom))
      return {};
    const std::string text = slurp(dom);
    EXPECT_NE(text.find("data-sorted=\"" + key + "\""), std::string::npos)
        << "the script did not run";
    std::vector<std::string> names;
    const std::regex card(R"re(<section class="card[^"]*" data-name="([^"]*)")re");
    for (std::sregex_iterator it(text.begin(), text.end(), card), end; it != end; ++it)
      names.push_back((*it)[1]);
    return names;
  }
};

struct Worst {
  std::string name;
  double iou = 1.0, colour = 0.0;
};

TEST_F(LibraryReportCli, ThreePacksAsCardsDrawnByChromiumAndSortedWorstFirst) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0)
    FAIL() << "chromium is not installed: install it (apt-get install -y --no-install-recommends "
              "chromium; "
              "`./boxcast test` does) to test the library page";
  fs::create_directories(dir_ / "LIB");
  writeObj(makeSphere(1.0f, 32), dir_ / "LIB/ball.obj");
  writeObj(makeCube(1.5f), dir_ / "LIB/block.obj");
  writeObj(makeTorus(1.0f, 0.2f, 32, 12), dir_ / "LIB/ring.obj");
  const CliRun bake = boxcast("bake LIB/ -o PACKS/ --resolution 64 --cube-resolution 32");
  ASSERT_EQ(bake.status, 0) << bake.err;

  const CliRun r = boxcast("inspect PACKS/ --html report.html");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("library report written to report.html"), std::string::npos) << r.err;
  const std::string page = slurp(dir_ / "report.html");
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  for (const char* field : {"Wavefront OBJ", "triangles", "materials", "clips", "colour error"})
    EXPECT_NE(page.find(field), std::string::npos) << field;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  // Drawn: the screenshot shows the difference images' grey where impostor and mesh both cover.
  ASSERT_TRUE(chromium("--screenshot=shot.png --window-size=1200,1600 'file://" +
                           (dir_ / "report.html").string() + "'",
                       dir_ / "chromium_stdout.txt"));
  ASSERT_TRUE(fs::is_regular_file(dir_ / "shot.png"));
  auto shot = openImage(dir_ / "shot.png", "cannot read the screenshot");
  const int w = shot->format().width, h = shot->format().height;
  ASSERT_EQ(w, 1200);
  std::vector<float> rgb(size_t(w) * size_t(h) * 3);
  readImagePixels(*shot, dir_ / "shot.png", 3, rgb.data(), "cannot read the screenshot");
  // Not blank: pixels other than the page's own background (its top-left corner); a page that
  // failed to draw is one colour.
  size_t not_background = 0, covered = 0;
  auto near = [](const float* p, const float c[3]) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(p[k] - c[k]) * 255.0f > 3.0f) return false;
    return true;
  };
  const float covered_colour[3] = {cli::kCoveredColour[0] / 255.0f, cli::kCoveredColour[1] / 255.0f,
                                   cli::kCoveredColour[2] / 255.0f};
  for (size_t p = 0; p < size_t(w) * size_t(h); ++p) {
    not_background += !near(&rgb[3 * p], &rgb[0]);
    covered += near(&rgb[3 * p], covered_colour);
  }
  std::printf("screenshot: %zu of %d pixels not background, %zu the difference images' grey\n",
              not_background, w * h, covered);
  EXPECT_GT(not_background, size_t(w) * size_t(h) / 10) << "the page looks blank";
  EXPECT_GT(covered, size_t(3 * 3 * 500)) << "the difference images are not drawn";

  // The order each sort must give, from the packs' own reports.
  std::vector<Worst> worst;
  for (const PackIndexEntry& e : readPackIndex(dir_ / "PACKS")) {
    Worst w_{e.name};
    for (const RepresentationReport& rep : readPack(dir_ / "PACKS" / e.folder).manifest.report)
      if (rep.view_count > 0) {
        w_.iou = std::min(w_.iou, rep.silhouette_iou);
        w_.colour = std::max(w_.colour, rep.color_error);
      }
    worst.push_back(w_);
  }
  ASSERT_EQ(worst.size(), 3u);
  auto order = [&](auto less) {
    std::vector<Worst> sorted = worst;
    std::sort(sorted.begin(), sorted.end(), less);
    std::vector<std::string> names;
    for (const Worst& s : sorted) names.push_back(s.name);
    return names;
  };
  // The page holds each figure to 6 decimals.
  auto rounded = [](double v) { return std::round(v * 1e6); };
  const std::vector<std::string> by_iou = order([&](const Worst& a, const Worst& b) {
    return rounded(a.iou) != rounded(b.iou) ? rounded(a.iou) < rounded(b.iou) : a.name < b.name;
  });
  const std::vector<std::string> by_colour = order([&](const Worst& a, const Worst& b) {
    return rounded(a.colour) != rounded(b.colour) ? rounded(a.colour) > rounded(b.colour)
                                                  : a.name < b.name;
  });
  for (const Worst& s : worst)
    std::printf("%-6s worst IoU %.6f, worst colour %.6f\n", s.name.c_str(), s.iou, s.colour);
  EXPECT_NE(by_iou, by_colour) << "the library does not tell the two sorts apart";

  EXPECT_EQ(cardOrder("name"), (std::vector<std::string>{"ball", "block", "ring"}));
  EXPECT_EQ(cardOrder("iou"), by_iou);
  EXPECT_EQ(cardOrder("color"), by_colour);

  // Bad input: one line naming the file, exit 2, and the page that was there stays.
  const CliRun not_library = boxcast("inspect LIB/ --html other.html");
  EXPECT_EQ(not_library.status, 2);
  EXPECT_NE(not_library.err.find("index.json"), std::string::npos) << not_library.err;
  EXPECT_EQ(std::count(not_library.err.begin(), not_library.err.end(), '\n'), 1) << not_library.err;
  EXPECT_FALSE(fs::exists(dir_ / "other.html"));
  write("PACKS/ring/manifest.json", "{");
  const CliRun broken = boxcast("inspect PACKS/ --html report.html");
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.err.find("manifest.json"), std::string::npos) << broken.err;
  EXPECT_EQ(std::count(broken.err.begin(), broken.err.end(), '\n'), 1) << broken.err;
  EXPECT_EQ(slurp(dir_ / "report.html"), page);
}

}  // namespace
}  // namespace boxcast::test
