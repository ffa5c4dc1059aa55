#include "scene_flags.h"

namespace boxcast::cli {

std::pair<CLI::Option*, CLI::Option*> addImageSizeFlags(CLI::App* cmd, int& width, int& height) {
  return {cmd->add_option("--width", width, "image width (px)"), cmd->add_option("--height", height, "image height (px)")};
}

CLI::Option* addSceneRunFlags(CLI::App* cmd, SceneRunOptions& run, const std::string& out_help) {
  cmd->add_option("-o,--out", run.out, out_help);
  cmd->add_option("--depth-out", run.depth_out, "view depth of the last frame (EXR, world units, +inf = background)");
  cmd->add_flag("--window", run.window, "show in a window instead of rendering headless");
  cmd->add_option("--screenshot", run.screenshot, "with --window: save the last frame here");
  cmd->add_flag("--stats", run.stats, "print frame statistics (JSON)");
  cmd->add_option("--stats-json", run.stats_json, "write frame statistics (JSON)");
  cmd->add_flag("--count-fragments", run.count_fragments, "count the fragments that march (debug variant)");
  // A callback, not CLI11's "!" negation, whose help would read "--no-depth-output{false}".
  cmd->add_flag_callback("--no-depth-output", [&run] { run.write_depth = false; },
                         "baseline: no gl_FragDepth (wrong intersections, early-z on)");
  cmd->add_flag("--frag-depth", run.frag_depth,
                "true depth by gl_FragDepth instead of the nearest-hit buffer (slower on lavapipe)");
  cmd->add_option("--occlusion-batches", run.occlusion_batches,
                  "front-to-back batches with a depth update between them (0 = default)");
  cmd->add_option("--progress-seconds", run.progress_seconds,
                  "headless: a progress line on stderr this often while frames render (default 3)");
  return cmd->add_option("--frames", run.frames, "frames to render (window: 0 = until closed)");
}

}  // namespace boxcast::cli
