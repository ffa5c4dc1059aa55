// boxcast: bake meshes into impostor packs, render them, run the demos.
// Errors in what the user gave (flags, meshes, packs, scenes) print one line and exit 2.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <map>

#include "cli_common.h"
#include "core/image_codec.h"
#include "version.h"

namespace boxcast::cli {
Runner addIndexCommand(CLI::App& app);  // tools/cmd_index.cpp
}

int main(int argc, char** argv) {
  // lavapipe frees and re-faults its per-frame memory; keeping it mapped was measured here to cut
  // a 10k-box frame from about 65 ms to 17 ms (DESIGN.md).
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);

  CLI::App app{"boxcast: volumetric impostors (bake, render, demo, inspect, bench, index)"};
  app.require_subcommand(1);
  std::map<std::string, boxcast::cli::Runner> runners;
  runners["bake"] = boxcast::cli::addBakeCommand(app);
  runners["render"] = boxcast::cli::addRenderCommand(app);
  runners["demo"] = boxcast::cli::addDemoCommand(app);
  runners["inspect"] = boxcast::cli::addInspectCommand(app);
  runners["view"] = boxcast::cli::addViewCommand(app);
  runners["bench"] = boxcast::cli::addBenchCommand(app);
  runners["index"] = boxcast::cli::addIndexCommand(app);
  boxcast::cli::addVersionFlag(app);  // after the subcommands: they get it too
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "boxcast: %s\n", e.what());
    return 2;
  }
  // Every command reads or writes images sooner or later; the codec loads while it starts working.
  // Whichever way main returns, the load is over first (image_codec.h, awaitImageCodecPreload).
  boxcast::preloadImageCodec();
  struct AwaitPreload {
    ~AwaitPreload() { boxcast::awaitImageCodecPreload(); }
  } await_preload;
  try {
    for (CLI::App* sub : app.get_subcommands()) return runners.at(sub->get_name())();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", boxcast::cli::errorLine(e).c_str());
    return boxcast::cli::exitStatusOf(e);
  }
  return 0;
}
