// boxcast bench fill: the impostor shader's fill rate (issue 6, point 2). One asteroid (the demo's
// pack 0) seen from just outside its bounding sphere fills the screen; it is drawn with every
// search method in kSearchMethods and every step budget, and beside it the device's ceiling: a
// full-screen triangle whose fragment shader writes a constant (runtime/fill_ceiling.h), once and
// stacked --ceiling-layers deep. All variants of one resolution are drawn in turns, frame after
// frame, so that load on a shared machine falls on all of them alike; each reports the median of
// its frames (GPU timestamps: clear + pass, as for the ceiling). Beside each budget runs the
// march-only reference (runtime/minimal_march.h): the same object's linear + binary search with
// nothing else, so that each row can say how far above its march's own cost the shader runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "asteroid_packs.h"
#include "bench_commands.h"
#include "bench_output.h"
#include "core/input_error.h"
#include "runtime/fill_ceiling.h"
#include "runtime/minimal_march.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"

namespace boxcast::cli {
namespace {

struct Budget {
  int linear = 10, refine = 8;
};

struct FillOptions {
  std::vector<std::string> resolutions = {"640x480", "1024x768"};
  std::vector<std::string> budgets = {"4:4", "10:8", "16:8", "32:8", "64:10"};
  std::vector<std::string> methods;  // empty: every method in kSearchMethods
  int frames = 7, warmup = 2;
  double max_seconds = 60.0;  // per resolution: no further timed rounds once this is spent
  bool quick = false;
  std::string csv, plot;
};

std::pair<uint32_t, uint32_t> parseResolution(const std::string& text) {
  unsigned w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  in >> w >> x >> h;
  if (!in || x != 'x' || !(in >> std::ws).eof() || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError("--resolutions", "expected WIDTHxHEIGHT with 16..8192 each, got '" + text + "'");
  return {w, h};
}

Budget parseBudget(const std::string& text) {
  Budget b;
  char colon = 0;
  std::istringstream in(text);
  in >> b.linear >> colon >> b.refine;
  if (!in || colon != ':' || !(in >> std::ws).eof() || b.linear < 1 || b.linear > 512 || b.refine < 0 ||
      b.refine > 64)
    throw InputError("--budgets", "expected LINEAR:REFINE steps (1..512 : 0..64), got '" + text + "'");
  return b;
}

SearchMethod parseMethod(const std::string& name) {
  if (const std::optional<SearchMethod> m = searchMethodFromName(name)) return *m;
  throw InputError("--methods", unknownSearchMethod(name));
}

struct FillVariant {
  std::string label;
  SearchMethod method = SearchMethod::linear_binary;
  Budget budget;
  std::unique_ptr<Renderer> renderer, counting;
  std::vector<double> ms;
};

// The march-only reference at one budget.
struct MinimalVariant {
  Budget budget;
  std::unique_ptr<MinimalMarch> march;
  std::vector<double> ms;
};

// The flags parsed and checked, --quick's preset applied.
struct FillPlan {
  std::vector<std::pair<uint32_t, uint32_t>> resolutions;
  std::vector<Budget> budgets;
  std::vector<SearchMethod> methods;
};

FillPlan planFill(FillOptions& o) {
  if (o.quick) {
    o.resolutions = {"160x120"};
    o.budgets = {"4:4", "10:8"};
    o.frames = 2;
    o.warmup = 1;
  }
  FillPlan plan;
  for (const std::string& r : o.resolutions) plan.resolutions.push_back(parseResolution(r));
  for (const std::string& b : o.budgets) plan.budgets.push_back(parseBudget(b));
  for (const std::string& m : o.methods) plan.methods.push_back(parseMethod(m));
  if (plan.methods.empty()) plan.methods.assign(std::begin(kSearchMethods), std::end(kSearchMethods));
  if (plan.resolutions.empty() || plan.budgets.empty())
    throw InputError("--resolutions/--budgets", "expected at least one");
  if (o.frames < 1 || o.frames > 1000) throw InputError("--frames", "expected 1..1000");
  if (o.warmup < 0 || o.warmup > 100) throw InputError("--warmup", "expected 0..100");
  if (!(o.max_seconds > 0)) throw InputError("--max-seconds", "expected a positive number of seconds");
  checkOutputFolders({o.csv, o.plot});
  return plan;
}

std::vector<Setting> fillSettings(const FillOptions& o, const std::vector<std::string>& method_names, float radius) {
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  return {
      {"resolutions", join(o.resolutions)},
      {"search methods", join(method_names)},
      {"budgets (linear:refine steps)", join(o.budgets)},
      {"frames", "up to " + std::to_string(o.frames) + " timed rounds (median; fewer once a resolution has spent " +
                     Cell(o.max_seconds).text() + " s) after " + std::to_string(o.warmup) +
                     " warm-up rounds; a round draws every variant of a resolution once"},
      {"object", "asteroid pack 0 (planar 128^2, 4 layers), eye just outside its bounding sphere (radius " +
                     Cell(double(radius), 3).text() + "), fov 45, depth output"},
      {"frame_ms", "GPU timestamps: clear + impostor pass (ceiling: clear + full-screen triangles)"},
      {"mpix_per_s", "covered pixels / frame_ms; shaded_mpix_per_s: fragments that ran the shader / frame_ms"},
      {"minimal march", "the reference: linear + binary at each budget over the same planar depth texture, "
                        "nothing else (no shading, normal or albedo fetch, depth output); x_minimal = frame_ms / "
                        "its frame_ms at the same budget"},
      {"ceiling", "one-constant fragment shader on one full-screen triangle, colour only (stacking several "
                  "would measure nothing: llvmpipe drops what an opaque full-tile triangle covers)"},
  };
}

// What every resolution's measurement shares.
struct FillRun {
  VulkanContext& ctx;
  const FillOptions& o;
  const FillPlan& plan;
  const Pack& pack;
  const Camera& camera;
  const FrameInput& frame;
  Table& table;
  Progress& progress;
};

// At one resolution: every (method, budget) as the renderer draws it (and a counting twin), the
// minimal march per budget, and the ceiling.
struct FillTargets {
  std::vector<FillVariant> variants;
  FillCeiling ceiling;
  std::vector<MinimalVariant> minimal;

  static std::vector<FillVariant> makeVariants(const FillRun& run, uint32_t width, uint32_t height) {
    std::vector<FillVariant> variants;
    for (SearchMethod m : run.plan.methods)
      for (const Budget& b : run.plan.budgets) {
        FillVariant v;
        v.method = m;
        v.budget = b;
        ImpostorVariant iv;
        iv.search = m;
        iv.linear_steps = b.linear;
        iv.refine_steps = b.refine;
        v.renderer = std::make_unique<Renderer>(run.ctx, width, height, iv);
        iv.count_fragments = true;
        v.counting = std::make_unique<Renderer>(run.ctx, width, height, iv);
        v.renderer->addPack(run.pack, glm::vec3(1.0f), Representation::automatic, asteroidPackFolder(0).string());
        v.counting->addPack(run.pack, glm::vec3(1.0f), Representation::automatic, asteroidPackFolder(0).string());
        variants.push_back(std::move(v));
      }
    return variants;
  }

  FillTargets(const FillRun& run, uint32_t width, uint32_t height)
      : variants(makeVariants(run, width, height)), ceiling(run.ctx, width, height) {
    for (const Budget& b : run.plan.budgets)
      minimal.push_back({b, std::make_unique<MinimalMarch>(run.ctx, width, height, variants.front().renderer->pack(0),
                                                           b.linear, b.refine),
                         {}});
  }
};

// Warm-up and timed rounds, each drawing every variant once; returns the ceiling's times (one a
// timed round). The progress advances by what total_work counted; returns the work done in *done.
std::vector<double> timeRounds(const FillRun& run, FillTargets& t, uint32_t width, uint32_t height,
                               const std::string& resolution, double* done) {
  const FillOptions& o = run.o;
  std::vector<double> ceiling_ms;
  auto timed_start = std::chrono::steady_clock::now();
  for (int f = -o.warmup; f < o.frames; ++f) {
    if (f == 0) timed_start = std::chrono::steady_clock::now();
    for (FillVariant& v : t.variants) {
      v.renderer->render(run.frame);
      if (f >= 0) v.ms.push_back(v.renderer->lastPassTimes().total_ms);
    }
    for (MinimalVariant& m : t.minimal) {
      const double ms = m.march->render(run.camera);
      if (f >= 0) m.ms.push_back(ms);
    }
    const double ms = t.ceiling.render();
    if (f < 0) continue;
    ceiling_ms.push_back(ms);
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - timed_start).count();
    const double work =
        double(width) * height * double(t.variants.size() + t.minimal.size() + 1) * (f == 0 ? o.warmup + 1 : 1);
    *done += work;
    run.progress.step(resolution + ": round " + std::to_string(f + 1) + "/" + std::to_string(o.frames) +
                          " of all variants",
                      work);
    if (spent >= o.max_seconds) break;
  }
  return ceiling_ms;
}

// The resolution's rows: the ceiling, the minimal march per budget, then every variant (with its
// fragment count, drawn now).
void addResolutionRows(const FillRun& run, FillTargets& t, const std::string& resolution, double pixels,
                       const std::vector<double>& ceiling_ms) {
  Table& table = run.table;
  const double ceiling_mpix = pixels / median(ceiling_ms) / 1000.0;
  table.addRow({resolution, "trivial shader", int(ceiling_ms.size()), Cell(NAN), Cell(NAN), Cell(median(ceiling_ms), 4),
                uint64_t(pixels), uint64_t(pixels), Cell(ceiling_mpix, 4), Cell(ceiling_mpix, 4), Cell(1.0), Cell(NAN)});
  const auto minimalMs = [&](const Budget& b) {
    for (const MinimalVariant& m : t.minimal)
      if (m.budget.linear == b.linear && m.budget.refine == b.refine) return median(m.ms);
    return double(NAN);
  };
  for (MinimalVariant& m : t.minimal) {
    const uint64_t covered = m.march->coveredPixels();
    const double ms = median(m.ms);
    table.addRow({resolution, "minimal march", int(m.ms.size()), m.budget.linear, m.budget.refine, Cell(ms, 4), covered,
                  Cell(NAN), Cell(double(covered) / ms / 1000.0, 4), Cell(NAN),
                  Cell(double(covered) / ms / 1000.0 / ceiling_mpix, 3), Cell(1.0)});
  }
  for (FillVariant& v : t.variants) {
    v.counting->render(run.frame);
    const uint64_t shaded = v.counting->lastShadedFragments();
    uint64_t covered = 0;
    for (float d : v.renderer->readViewDepth()) covered += std::isfinite(d);
    const double ms = median(v.ms);
    table.addRow({resolution, searchMethodName(v.method), int(v.ms.size()), v.budget.linear, v.budget.refine, Cell(ms, 4), covered,
                  shaded, Cell(double(covered) / ms / 1000.0, 4), Cell(double(shaded) / ms / 1000.0, 4),
                  Cell(double(shaded) / ms / 1000.0 / ceiling_mpix, 3), Cell(ms / minimalMs(v.budget), 3)});
  }
}

void measureResolution(const FillRun& run, uint32_t width, uint32_t height) {
  const FillOptions& o = run.o;
  const std::string resolution = std::to_string(width) + "x" + std::to_string(height);
  FillTargets targets(run, width, height);
  // This resolution's share of the progress, as total_work counted it; the last step takes the rest.
  const double resolution_work = double(width) * height *
                                 double(targets.variants.size() + targets.minimal.size() + 1) *
                                 (o.frames + o.warmup + 1);
  double resolution_done = 0;
  const std::vector<double> ceiling_ms = timeRounds(run, targets, width, height, resolution, &resolution_done);
  addResolutionRows(run, targets, resolution, double(width) * height, ceiling_ms);
  run.progress.step(resolution + ": fragment counts", resolution_work - resolution_done);
}

void writeFillPlot(const Table& table, const FillOptions& o, const FillPlan& plan,
                   const std::vector<std::string>& method_names, const std::string& device_name) {
  PlotPanel panel{"impostor fill rate against step budget, one object filling the screen",
                  "linear steps (refine steps as listed in --budgets)", "covered Mpix/s", true, true, {},
                  "outside right top"};
  double min_steps = 1e9, max_steps = 0;
  for (const Budget& b : plan.budgets) {
    min_steps = std::min(min_steps, double(b.linear));
    max_steps = std::max(max_steps, double(b.linear));
  }
  // Colour by method, dash by resolution.
  for (size_t ri = 0; ri < o.resolutions.size(); ++ri) {
    const std::string& r = o.resolutions[ri];
    for (size_t mi = 0; mi < method_names.size(); ++mi) {
      panel.series.push_back(tableSeries(table, method_names[mi] + ", " + r, "linear_steps", "mpix_per_s",
                                         {{"resolution", r}, {"method", method_names[mi]}}));
      panel.series.back().color = int(mi % 7) + 1;
      panel.series.back().dash = int(ri) + 1;
    }
    panel.series.push_back(tableSeries(table, "minimal march (reference), " + r, "linear_steps", "mpix_per_s",
                                       {{"resolution", r}, {"method", "minimal march"}}));
    panel.series.back().color = 7;
    panel.series.back().dash = int(ri) + 1;
    // The ceiling as a flat line across the budgets.
    const PlotSeries c = tableSeries(table, "", "frame_ms", "mpix_per_s", {{"resolution", r}, {"method", "trivial shader"}});
    if (!c.y.empty())
      panel.series.push_back({"trivial shader (ceiling), " + r, {min_steps, max_steps}, {c.y[0], c.y[0]}, 8, int(ri) + 1});
  }
  writePlotAndPrint(o.plot, std::span(&panel, 1), {"boxcast bench fill: " + device_name, 1200, 640, 1});
}

int runFill(FillOptions o) {
  const FillPlan plan = planFill(o);
  const Pack pack = asteroidPack(0, asteroidPackFolder(0));
  float radius = 0.0f;  // the mesh's bounding sphere about the model origin
  for (const glm::vec3& p : asteroidMesh(0).positions) radius = std::max(radius, glm::length(p));
  Camera camera;
  camera.eye = glm::vec3(0.25f, 0.35f, 1.0f) * (1.05f * radius / glm::length(glm::vec3(0.25f, 0.35f, 1.0f)));
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.01f;
  VisibleSet visible;
  visible.instances = {{glm::vec4(0.0f), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), glm::vec4(1.0f, 1.0f, 1.0f, 0.0f)}};
  visible.pack_offsets = {0, 1};
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &visible;

