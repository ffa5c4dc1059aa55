// Runs a Scene: loads its packs and meshes, simulates, culls and sorts, renders N frames headless
// (or in a window), writes images and statistics. `render --pack` builds a one-object Scene and
// comes through here too, so both paths behave the same.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/pack.h"
#include "runtime/scene.h"

namespace boxcast::cli {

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
  // setOcclusionBatches): 0 = the renderer's default (nearest-hit 8, gl_FragDepth 1).
  int occlusion_batches = 0;
  // Headless runs of several frames print a progress line on stderr this often (seconds).
  double progress_seconds = 3.0;
};

// --width and --height (the image's size in pixels) into `width` and `height`. Returns the two
// options, for a command that tells a given size from its default (->count()).
std::pair<CLI::Option*, CLI::Option*> addImageSizeFlags(CLI::App* cmd, int& width, int& height);

// The flags every scene-running command shares: --out (its help text `out_help`, which names the
// command's default), --depth-out, --window, --screenshot, --stats, --stats-json,
// --count-fragments, --no-depth-output, --frag-depth, --occlusion-batches. Returns --frames, whose
// default differs per command (the caller checks ->count()).
CLI::Option* addSceneRunFlags(CLI::App* cmd, SceneRunOptions& run, const std::string& out_help);

// Refuses flags that the chosen way of running would ignore (--out with --window, --screenshot
// without it, ...), so that nothing a user asked for is silently dropped. runScene calls it too;
// a command calls it first to name a bad combination before any work.
void checkSceneRunFlags(const SceneRunOptions& options);

// `packs` may hold the scene's packs already read (same order as scene.packs); else they are read.
int runScene(const Scene& scene, const SceneRunOptions& options, std::vector<Pack> packs = {});

// The file name for frame f of `pattern` (printf-style with one %d), or the pattern itself.
std::string framePath(const std::string& pattern, int frame);

}  // namespace boxcast::cli
