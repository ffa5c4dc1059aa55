// boxcast bench boids: what one step of the flock costs (issue 13, point 4), and what the flock
// demo's frame costs to render.
//
// Steps: for each N, a flock at the demo's density (1.5 boids per neighbour radius cubed, in a
// box four times as wide as tall) is stepped with the uniform grid and, up to --brute-max boids,
// by testing every pair, on each thread count; a few untimed steps first, then the median of the
// timed ones. Grid and brute force start from the same seed and take the same steps, so they
// time the same work. Frames: the demo's scene (demo flock) rendered headless at each --render
// count, the median GPU frame time and the CPU's simulation and cull per frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "bench_commands.h"
#include "bench_output.h"
#include "core/input_error.h"
#include "demo_scenes/flock.h"
#include "flock_scene.h"
#include "runtime/vk_context.h"
#include "scene_flags.h"

namespace boxcast::cli {
namespace {

struct BoidsOptions {
  std::vector<int> counts = {1000, 4000, 16000, 64000, 100000, 250000, 1000000};
  std::vector<int> threads = {1, 2};
  std::vector<int> render_counts = {10000, 100000};
  int brute_max = 16000;
  int warmup = 2;
  double seconds = 1.0;  // timed steps per case: until this is spent, at least min_steps
  int min_steps = 3, max_steps = 50;
  int frames = 5;
  int width = 1024, height = 768;
  bool quick = false;
  std::string csv, plot;
};

FlockSettings benchFlock(int count, unsigned threads, NeighbourSearch search) {
  FlockSettings s;
  s.count = uint32_t(count);
  s.neighbour_radius = 2.0f;
  s.separation_radius = 0.9f;
  const glm::vec3 half = flockDomainHalfSize(s.count, s.neighbour_radius, 1.5f, 0.25f);  // the demo's density
  s.domain_min = -half;
  s.domain_max = half;
  s.wall_margin = std::min(4.0f, 0.2f * half.y);
  s.threads = threads;
  s.search = search;
  return s;
}

int runBoids(BoidsOptions o) {
  if (o.quick) {
    o.counts = {1000, 4000};
    o.render_counts = {1000};
    o.brute_max = 4000;
    o.seconds = 0.05;
    o.min_steps = 2;
    o.frames = 2;
    o.width = 256, o.height = 192;
  }
  if (o.counts.empty()) throw InputError("--counts", "expected at least one count");
  for (int n : o.counts)
    if (n < 1 || n > 4000000) throw InputError("--counts", "expected counts in 1..4000000");
  for (int n : o.render_counts)
    if (n < 1 || n > 4000000) throw InputError("--render", "expected counts in 1..4000000");
  for (int t : o.threads)
    if (t < 1 || t > 64) throw InputError("--threads", "expected thread counts in 1..64");
  if (o.brute_max < 0) throw InputError("--brute-max", "expected a count >= 0");
  if (o.frames < 1 || o.frames > 1000) throw InputError("--frames", "expected 1..1000");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  if (!(o.seconds > 0)) throw InputError("--seconds", "expected a positive time");
  checkOutputFolders({o.csv, o.plot});

  std::string device;
  bool validation = false;
  {
    VulkanContext ctx(ContextOptions{});
    device = ctx.deviceName();
    validation = ctx.validationEnabled();
  }
  auto join = [](const std::vector<int>& v) {
    std::string s;
    for (int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
    return s;
  };
  const FlockSettings example = benchFlock(o.counts[0], 1, NeighbourSearch::kGrid);
  std::vector<Setting> settings = {
      {"counts", join(o.counts)},
      {"threads", join(o.threads)},
      {"brute force", "up to " + std::to_string(o.brute_max) + " boids"},
      {"flock", "neighbour radius " + Cell(double(example.neighbour_radius), 3).text() + ", separation " +
                    Cell(double(example.separation_radius), 3).text() +
                    ", 1.5 boids per radius^3 (the demo's) in a box 4:1:4, seed 1, time step 1/60 s"},
      {"steps", std::to_string(o.warmup) + " untimed, then timed until " + Cell(o.seconds, 3).text() + " s (" +
                    std::to_string(o.min_steps) + ".." + std::to_string(o.max_steps) + " steps), median"},
      {"render", "demo flock at " + join(o.render_counts) + " fish, " + std::to_string(o.width) + "x" +
                     std::to_string(o.height) + ", median of " + std::to_string(o.frames) + " frames (GPU timestamps)"},
      {"hardware threads", std::to_string(std::thread::hardware_concurrency())},
  };
  printBenchHeader(stdout, "boids", device, settings);
  settings.insert(settings.begin(), Setting{"device", device});
  settings.insert(settings.begin(), Setting{"bench", "boxcast bench boids"});

  double total_work = 0;
  for (int n : o.counts)
    for (size_t t = 0; t < o.threads.size(); ++t) total_work += double(n) * (n <= o.brute_max ? 2.0 : 1.0);
  for (int n : o.render_counts) total_work += 20.0 * n;
  Progress progress("boids", total_work);

  Table table({"what", "boids", "search", "threads", "ms_per_step", "steps", "neighbours_mean", "grid_speedup",
               "frame_ms", "cpu_simulation_ms", "cpu_visibility_ms", "drawn"});
  for (int n : o.counts) {
    for (int threads : o.threads) {
      double grid_ms = 0.0;
      for (NeighbourSearch search : {NeighbourSearch::kGrid, NeighbourSearch::kBruteForce}) {
        if (search == NeighbourSearch::kBruteForce && n > o.brute_max) continue;
        Flock flock(benchFlock(n, unsigned(threads), search));
        for (int w = 0; w < o.warmup; ++w) flock.step();
        std::vector<double> ms;
        double spent = 0.0;
        while (int(ms.size()) < o.max_steps && (int(ms.size()) < o.min_steps || spent < o.seconds)) {
          const auto start = std::chrono::steady_clock::now();
          flock.step();
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
          spent += ms.back() / 1000.0;
        }
        // The density the step saw: neighbours within the radius, over a sample of boids.
        double neighbours = 0.0;
        const uint32_t sample = std::min<uint32_t>(flock.size(), 500);
        NeighbourGrid density;
        density.configure(flock.settings().domain_min, flock.settings().domain_max, flock.settings().neighbour_radius);
        density.build(flock.positions());
        for (uint32_t i = 0; i < sample; ++i)
          neighbours += double(density.neighbours(flock.positions(), i * (flock.size() / sample), flock.settings().neighbour_radius).size());
        const bool grid = search == NeighbourSearch::kGrid;
        const double step_ms = median(ms);
        if (grid) grid_ms = step_ms;
        table.addRow({"step", n, grid ? "grid" : "brute force", threads, Cell(step_ms, 4), int(ms.size()),
                      Cell(neighbours / sample, 3), grid ? Cell(NAN) : Cell(step_ms / grid_ms, 3), Cell(NAN), Cell(NAN),
                      Cell(NAN), Cell(NAN)});
        progress.step(std::to_string(n) + " boids, " + (grid ? "grid" : "brute force") + ", " +
                          std::to_string(threads) + " thread(s): " + Cell(step_ms, 4).text() + " ms/step",
                      double(n));
      }
    }
  }

  int status = 0;
  for (int n : o.render_counts) {
    std::vector<Pack> packs;
    const Scene scene = flockScene({n, o.width, o.height, 1, false}, packs);
    SceneRunOptions run;
    run.frames = o.frames;
    run.progress_seconds = 1e6;
    SceneRunStats stats;
    status = std::max(status, runScene(scene, run, std::move(packs), &stats));
    table.addRow({"frame", n, "grid", "all", Cell(NAN), Cell(NAN), Cell(NAN), Cell(NAN), Cell(stats.frame_ms_median, 4),
                  Cell(stats.cpu_simulation_ms, 4), Cell(stats.cpu_visibility_ms, 4), uint64_t(stats.instances_drawn)});
    progress.step("demo flock, " + std::to_string(n) + " fish: " + Cell(stats.frame_ms_median, 4).text() + " ms/frame",
                  20.0 * n);
  }

  printTableAndCsv(table, o.csv, settings);
  if (!o.plot.empty()) {
    PlotPanel panel{"one flock step against the number of boids", "boids", "ms per step", true, true, {}, "top left"};
    int colour = 1;
    for (const char* search : {"grid", "brute force"})
      for (size_t t = 0; t < o.threads.size(); ++t) {
        const std::string threads = std::to_string(o.threads[t]);
        PlotSeries series = tableSeries(table, std::string(search) + ", " + threads + " thread(s)", "boids", "ms_per_step",
                                        {{"what", "step"}, {"search", search}, {"threads", threads}});
        series.color = colour++;
        series.dash = int(t) + 1;
        if (!series.x.empty()) panel.series.push_back(series);
      }
    writePlotAndPrint(o.plot, std::span(&panel, 1), {"boxcast bench boids: " + device, 900, 600, 1});
  }
  return std::max(status, finishBench(progress, validation, 0));
}

}  // namespace

Runner addBenchBoids(CLI::App& bench) {
  auto o = std::make_shared<BoidsOptions>();
  CLI::App* cmd = bench.add_subcommand("boids", "ms per flock step (grid against brute force, 1 and 2 threads) and the flock's frame time");
  cmd->add_option("--counts", o->counts, "boid counts (default 1000,4000,16000,64000,100000,250000,1000000)")->delimiter(',');
  cmd->add_option("--threads", o->threads, "thread counts (default 1,2)")->delimiter(',');
  cmd->add_option("--brute-max", o->brute_max, "brute force only up to this many boids (default 16000)");
  cmd->add_option("--render", o->render_counts, "fish counts of the rendered demo (default 10000,100000)")->delimiter(',');
  cmd->add_option("--frames", o->frames, "rendered frames per count, median reported (default 5)");
  cmd->add_option("--seconds", o->seconds, "timed steps per case: until this is spent (default 1)");
  addImageSizeFlags(cmd, o->width, o->height);
  cmd->add_flag("--quick", o->quick, "a small run for tests: 1k and 4k boids, 1k fish rendered at 256x192");
  cmd->add_option("--csv", o->csv, "write the table as CSV");
  cmd->add_option("--plot", o->plot, "write a PNG plot (gnuplot)");
  return [o] { return runBoids(*o); };
}

}  // namespace boxcast::cli
