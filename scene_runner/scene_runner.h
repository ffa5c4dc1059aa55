// Runs a Scene: loads its packs and meshes, advances its simulations (demo_scenes/simulation.h),
// culls and sorts, renders N frames headless (or in a window), writes images and statistics.
// `render --pack` builds a one-object Scene and comes through here too, so both paths behave the
// same; the command line (tools/scene_flags.h) only fills SceneRunOptions from its flags.
#pragma once

#include <string>
#include <vector>

#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "scene/scene.h"
#include "scene_runner/validation_status.h"

namespace boxcast {

struct SceneRunOptions {
  int frames = 1;
  double frames_per_second = 30.0;
  std::string out;         // the last frame's image, or a printf pattern with %d for every frame
  std::string depth_out;   // view depth of the last frame (EXR)
  bool window = false;
  std::string screenshot;  // window: the last frame
  bool stats = false;      // print statistics
  std::string stats_json;  // write statistics
  bool count_fragments = false;
  bool write_depth = true;    // false: the baseline without depth output (for overdraw numbers)
  bool frag_depth = false;    // true depth by gl_FragDepth instead of the nearest-hit buffer
  // Front-to-back batches of the impostor pass with a depth update between them (Renderer::
  // setOcclusionBatches): 0 = the renderer's choice (with the nearest-hit buffer, a number that
  // grows with the crowd, Renderer::auto_batches_; with gl_FragDepth, one).
  int occlusion_batches = 0;
  // Headless runs of several frames print a progress line on stderr this often (seconds).
  double progress_seconds = 3.0;
  // Headless: the simulations' action (Simulation::trigger) at the first frame at or after this
  // time (s), e.g. the flock's predator released mid-run; < 0: never. A window triggers on a key.
  double trigger_at_s = -1.0;
  std::string trigger_action = "predator";
  // The ground truth of the scene: every pack's instances drawn as the pack's source mesh, each
  // with its transform and animation frame (scene_runner/pack_meshes.h), and no impostor.
  bool packs_as_meshes = false;
};

// What a headless run measured (the figures --stats prints), for a program or bench that runs a
// scene and wants them as numbers.
struct SceneRunStats {
  std::string device;
  int frames = 0;
  double frame_ms_median = 0.0;     // GPU timestamps
  double impostor_ms_median = 0.0, mesh_ms_median = 0.0;
  double shadow_ms_median = 0.0;    // the shadow map's pass (`shadows`; 0 without it)
  double cpu_simulation_ms = 0.0;   // the simulations' advance, per frame (median)
  double cpu_visibility_ms = 0.0;   // cull and sort, per frame (median)
  size_t instances_total = 0, instances_drawn = 0;
};

// Refuses options that the chosen way of running would ignore (--out with --window, --screenshot
// without it, ...), so that nothing a user asked for is silently dropped. runScene calls it too;
// a command calls it first to name a bad combination before any work. Errors name the flag.
void checkSceneRunFlags(const SceneRunOptions& options);

// `packs` may hold the scene's packs already read (same order as scene.packs); else they are read.
// Returns the process exit status (validationStatus at the end).
// Headless runs fill `stats` when given.
int runScene(const Scene& scene, const SceneRunOptions& options, std::vector<Pack> packs = {},
             SceneRunStats* stats = nullptr);

// The animation frame an instance of phase phase_s shows at time_s of a pack whose one looping
// clip has frame_count frames at frames_per_second (a deformation's or a sequence's): framePick's
// choice (core/clip_playback.h), and what an animated SceneMesh shows, at phase 0.
int animationFrameAt(double time_s, float phase_s, int frame_count, int frames_per_second);

// A scene mesh's source loaded: a file, or procedural:sphere|cube|torus, or the generator of a demo
// pack (asteroid:K, fish_slender, fish_deep, bird). And the frames of a scene mesh: one, or every
// frame of its animation. Both throw InputError naming the source.
TriangleMesh sceneMesh(const std::string& source);
std::vector<TriangleMesh> sceneMeshFrames(const SceneMesh& mesh);

// The impostor pass draws every effect (shaders/impostor_effects.glsl, impostor_optics.glsl, the
// shadow map of runtime/shadow_pass.h). The mesh pass (mesh_mode) draws `animation` and `shadows`
// only: a scene or flag that asks it for another is refused, naming `source` (the flag or field
// that asked), rather than rendered without it.
void checkEffectsRasterised(const std::vector<std::string>& effects, const std::string& source, bool mesh_mode);

// The file name for frame f of `pattern` (printf-style with one %d), or the pattern itself.
std::string framePath(const std::string& pattern, int frame);

}  // namespace boxcast