  VulkanContext ctx(ContextOptions{});
  std::vector<std::string> method_names;
  for (SearchMethod m : plan.methods) method_names.push_back(searchMethodName(m));
  std::vector<Setting> settings = fillSettings(o, method_names, radius);
  printBenchHeader(stdout, "fill", ctx.deviceName(), settings);
  settings.insert(settings.begin(), Setting{"device", ctx.deviceName()});
  settings.insert(settings.begin(), Setting{"bench", "boxcast bench fill"});

  Table table({"resolution", "method", "frames", "linear_steps", "refine_steps", "frame_ms", "covered_px", "shaded_fragments",
               "mpix_per_s", "shaded_mpix_per_s", "share_of_ceiling", "x_minimal"});
  double total_work = 0;
  for (const auto& [w, h] : plan.resolutions)
    total_work += double(w) * h * (plan.methods.size() * plan.budgets.size() + plan.budgets.size() + 1) *
                  (o.frames + o.warmup + 1);
  Progress progress("fill", total_work);
  const FillRun run{ctx, o, plan, pack, camera, frame, table, progress};
  for (const auto& [width, height] : plan.resolutions) measureResolution(run, width, height);

  printTableAndCsv(table, o.csv, settings);
  if (!o.plot.empty()) writeFillPlot(table, o, plan, method_names, ctx.deviceName());
  return finishBench(progress, ctx.validationEnabled(), ctx.validationErrors());
}

}  // namespace

