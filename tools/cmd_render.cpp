// boxcast render (SCENE.json | --pack PACK [--mesh MESH]) [--mode impostor|mesh|raytrace]: a scene
// file, or one object seen by one camera. `--mode mesh` rasterises the source mesh with the same
// camera and shading: the ground truth, and of an animated pack the mesh of the frame shown at each
// frame's time; with a scene it draws every instance as its pack's source mesh
// (scene_runner/pack_meshes.h). Both paths run through runScene. `--mode raytrace` traces the same
// scene's meshes on the CPU (raytraceScene), with the effects: the ground truth of the effects.
#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "cli_common.h"
#include "core/input_error.h"
#include "core/pack.h"
#include "runtime/gpu_assets.h"
#include "scene_flags.h"
#include "scene_runner/pack_meshes.h"
#include "scene_runner/raytrace_scene.h"

namespace boxcast::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string pack;
  std::string mesh;
  std::string mode = "impostor";
  std::string representation = "auto";
  std::string eye, target;
  float fov = 45.0f;
  int width = 640, height = 480;
  int linear_steps = kDefaultLinearSteps, refine_steps = kDefaultRefineSteps;
  std::string search = searchMethodName(kDefaultSearch);
  std::string effects;
  SceneRunOptions run;
  CLI::Option* mode_flag = nullptr;
  CLI::Option* effects_flag = nullptr;
  CLI::Option* width_flag = nullptr;
  CLI::Option* height_flag = nullptr;
  CLI::Option* frames_flag = nullptr;
  CLI::Option* search_flag = nullptr;
  CLI::Option* linear_flag = nullptr;
  CLI::Option* refine_flag = nullptr;
  // The one-object flags, which a scene file's own camera, packs and meshes replace.
  std::vector<CLI::Option*> single_object_flags;
};

// --search, --linear-steps and --refine-steps: what the flags give (a scene file's "march" unless
// they are on the command line).
void applyMarchFlags(const RenderOptions& o, Scene& scene) {
  if (o.search_flag->count()) scene.search = *searchMethodFromName(o.search);
  if (o.linear_flag->count()) scene.linear_steps = o.linear_steps;
  if (o.refine_flag->count()) scene.refine_steps = o.refine_steps;
}

// Whether the pack holds a rig's clips, whose ground truth is posed per instance.
bool rigAnimated(const Pack& pack) { return pack.manifest.animation && pack.manifest.animation->source == "rig"; }

// One object at the origin, seen from --eye (default: off a diagonal, far enough to see it all).
Scene singleObjectScene(const RenderOptions& o, const Pack& pack) {
  const std::optional<glm::vec3> eye =
      o.eye.empty() ? std::nullopt : std::optional(parseVec3("--eye", o.eye));
  const std::optional<glm::vec3> target =
      o.target.empty() ? std::nullopt : std::optional(parseVec3("--target", o.target));
  const Box& box = pack.manifest.box;
  Scene scene;
  scene.camera.target = target.value_or(box.centre());
  scene.camera.eye = eye.value_or(box.centre() + glm::normalize(glm::vec3(1.0f, 0.7f, 1.3f)) *
                                                     (1.6f * box.diagonal()));
  if (glm::length(scene.camera.eye - scene.camera.target) <= 0.0f)
    throw InputError("--eye/--target", "the eye and the target are the same point");
  scene.camera.fov_y_degrees = o.fov;
  scene.camera.near_plane = 0.002f * box.diagonal();
  scene.width = o.width;
  scene.height = o.height;
  applyMarchFlags(o, scene);
  if (o.effects_flag->count()) listEffects(scene, parseEffectList(o.effects, "--effects"));
  // A rig's clips are posed per instance (scene_runner/pack_meshes.h): its ground truth is the
  // pack's one instance drawn as its mesh, not a scene mesh.
  if (o.mode == "impostor" || (o.mesh.empty() && rigAnimated(pack))) {
    scene.packs.push_back({o.pack, glm::vec3(1.0f), o.representation});
    SceneInstanceSet one;
    one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
    scene.instance_sets.push_back(one);
  } else {
    // The mesh in the colours the bake gave the pack (its materials and textures, or grey).
    SceneMesh mesh{o.mesh.empty() ? pack.manifest.source_mesh : o.mesh, glm::mat4(1.0f), glm::vec3(1.0f)};
    mesh.source_colours = true;
    mesh.animation = packMeshAnimation(pack, !o.mesh.empty());
    if (o.mode == "raytrace") mesh.material = Material{};  // a --pack render has no scene to give one
    scene.meshes.push_back(mesh);
  }
  return scene;
}

