// boxcast view PACK [--mesh MESH]: a window that shows a pack's impostor, its mesh, or their
// difference (red: the mesh shows and the impostor does not; green: the reverse), orbited and zoomed
// as the render window is. 1/2/3 (or M) pick the mode, R switches planar / cube where both are
// baked, P saves a screenshot; the title gives the current view's silhouette IoU and the frame ms.
// `--screenshot FILE --frames N` makes it scriptable (and testable under Xvfb).
#include <chrono>
#include <cstdio>
#include <memory>

#include "baker/mesh_loader.h"
#include "cli_common.h"
#include "contact_sheet.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "runtime/image_files.h"
#include "runtime/image_metrics.h"
#include "runtime/window.h"

namespace boxcast::cli {
namespace {

struct ViewOptions {
  std::string pack;
  std::string mesh;
  std::string representation = "auto";
  std::string mode = "impostor";
  int width = 800, height = 600;
  int frames = 0;
  std::string screenshot;
};

enum class ViewMode { impostor, mesh, difference };
constexpr const char* kModeNames[] = {"impostor", "mesh", "difference"};

ViewMode modeFromName(const std::string& name) {
  for (int m = 0; m < 3; ++m)
    if (name == kModeNames[m]) return ViewMode(m);
  throw InputError("--mode", "expected impostor, mesh or difference, got '" + name + "'");
}

// What the window presented, or (nothing was: minimised) the image it was given.
const ColorImage& presented(const Window& window, const ColorImage& shown) {
  return window.presentedImage().rgba.empty() ? shown : window.presentedImage();
}

int runView(const ViewOptions& o) {
  ViewMode mode = modeFromName(o.mode);
  const Representation first = representationFromName("--representation", o.representation);
  if (o.frames < 0) throw InputError("--frames", "expected a count >= 0 (0: until the window is closed)");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError(o.width < 16 || o.width > 8192 ? "--width" : "--height", "expected 16..8192");
  const Pack pack = readPack(o.pack);
  const std::filesystem::path mesh_path(o.mesh.empty() ? pack.manifest.source_mesh : o.mesh);
  std::error_code error;
  if (o.mesh.empty() && !std::filesystem::is_regular_file(mesh_path, error))
    throw InputError(o.pack, "its source mesh " + mesh_path.string() + " is not there (give --mesh)");
  const TriangleMesh mesh = loadMesh(mesh_path);

  VulkanContext ctx(Window::contextOptions());
  Window window(ctx, uint32_t(o.width), uint32_t(o.height), "boxcast view");
  Renderer renderer(ctx, uint32_t(o.width), uint32_t(o.height));
  // Every representation the pack has, as its own pack index; `auto` picks which one shows first.
  std::vector<uint32_t> packs;
  std::vector<bool> cube;
  packs.push_back(renderer.addPack(pack, glm::vec3(1.0f), first));
  cube.push_back(renderer.pack(packs[0]).cube);
  const bool has_other = cube[0] ? pack.planar.resolution > 0 || pack.planar_atlas.resolution > 0 : pack.cube.has_value();
  if (has_other) {
    packs.push_back(renderer.addPack(pack, glm::vec3(1.0f), cube[0] ? Representation::planar : Representation::cube));
    cube.push_back(!cube[0]);
  }
  size_t shown_pack = 0;
  const uint32_t mesh_index = renderer.addMesh(mesh);

  Camera camera = cameraFor(pack.manifest.box, glm::vec3(1.0f, 0.6f, 1.0f));
  ColorImage shown;
  int frames = 0, screenshots = 0;
  auto last = std::chrono::steady_clock::now();
  while (window.open() && (o.frames == 0 || frames < o.frames)) {
    window.pollEvents();
    const auto now = std::chrono::steady_clock::now();
    window.moveCamera(camera, std::chrono::duration<double>(now - last).count());
    for (int m = 0; m < 3; ++m)
      if (window.keyTapped(char('1' + m))) mode = ViewMode(m);
    if (window.keyTapped('M')) mode = ViewMode((int(mode) + 1) % 3);
    if (window.keyTapped('R')) shown_pack = (shown_pack + 1) % packs.size();

    const ViewPair pair = renderViewPair(renderer, camera, packs[shown_pack], uint32_t(packs.size()), mesh_index,
                                         groundTruthTint(mesh));
    const double iou = pair.iou;
    shown = mode == ViewMode::impostor ? onBackground(pair.impostor)
            : mode == ViewMode::mesh   ? onBackground(pair.mesh)
                                       : differenceImage(pair.impostor, pair.mesh);
    // Screenshots are the swapchain image as presented (Window::presentedImage).
    const bool key_shot = window.screenshotRequested();
    const bool last_shot = !o.screenshot.empty() && (o.frames == 0 || frames + 1 == o.frames);
    window.presentImage(renderer, shown, key_shot || last_shot);
    if (key_shot) {
      const std::string name = "boxcast_view_" + std::to_string(screenshots++) + ".png";
      writeColorImage(name, presented(window, shown));
      std::printf("screenshot: %s\n", name.c_str());
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - last).count();
    last = std::chrono::steady_clock::now();
    char title[320];
    std::snprintf(title, sizeof title,
                  "boxcast view %s: %s (%s)  IoU %.4f  colour %.1f levels  %.1f ms  [drag: orbit, scroll: zoom, "
                  "1/2/3 or M: impostor/mesh/difference, R: planar/cube, P: screenshot]",
                  std::filesystem::path(o.pack).filename().c_str(), kModeNames[int(mode)],
                  cube[shown_pack] ? "cube" : "planar", iou, pair.color_error, ms);
    window.setTitle(title);
    std::fprintf(stderr, "%s\n", title);
    ++frames;
  }
  if (!o.screenshot.empty() && !shown.rgba.empty()) writeColorImage(o.screenshot, presented(window, shown));
  return validationStatus(ctx);
}

}  // namespace

Runner addViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "look at a pack in a window: impostor, mesh, or their difference");
  cmd->add_option("pack", o->pack, "pack folder")->required();
  cmd->add_option("--mesh", o->mesh, "the mesh to compare with (default: the pack's source)");
  cmd->add_option("--representation", o->representation, "the representation shown first: auto, planar or cube");
  cmd->add_option("--mode", o->mode, "the mode shown first: impostor, mesh or difference");
  cmd->add_option("--width", o->width, "window width");
  cmd->add_option("--height", o->height, "window height");
  cmd->add_option("--frames", o->frames, "frames to show, then close (0: until the window is closed)");
  cmd->add_option("--screenshot", o->screenshot, "save the last frame shown here (PNG)");
  return [o] { return runView(*o); };
}

}  // namespace boxcast::cli