Runner addBenchFill(CLI::App& bench) {
  auto o = std::make_shared<FillOptions>();
  CLI::App* cmd = bench.add_subcommand("fill", "impostor fill rate per search method and step budget, beside a trivial shader");
  cmd->add_option("--resolutions", o->resolutions, "WIDTHxHEIGHT list (default 640x480,1024x768)")->delimiter(',');
  cmd->add_option("--budgets", o->budgets, "LINEAR:REFINE step budgets (default 4:4,10:8,16:8,32:8,64:10)")->delimiter(',');
  cmd->add_option("--methods", o->methods, "search methods (default: all the renderer has)")->delimiter(',');
  cmd->add_option("--frames", o->frames, "timed frames per variant, median reported (default 7)");
  cmd->add_option("--warmup", o->warmup, "untimed rounds first (default 2)");
  cmd->add_option("--max-seconds", o->max_seconds, "per resolution: no more timed rounds once this is spent (default 60)");
  cmd->add_flag("--quick", o->quick, "a small run for tests: 160x120, budgets 4:4 and 10:8, 2 frames");
  cmd->add_option("--csv", o->csv, "write the table as CSV");
  cmd->add_option("--plot", o->plot, "write a PNG plot (gnuplot)");
  return [o] { return runFill(*o); };
}

}  // namespace boxcast::cli