int runRender(const RenderOptions& o) {
  representationFromName("--representation", o.representation);  // checked before any work
  if (o.mode != "impostor" && o.mode != "mesh" && o.mode != "raytrace")
    throw InputError("--mode", "expected impostor, mesh or raytrace, got '" + o.mode + "'");
  if (o.effects_flag->count()) parseEffectList(o.effects, "--effects");  // named before any work
  const bool raytrace = o.mode == "raytrace";
  if (o.width < 1 || o.width > 8192 || o.height < 1 || o.height > 8192)
    throw InputError("--width/--height", "expected 1..8192");
  if (!(o.fov > 0.5f && o.fov < 179.0f)) throw InputError("--fov", "expected 0.5..179 degrees");
  if (o.linear_steps < 1 || o.linear_steps > 1024 || o.refine_steps < 0 || o.refine_steps > 64)
    throw InputError("--linear-steps/--refine-steps", "expected 1..1024 and 0..64");
  if (!searchMethodFromName(o.search))
    throw InputError("--search", unknownSearchMethod(o.search));
  if (o.scene.empty() == o.pack.empty())
    throw InputError("render", "give a scene file or --pack PACK (one of them)");
  if (!o.run.window && o.run.out.empty() && o.run.depth_out.empty() && !o.run.stats &&
      o.run.stats_json.empty())
    throw InputError("render", "nothing to do: give --out IMAGE, --depth-out, --stats or --window");
  checkSceneRunFlags(o.run);
  if (raytrace) checkRaytraceRunFlags(o.run);
  SceneRunOptions run = o.run;
  if (run.window && !o.frames_flag->count()) run.frames = 0;  // a window runs until closed
  if (!o.scene.empty()) {
    for (const CLI::Option* flag : o.single_object_flags)
      if (flag->count() && flag != o.mode_flag)
        throw InputError(flag->get_name(), "not used with a scene file (the scene gives the camera, packs and meshes)");
    Scene scene = loadScene(o.scene);
    if (o.width_flag->count()) scene.width = o.width;
    if (o.height_flag->count()) scene.height = o.height;
    applyMarchFlags(o, scene);
    if (o.effects_flag->count()) listEffects(scene, parseEffectList(o.effects, "--effects"));
    if (raytrace) return raytraceScene(scene, run);
    checkEffectsRasterised(scene.effects, o.effects_flag->count() ? "--effects" : o.scene + ": field 'effects'",
                           o.mode == "mesh");
    run.packs_as_meshes = o.mode == "mesh";
    return runScene(scene, run);
  }
  if (!o.mesh.empty() && o.mode == "impostor")
    throw InputError("--mesh", "only with --mode mesh or raytrace (the impostor comes from --pack)");
  if (!raytrace && o.effects_flag->count())
    checkEffectsRasterised(parseEffectList(o.effects, "--effects"), "--effects", o.mode == "mesh");
  if (!o.eye.empty()) parseVec3("--eye", o.eye);  // a bad flag is named before a bad pack
  if (!o.target.empty()) parseVec3("--target", o.target);
  Pack pack = readPack(o.pack);
  const Scene scene = singleObjectScene(o, pack);
  const bool posed = o.mesh.empty() && rigAnimated(pack);
  run.packs_as_meshes = posed && o.mode == "mesh";
  if (raytrace) return raytraceScene(scene, run);
  std::vector<Pack> packs;
  if (o.mode == "impostor" || posed) packs.push_back(std::move(pack));
  return runScene(scene, run, std::move(packs));
}

}  // namespace

Runner addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "render a scene, or a pack (impostor) or its mesh (ground truth: rasterised or ray-traced)");
  cmd->add_option("scene", o->scene, "scene file (JSON, see docs/COMMANDS.md)");
  cmd->add_option("--pack", o->pack, "pack folder");
  o->single_object_flags = {
      cmd->add_option("--mesh", o->mesh, "mesh for --mode mesh (default: the pack's source mesh)"),
      o->mode_flag = cmd->add_option("--mode", o->mode,
                                     "impostor, mesh (the rasterised mesh; a scene's instances each as its pack's "
                                     "source mesh) or raytrace (the CPU ray tracer of the mesh)"),
      cmd->add_option("--representation", o->representation, "auto (the one whose bake report measures better), planar or cube"),
      cmd->add_option("--eye", o->eye, "camera position X,Y,Z"),
      cmd->add_option("--target", o->target, "camera target X,Y,Z"),
      cmd->add_option("--fov", o->fov, "vertical field of view, degrees")};
  std::tie(o->width_flag, o->height_flag) = addImageSizeFlags(cmd, o->width, o->height);
  o->effects_flag = cmd->add_option("--effects", o->effects,
                                    "comma-separated effects, replacing a scene's list: self-shadowing, shadows, "
                                    "reflection, refraction, absorption, animation (--mode mesh draws shadows and "
                                    "animation only)");
  o->search_flag = cmd->add_option("--search", o->search, "search method: " + searchMethodNames() + " (default " +
                                           searchMethodName(kDefaultSearch) + ")");
  o->linear_flag = cmd->add_option("--linear-steps", o->linear_steps, "linear search steps (default " + std::to_string(kDefaultLinearSteps) + ")");
  o->refine_flag = cmd->add_option("--refine-steps", o->refine_steps, "refinement steps (default " + std::to_string(kDefaultRefineSteps) + ")");
  o->frames_flag = addSceneRunFlags(
      cmd, o->run, "colour image (PNG; alpha 0 where nothing is hit); with several frames a pattern like f_%04d.png");
  return [o] { return runRender(*o); };
}

}  // namespace boxcast::cli
