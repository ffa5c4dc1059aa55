// `boxcast bench instances|fill|accuracy|boids|effects|animation`: each bench registers its flags
// on the `bench` subcommand and returns what runs it (tools/cmd_bench.cpp picks the one named).
#pragma once

#include "cli_common.h"

namespace boxcast::cli {

Runner addBenchInstances(CLI::App& bench);  // tools/bench_instances.cpp
Runner addBenchFill(CLI::App& bench);       // tools/bench_fill.cpp
Runner addBenchAccuracy(CLI::App& bench);   // tools/bench_accuracy.cpp
Runner addBenchBoids(CLI::App& bench);      // tools/bench_boids.cpp
Runner addBenchEffects(CLI::App& bench);    // tools/bench_effects.cpp
Runner addBenchAnimation(CLI::App& bench);  // tools/bench_animation.cpp

}  // namespace boxcast::cli
