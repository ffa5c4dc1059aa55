// The window path under a private Xvfb: `render --window --frames N --screenshot` opens a GLFW
// window, presents frames through the swapchain, and its last frame, read back from the swapchain
// image as presented, matches the headless render of the same view. In process: a loop of
// resizes and a hide and show (what minimising is to X11: the window manager unmaps it) keep
// presenting what the renderer draws, one "rendered" semaphore per swapchain image, under
// validation.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "baker/bake_pack.h"
#include "demo_scenes/shapes.h"
#include "private_x_server.h"
#include "render_compare.h"
#include "runtime/window.h"

namespace boxcast::test {
namespace {

std::vector<uint8_t> readRgba(const std::filesystem::path& path, int& w, int& h) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  w = spec.width;
  h = spec.height;
  std::vector<uint8_t> px(size_t(w) * h * 4);
  in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data());
  return px;
}

TEST(Window, ScreenshotOfPresentedFramesMatchesHeadlessRender) {
  PrivateXServer x;
  ASSERT_FALSE(x.display().empty()) << "could not start Xvfb (Debian package xvfb)";
  const auto dir = scratchFolder("window");
  bakePackFromMesh(makeTorus(1.0f, 0.4f, 64, 32), "torus", dir / "pack", PlanarBakeSettings{});
  const std::string common = std::string("'") + BOXCAST_EXE + "' render --pack '" +
                             (dir / "pack").string() + "' --eye 2,1.5,3 --width 320 --height 240";
  const std::string windowed = "DISPLAY=" + x.display() + " BOXCAST_VALIDATION=1 " + common +
                               " --window --frames 4 --screenshot '" + (dir / "window.png").string() + "'";
  const std::string headless = "env -u DISPLAY BOXCAST_VALIDATION=1 " + common + " --out '" + (dir / "headless.png").string() + "'";
  ASSERT_EQ(std::system(windowed.c_str()), 0);
  ASSERT_EQ(std::system(headless.c_str()), 0);

  int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
  const auto a = readRgba(dir / "window.png", w1, h1);
  const auto b = readRgba(dir / "headless.png", w2, h2);
  ASSERT_EQ(w1, 320);
  ASSERT_EQ(h1, 240);
  ASSERT_EQ(w1, w2);
  ASSERT_EQ(h1, h2);
  size_t covered = 0, differing = 0;
  for (size_t p = 0; p < a.size() / 4; ++p) {
    covered += b[p * 4 + 3] > 0;
    for (int c = 0; c < 4; ++c)
      if (std::abs(int(a[p * 4 + c]) - int(b[p * 4 + c])) > 2) {
        ++differing;
        break;
      }
  }
  EXPECT_GT(covered, 5000u);
  EXPECT_LE(differing, covered / 200) << differing << " of " << covered << " pixels differ";
}

// The flock in a window: the scene runner advances it each presented frame and polls the
// predator's key (F), under validation; the screenshot shows the school.
TEST(Window, FlockDemoRunsInAWindow) {
  PrivateXServer x;
  ASSERT_FALSE(x.display().empty()) << "could not start Xvfb (Debian package xvfb)";
  const auto dir = scratchFolder("window_flock");
  const std::string cmd = "DISPLAY=" + x.display() + " BOXCAST_VALIDATION=1 '" + BOXCAST_EXE +
                          "' demo flock --boids 300 --width 320 --height 240 --window --frames 4 --screenshot '" +
                          (dir / "flock.png").string() + "' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  int w = 0, h = 0;
  const auto px = readRgba(dir / "flock.png", w, h);
  ASSERT_EQ(w, 320);
  ASSERT_EQ(h, 240);
  // The water is one colour; fish and rocks are not.
  size_t other = 0;
  for (size_t p = 0; p < px.size() / 4; ++p)
    other += std::abs(int(px[p * 4]) - int(px[0])) + std::abs(int(px[p * 4 + 2]) - int(px[2])) > 12;
  EXPECT_GT(other, 2000u) << "the school and its rocks should show";
  std::filesystem::remove_all(dir);
}

// Pixels (of `covered` where the offscreen frame drew something) whose RGBA differ by more than 2.
size_t differingPixels(const ColorImage& a, const ColorImage& b, size_t& covered) {
  size_t differing = 0;
  covered = 0;
  for (size_t p = 0; p < a.rgba.size() / 4; ++p) {
    covered += b.rgba[p * 4 + 3] > 0;
    for (int c = 0; c < 4; ++c)
      if (std::abs(int(a.rgba[p * 4 + c]) - int(b.rgba[p * 4 + c])) > 2) {
        ++differing;
        break;
      }
  }
  return differing;
}

TEST(Window, ResizeLoopAndHideShowPresentWhatTheRendererDraws) {
  PrivateXServer x;
  ASSERT_FALSE(x.display().empty()) << "could not start Xvfb (Debian package xvfb)";
  ::setenv("DISPLAY", x.display().c_str(), 1);
  ContextOptions options = Window::contextOptions();
  options.validation = true;
  VulkanContext ctx(options);
  {
    Window window(ctx, 160, 120, "boxcast window test", /*vsync=*/false);
    Renderer renderer(ctx, 160, 120);
    FrameInput frame;
    frame.camera.eye = {2.0f, 1.5f, 3.0f};
    frame.meshes.push_back({renderer.addMesh(makeTorus(1.0f, 0.4f, 48, 24)), glm::mat4(1.0f), glm::vec3(0.8f, 0.5f, 0.3f)});

    // Presents until the swapchain has the size asked for (the X server applies it at once; GLFW
    // hears of it at the next event poll), then compares what was presented with the frame.
    auto presentAt = [&](uint32_t w, uint32_t h) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
      for (int attempt = 0; attempt < 20; ++attempt) {
        window.pollEvents();
        window.present(renderer, frame, /*capture=*/true);
        const VkExtent2D e = window.swapchainExtent();
        if (e.width == w && e.height == h && window.presentedImage().width == w) break;
      }
      ASSERT_EQ(window.presentedImage().width, w);
      ASSERT_EQ(window.presentedImage().height, h);
      EXPECT_GE(window.swapchainImageCount(), 2u);
      EXPECT_EQ(window.renderedSemaphoreCount(), window.swapchainImageCount());
      const ColorImage offscreen = renderer.readColor();
      ASSERT_EQ(offscreen.width, w);
      size_t covered = 0;
      const size_t differing = differingPixels(window.presentedImage(), offscreen, covered);
      EXPECT_GT(covered, size_t(w) * h / 20);
      EXPECT_LE(differing, covered / 200) << differing << " of " << covered << " pixels differ";
    };
    presentAt(160, 120);
    for (const auto& [w, h] : {std::pair{240u, 180u}, {96u, 64u}, {300u, 100u}, {97u, 131u}, {160u, 120u}}) {
      window.setSize(w, h);
      presentAt(w, h);
    }
    window.hide();
    for (int f = 0; f < 5; ++f) {
      window.pollEvents();
      window.present(renderer, frame, true);
    }
    window.show();
    window.setSize(200, 150);
    presentAt(200, 150);
  }
  EXPECT_EQ(ctx.validationErrors(), 0u);
}

}  // namespace
}  // namespace boxcast::test
