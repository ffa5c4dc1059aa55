// boxcast render --pack PACK [--mesh MESH] [--mode impostor|mesh]: one object, one camera.
// `--mode mesh` rasterises the source mesh with the same camera and shading: the ground truth.
#include <cstdio>
#include <memory>
#include <optional>

#include "baker/mesh_loader.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "runtime/image_files.h"
#include "runtime/renderer.h"
#include "runtime/window.h"

namespace boxcast::cli {
namespace {

struct RenderOptions {
  std::string pack;
  std::string mesh;
  std::string mode = "impostor";
  std::string eye, target;
  float fov = 45.0f;
  int width = 640, height = 480;
  std::string out, depth_out;
  int linear_steps = 10, refine_steps = 8;
  bool window = false;
  int frames = 0;
  std::string screenshot;
  bool stats = false;
};

constexpr glm::vec3 kObjectAlbedo{0.75f, 0.72f, 0.68f};

int runRender(const RenderOptions& o) {
  if (o.mode != "impostor" && o.mode != "mesh")
    throw InputError("--mode", "expected impostor or mesh, got '" + o.mode + "'");
  if (o.width < 1 || o.width > 8192 || o.height < 1 || o.height > 8192)
    throw InputError("--width/--height", "expected 1..8192");
  if (!(o.fov > 0.5f && o.fov < 179.0f)) throw InputError("--fov", "expected 0.5..179 degrees");
  if (o.linear_steps < 1 || o.linear_steps > 1024 || o.refine_steps < 0 || o.refine_steps > 64)
    throw InputError("--linear-steps/--refine-steps", "expected 1..1024 and 0..64");
  if (!o.window && o.out.empty() && o.depth_out.empty())
    throw InputError("render", "nothing to do: give --out IMAGE, --depth-out DEPTH.exr or --window");

  // Flags first, so a bad flag is named even when the pack is bad too.
  const std::optional<glm::vec3> eye =
      o.eye.empty() ? std::nullopt : std::optional(parseVec3("--eye", o.eye));
  const std::optional<glm::vec3> target =
      o.target.empty() ? std::nullopt : std::optional(parseVec3("--target", o.target));

  const Pack pack = readPack(o.pack);
  const Box& box = pack.manifest.box;
  Camera camera;
  camera.target = target.value_or(box.centre());
  camera.eye = eye.value_or(box.centre() + glm::normalize(glm::vec3(1.0f, 0.7f, 1.3f)) *
                                               (1.6f * box.diagonal()));
  if (glm::length(camera.eye - camera.target) <= 0.0f)
    throw InputError("--eye/--target", "the eye and the target are the same point");
  camera.fov_y_degrees = o.fov;
  camera.near_plane = 0.002f * box.diagonal();

  TriangleMesh mesh;
  if (o.mode == "mesh") mesh = loadMesh(o.mesh.empty() ? pack.manifest.source_mesh : o.mesh);

  VulkanContext ctx(o.window ? Window::contextOptions() : ContextOptions{});
  std::unique_ptr<Window> window;
  if (o.window)
    window = std::make_unique<Window>(ctx, uint32_t(o.width), uint32_t(o.height), "boxcast render");
  Renderer renderer(ctx, uint32_t(o.width), uint32_t(o.height),
                    ImpostorVariant{o.linear_steps, o.refine_steps});
  FrameInput frame;
  frame.camera = camera;
  VisibleSet visible;
  if (o.mode == "impostor") {
    renderer.addPack(pack, kObjectAlbedo);
    visible.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
    visible.pack_offsets = {0, 1};
    frame.impostors = &visible;
  } else {
    frame.meshes.push_back({renderer.addMesh(mesh), glm::mat4(1.0f), kObjectAlbedo});
  }

  if (window) return runViewerLoop(*window, renderer, frame, {o.frames, o.screenshot});

  renderer.render(frame);  // the first draw compiles the pipeline; time the second
  renderer.render(frame);
  if (!o.out.empty()) writeColorImage(o.out, renderer.readColor());
  if (!o.depth_out.empty())
    writeDepthImage(o.depth_out, renderer.width(), renderer.height(), renderer.readViewDepth());
  const PassTimes& t = renderer.lastPassTimes();
  std::printf("rendered %s (%s, %dx%d) on %s: frame %.2f ms (meshes %.2f, impostors %.2f)\n",
              o.pack.c_str(), o.mode.c_str(), o.width, o.height, ctx.deviceName().c_str(),
              t.total_ms, t.mesh_ms, t.impostor_ms);
  return 0;
}

}  // namespace

Runner addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "render a pack (impostor) or its mesh (ground truth)");
  cmd->add_option("--pack", o->pack, "pack folder")->required();
  cmd->add_option("--mesh", o->mesh, "mesh for --mode mesh (default: the pack's source mesh)");
  cmd->add_option("--mode", o->mode, "impostor or mesh");
  cmd->add_option("--eye", o->eye, "camera position X,Y,Z");
  cmd->add_option("--target", o->target, "camera target X,Y,Z");
  cmd->add_option("--fov", o->fov, "vertical field of view, degrees");
  cmd->add_option("--width", o->width, "image width (px)");
  cmd->add_option("--height", o->height, "image height (px)");
  cmd->add_option("--out", o->out, "colour image (PNG), alpha 0 where nothing is hit");
  cmd->add_option("--depth-out", o->depth_out, "view depth (EXR, world units, +inf = background)");
  cmd->add_option("--linear-steps", o->linear_steps, "linear search steps");
  cmd->add_option("--refine-steps", o->refine_steps, "binary refinement steps");
  cmd->add_flag("--window", o->window, "show in a window instead");
  cmd->add_option("--frames", o->frames, "with --window: close after N frames (0 = run until closed)");
  cmd->add_option("--screenshot", o->screenshot, "with --window: save the last frame here");
  return [o] { return runRender(*o); };
}

}  // namespace boxcast::cli
