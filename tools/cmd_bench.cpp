// boxcast bench instances|fill|accuracy|boids|effects|animation: the measurements users quote (docs/results/).
#include <map>

#include "bench_commands.h"

namespace boxcast::cli {

Runner addBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "measure fill rate, instance cost, accuracy, the flock, the effects and animation");
  bench->require_subcommand(1);
  auto runners = std::make_shared<std::map<std::string, Runner>>();
  (*runners)["instances"] = addBenchInstances(*bench);
  (*runners)["fill"] = addBenchFill(*bench);
  (*runners)["accuracy"] = addBenchAccuracy(*bench);
  (*runners)["boids"] = addBenchBoids(*bench);
  (*runners)["effects"] = addBenchEffects(*bench);
  (*runners)["animation"] = addBenchAnimation(*bench);
  return [bench, runners]() {
    for (CLI::App* sub : bench->get_subcommands()) return runners->at(sub->get_name())();
    return 2;
  };
}

}  // namespace boxcast::cli
