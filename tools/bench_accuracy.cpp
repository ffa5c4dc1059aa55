// `boxcast bench accuracy`: how far each search method (runtime/pipelines.h, SearchMethod) and
// step budget lands from the mesh ground truth, and what it costs.
//
// Several meshes are baked, each rendered as polygons from every view direction (the ground
// truth, `render --mode mesh`) and then as an impostor with every (method, linear, refine) budget.
// Per budget, over all meshes and views: silhouette IoU (mean and worst view), the view-depth
// error as a fraction of the box diagonal pooled over every pixel both images cover (median and
// 99th percentile), colour PSNR over the pixels either covers, and the impostor pass's GPU time
// per frame (timestamps; per view the fastest of --repeats passes over all budgets, since the
// machines here are shared and a burst of other work would otherwise land on a few budgets).
// The metrics are runtime/image_metrics.h, the very code the GPU tests hold to their bounds.
//
// The Pareto front (no other budget both as fast and as accurate) is marked per representation,
// for the median and for the 99th percentile, printed, and drawn: depth error against time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <unistd.h>

#include "baker/bake_pack.h"
#include "baker/mesh_corpus.h"
#include "baker/mesh_loader.h"
#include "bench_commands.h"
#include "bench_output.h"
#include "core/input_error.h"
#include "demo_scenes/asteroid.h"
#include "demo_scenes/shapes.h"
#include "runtime/image_metrics.h"
#include "runtime/renderer.h"
#include "runtime/vk_context.h"

namespace boxcast::cli {
namespace {

namespace fs = std::filesystem;

struct AccuracyOptions {
  std::string csv, plot;
  bool quick = false;
  std::string representation = "planar";
  std::vector<std::string> methods, meshes;
  std::vector<int> linear, refine, skip_linear, skip_refine;
  int resolution = 0, size = 0, repeats = 0;  // 0: the preset's
};

struct Budget {
  SearchMethod method;
  int linear, refine;
  Representation representation;
};

struct Accumulated {
  std::vector<float> depth_errors;  // fraction of the diagonal, pooled
  double iou_sum = 0.0, iou_min = 1.0, color_se = 0.0, holes_max = 0.0, phantoms_max = 0.0;
  size_t color_samples = 0, frames = 0;
};

const char* representationName(Representation r) { return r == Representation::cube ? "cube" : "planar"; }

std::vector<std::string> splitList(const std::string& flag, const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw InputError(flag, "expected a comma-separated list, got '" + text + "'");
  return out;
}

std::vector<int> intList(const std::string& flag, const std::string& text, int lo, int hi) {
  std::vector<int> out;
  for (const std::string& s : splitList(flag, text)) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || v < lo || v > hi)
      throw InputError(flag, "'" + s + "' is not a whole number in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "]");
    out.push_back(v);
  }
  return out;
}

std::string joinInts(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

SearchMethod methodByName(const std::string& name) {
  if (const std::optional<SearchMethod> m = searchMethodFromName(name)) return *m;
  throw InputError("--methods", unknownSearchMethod(name));
}

// `corpus` stands for every closed corpus mesh (baker/mesh_corpus.h), `open-corpus` for the open ones.
std::vector<std::string> expandMeshNames(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& name : names) {
    const std::vector<std::string>* group = name == "corpus" ? &corpusMeshes()
                                            : name == "open-corpus" ? &openCorpusMeshes()
                                                                    : nullptr;
    if (group) out.insert(out.end(), group->begin(), group->end());
    else out.push_back(name);
  }
  return out;
}

// A built-in shape, a corpus mesh, or a mesh file (loaded as `bake` loads it).
TriangleMesh meshByName(const std::string& name) {
  if (name == "sphere") return makeSphere(1.0f, 96);
  if (name == "cube") return makeCube(1.5f);
  if (name == "torus") return makeTorus(1.0f, 0.4f, 96, 48);
  if (name == "asteroid") return makeAsteroid(7, 5);
  if (isCorpusMesh(name)) return loadMesh(corpusMeshPath(name, defaultCorpusCache()));
  if (fs::is_regular_file(name)) return loadMesh(name);
  throw InputError("--meshes", "unknown mesh '" + name +
                                   "' (known: sphere, cube, torus, asteroid, corpus, open-corpus, a corpus "
                                   "mesh's name, or a mesh file)");
}

// A short name for tables and folders: a file's stem.
std::string meshLabel(const std::string& name) {
  return fs::is_regular_file(name) ? fs::path(name).stem().string() : name;
}

// Marks the rows on the Pareto front of (time, error) within each representation: no other row
// of that representation is at most as slow and at most as wrong, and better in one of the two.
std::vector<bool> paretoFront(const std::vector<Budget>& budgets, const std::vector<double>& ms,
                              const std::vector<double>& error) {
  std::vector<bool> front(budgets.size(), false);
  for (size_t i = 0; i < budgets.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < budgets.size() && !dominated; ++j) {
      if (j == i || budgets[j].representation != budgets[i].representation) continue;
      dominated = ms[j] <= ms[i] && error[j] <= error[i] && (ms[j] < ms[i] || error[j] < error[i]);
    }
    front[i] = !dominated;
  }
  return front;
}

int runBenchAccuracy(const AccuracyOptions& given) {
  AccuracyOptions o = given;
  // The presets: --quick is for the test (seconds); the full set for docs/results (minutes).
  if (o.meshes.empty()) o.meshes = o.quick ? std::vector<std::string>{"sphere", "torus"}
                                           : std::vector<std::string>{"corpus", "asteroid"};
  if (o.linear.empty()) o.linear = o.quick ? std::vector<int>{4, 10} : std::vector<int>{4, 6, 8, 10, 12, 16, 24, 32, 48, 64};
  if (o.refine.empty()) o.refine = o.quick ? std::vector<int>{0, 8} : std::vector<int>{0, 2, 4, 6, 8, 10};
  if (o.skip_linear.empty()) o.skip_linear = o.quick ? std::vector<int>{4, 12} : std::vector<int>{2, 3, 4, 6, 8, 12, 16};
  if (o.skip_refine.empty()) o.skip_refine = {6};
  // The full preset bakes as `bake` does by default (256 planar, 128 a cube face, grown where the
  // report falls short); --resolution (and --quick) bake both at one size, as given.
  const bool default_bake = o.resolution == 0 && !o.quick;
  if (o.resolution == 0) o.resolution = o.quick ? 64 : 256;
  if (o.size == 0) o.size = o.quick ? 96 : 256;
  if (o.repeats == 0) o.repeats = o.quick ? 1 : 3;
  std::vector<SearchMethod> methods;
  if (o.methods.empty())
    methods.assign(std::begin(kSearchMethods), std::end(kSearchMethods));
  else
    for (const std::string& m : o.methods) methods.push_back(methodByName(m));
  std::vector<Representation> representations;
  if (o.representation == "planar" || o.representation == "both") representations.push_back(Representation::planar);
  if (o.representation == "cube" || o.representation == "both") representations.push_back(Representation::cube);
  if (representations.empty())
    throw InputError("--representation", "expected planar, cube or both, got '" + o.representation + "'");
  o.meshes = expandMeshNames(o.meshes);
  std::vector<TriangleMesh> meshes;
  for (const std::string& name : o.meshes) meshes.push_back(meshByName(name));
  for (std::string& name : o.meshes) name = meshLabel(name);
  // Fail on an unwritable output before minutes of work, not after.
  for (const std::string& path : {o.csv, o.plot}) {
    if (path.empty()) continue;
    const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    if (!fs::is_directory(parent)) throw InputError(path, "folder '" + parent.string() + "' does not exist");
  }

  std::vector<Budget> budgets;
  for (Representation rep : representations)
    for (SearchMethod m : methods) {
      // The skip's budget is its walk (4 steps per linear step); refine_steps only refine the
      // rays that run out of it.
      const bool skip = m == SearchMethod::minmax_skip;
      for (int n : skip ? o.skip_linear : o.linear)
        for (int r : skip ? o.skip_refine : o.refine) budgets.push_back({m, n, r, rep});
    }
  const std::vector<glm::vec3> views = fourteenViewDirections();

  ContextOptions context_options;
  VulkanContext ctx(context_options);
  std::string method_names;
  for (SearchMethod m : methods) method_names += (method_names.empty() ? "" : ",") + std::string(searchMethodName(m));
  std::string mesh_names;
  for (const std::string& m : o.meshes) mesh_names += (mesh_names.empty() ? "" : ",") + m;
  const std::vector<Setting> settings = {
      {"preset", o.quick ? "quick" : "full"},
      {"meshes", mesh_names},
      {"representation", o.representation},
      {"bake", default_bake ? std::string("the defaults: 256 planar, 128 a cube face, 4 layers, grown where the report "
                                          "falls short (8 layers, 256 a face)")
                            : std::to_string(o.resolution) + " (planar and cube faces), 4 layers"},
      {"image", std::to_string(o.size) + "x" + std::to_string(o.size) + ", one instance, 45 deg, 1.4 diagonals away"},
      {"views", std::to_string(views.size()) + " (6 axes + 8 diagonals)"},
      {"methods", method_names},
      {"linear steps", joinInts(o.linear) + " (minmax-skip: " + joinInts(o.skip_linear) + ", 4 walk steps each)"},
      {"refine steps", joinInts(o.refine) + " (minmax-skip: " + joinInts(o.skip_refine) +
                           ", for rays that run out of walk steps)"},
      {"budgets", std::to_string(budgets.size())},
      {"time", "impostor pass, GPU timestamps, per view the fastest of " + std::to_string(o.repeats) +
                   " passes over all budgets, mean over views and meshes (ms per frame)"},
      {"depth error", "|impostor - mesh| view depth / box diagonal, pooled over pixels both cover"},
      {"psnr", "RGB over pixels either covers, 8-bit peak"},
      {"validation", ctx.validationEnabled() ? "on" : "off"}};
  printBenchHeader(stdout, "accuracy", ctx.deviceName(), settings);

  const double bake_work = 4.0;  // per mesh, in units of one budget over one mesh's views
  Progress progress("accuracy", double(meshes.size()) * (bake_work + 1.0) * double(representations.size()) +
                                    double(budgets.size() * meshes.size()) * double(o.repeats));
  const fs::path scratch = fs::temp_directory_path() / ("boxcast_bench_accuracy_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{scratch};

  std::vector<Pack> packs;
  for (size_t i = 0; i < meshes.size(); ++i) {
    BakeSettings bake;
    if (!default_bake) {
      bake.planar.resolution = o.resolution;
      bake.cube_resolution = o.resolution;
      bake.fit_to_mesh = false;
    }
    bake.bake_planar = std::find(representations.begin(), representations.end(), Representation::planar) != representations.end();
    bake.bake_cube = std::find(representations.begin(), representations.end(), Representation::cube) != representations.end();
    bake.report = default_bake;  // the fit reads the report
    packs.push_back(bakePackFromMesh(meshes[i], o.meshes[i], scratch / o.meshes[i], bake));
    progress.step("baked " + o.meshes[i], bake_work * double(representations.size()));
  }

  // The ground truth, once per mesh and view.
  const uint32_t size = uint32_t(o.size);
  std::vector<std::vector<ColorImage>> truth_color(meshes.size());
  std::vector<std::vector<std::vector<float>>> truth_depth(meshes.size());
  {
    Renderer renderer(ctx, size, size);
    for (size_t i = 0; i < meshes.size(); ++i) {
      const uint32_t mesh_index = renderer.addMesh(meshes[i]);
      for (const glm::vec3& view : views) {
        FrameInput frame;
        frame.camera = cameraFor(packs[i].manifest.box, view);
        frame.meshes = {{mesh_index, glm::mat4(1.0f), groundTruthTint(meshes[i])}};
        renderer.render(frame);
        truth_color[i].push_back(renderer.readColor());
        truth_depth[i].push_back(renderer.readViewDepth());
      }
      progress.step("ground truth " + o.meshes[i], double(representations.size()));
    }
  }

  // Per budget and mesh, the worst view: the bounds of the real-mesh corpus hold per mesh.
  struct MeshAccuracy {
    double iou_min = 1.0, holes_max = 0.0, phantoms_max = 0.0;
    std::vector<float> depth_errors;
  };
  std::vector<std::vector<MeshAccuracy>> per_mesh(budgets.size(), std::vector<MeshAccuracy>(meshes.size()));
  std::vector<double> holes_max(budgets.size()), phantoms_max(budgets.size());
  Table table({"method", "representation", "linear", "refine", "iou_mean", "iou_min", "holes_max", "phantoms_max",
               "depth_median",
               "depth_p99", "psnr_db", "ms", "pareto_median", "pareto_p99", "pareto_iou", "pareto_holes"});
  std::vector<double> ms(budgets.size()), median(budgets.size()), p99(budgets.size()), iou_mean(budgets.size()),
      iou_min(budgets.size()), psnr(budgets.size());
  // Timing passes go over every budget in turn and each frame keeps its fastest pass: other work on
  // a shared machine then slows one pass of every budget, not every repeat of a few of them. The
  // images are compared on the first pass (they do not change between passes).
  const size_t frames = meshes.size() * views.size();
  std::vector<std::vector<double>> best(budgets.size(),
                                        std::vector<double>(frames, std::numeric_limits<double>::infinity()));
  for (int pass = 0; pass < o.repeats; ++pass)
    for (size_t b = 0; b < budgets.size(); ++b) {
      const Budget& budget = budgets[b];
      ImpostorVariant variant;
      variant.search = budget.method;
      variant.linear_steps = budget.linear;
      variant.refine_steps = budget.refine;
      Renderer renderer(ctx, size, size, variant);
      for (const Pack& pack : packs) renderer.addPack(pack, glm::vec3(1.0f), budget.representation);
      Accumulated acc;
      for (size_t i = 0; i < meshes.size(); ++i) {
        VisibleSet one;
        one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, float(i))});
        one.pack_offsets.assign(packs.size() + 1, 0);
        for (size_t p = i + 1; p <= packs.size(); ++p) one.pack_offsets[p] = 1;
        const float diagonal = packs[i].manifest.box.diagonal();
        for (size_t v = 0; v < views.size(); ++v) {
          FrameInput frame;
          frame.camera = cameraFor(packs[i].manifest.box, views[v]);
          frame.impostors = &one;
          if (i == 0 && v == 0) renderer.render(frame);  // compiles the pipeline: not timed
          renderer.render(frame);
          double& t = best[b][i * views.size() + v];
          t = std::min(t, renderer.lastPassTimes().impostor_ms);
          if (pass > 0) continue;
          const ImageComparison c = compareImages(renderer.readColor(), renderer.readViewDepth(),
                                                  truth_color[i][v], truth_depth[i][v], true);
          for (float e : c.depth_errors) acc.depth_errors.push_back(e / diagonal);
          acc.iou_sum += c.iou;
          acc.iou_min = std::min(acc.iou_min, c.iou);
          acc.holes_max = std::max(acc.holes_max, c.hole_fraction);
          acc.phantoms_max = std::max(acc.phantoms_max, c.phantom_fraction);
          MeshAccuracy& m = per_mesh[b][i];
          m.iou_min = std::min(m.iou_min, c.iou);
          m.holes_max = std::max(m.holes_max, c.hole_fraction);
          m.phantoms_max = std::max(m.phantoms_max, c.phantom_fraction);
          for (float e : c.depth_errors) m.depth_errors.push_back(e / diagonal);
          acc.color_se += c.color_squared_error;
          acc.color_samples += c.color_samples;
          ++acc.frames;
        }
        progress.step("pass " + std::to_string(pass + 1) + "/" + std::to_string(o.repeats) + " " +
                          searchMethodName(budget.method) + " " + std::to_string(budget.linear) + "+" +
                          std::to_string(budget.refine) + " " + representationName(budget.representation) +
                          " " + o.meshes[i],
                      1.0);
      }
      if (pass > 0) continue;
      median[b] = quantile(acc.depth_errors, 0.5);
      p99[b] = quantile(acc.depth_errors, 0.99);
      iou_mean[b] = acc.iou_sum / double(acc.frames);
      iou_min[b] = acc.iou_min;
      holes_max[b] = acc.holes_max;
      phantoms_max[b] = acc.phantoms_max;
      psnr[b] = acc.color_samples ? psnrFromMse(acc.color_se / double(acc.color_samples)) : 0.0;
    }
  for (size_t b = 0; b < budgets.size(); ++b) {
    double sum = 0.0;
    for (double t : best[b]) sum += t;
    ms[b] = sum / double(frames);
  }

  // What each front trades against time; all lower-is-better, so IoU enters as its loss.
  struct Measure {
    const char* title;
    const char* y_label;
    std::vector<double> values;
  };
  std::vector<double> iou_loss(budgets.size());
  for (size_t b = 0; b < budgets.size(); ++b) iou_loss[b] = 1.0 - iou_min[b];
  const std::vector<Measure> measures = {{"median depth error", "depth error / box diagonal", median},
                                         {"99th percentile depth error", "depth error / box diagonal", p99},
                                         {"1 - worst-view IoU", "1 - IoU (worst view of any mesh)", iou_loss},
                                         {"worst-view holes", "holes / mesh pixels (worst view)", holes_max}};
  std::vector<std::vector<bool>> fronts;
  for (const Measure& m : measures) fronts.push_back(paretoFront(budgets, ms, m.values));
  const std::vector<bool>& front_median = fronts[0];
  const std::vector<bool>& front_p99 = fronts[1];
  for (size_t b = 0; b < budgets.size(); ++b)
    table.addRow({searchMethodName(budgets[b].method), representationName(budgets[b].representation),
                  budgets[b].linear, budgets[b].refine, Cell(iou_mean[b], 5), Cell(iou_min[b], 5),
                  Cell(holes_max[b], 4), Cell(phantoms_max[b], 4),
                  Cell(median[b], 4), Cell(p99[b], 4), Cell(psnr[b], 4), Cell(ms[b], 4), int(front_median[b]),
                  int(front_p99[b]), int(fronts[2][b]), int(fronts[3][b])});

  std::printf("\nAll budgets (depth errors are fractions of the box diagonal; holes and phantoms are the\n"
              "worst view's mesh-covered pixels the impostor misses, or shows where the mesh is not, outside\n"
              "the 1-pixel silhouette band, over the mesh's pixels):\n%s",
              table.aligned().c_str());
  Table meshes_table({"method", "representation", "linear", "refine", "mesh", "iou_min", "holes_max",
                      "phantoms_max", "depth_median"});
  for (size_t b = 0; b < budgets.size(); ++b)
    for (size_t i = 0; i < meshes.size(); ++i) {
      MeshAccuracy& m = per_mesh[b][i];
      meshes_table.addRow({searchMethodName(budgets[b].method), representationName(budgets[b].representation),
                           budgets[b].linear, budgets[b].refine, o.meshes[i], Cell(m.iou_min, 5),
                           Cell(m.holes_max, 4), Cell(m.phantoms_max, 4), Cell(quantile(m.depth_errors, 0.5), 4)});
    }
  std::printf("\nPer mesh, worst view:\n%s", meshes_table.aligned().c_str());
  // The fronts, fastest first.
  for (size_t which = 0; which < measures.size(); ++which) {
    const std::vector<bool>& front = fronts[which];
    for (Representation rep : representations) {
      Table f({"method", "linear", "refine", "iou_min", "holes_max", "depth_median", "depth_p99", "ms"});
      std::vector<size_t> rows;
      for (size_t b = 0; b < budgets.size(); ++b)
        if (front[b] && budgets[b].representation == rep) rows.push_back(b);
      std::sort(rows.begin(), rows.end(), [&](size_t x, size_t y) { return ms[x] < ms[y]; });
      for (size_t b : rows)
        f.addRow({searchMethodName(budgets[b].method), budgets[b].linear, budgets[b].refine, Cell(iou_min[b], 5),
                  Cell(holes_max[b], 4), Cell(median[b], 4), Cell(p99[b], 4), Cell(ms[b], 4)});
      std::printf("\nPareto front, %s, %s against time:\n%s", representationName(rep), measures[which].title,
                  f.aligned().c_str());
    }
  }

  std::vector<Setting> comments = {{"bench", "accuracy"}, {"device", ctx.deviceName()}};
  comments.insert(comments.end(), settings.begin(), settings.end());
  if (!o.csv.empty()) {
    writeCsv(o.csv, table, comments);
    std::printf("\nCSV: %s\n", o.csv.c_str());
  }
  if (!o.plot.empty()) {
    // Per measure and representation, each method's own front (its best budgets).
    std::vector<PlotPanel> panels;
    for (Representation rep : representations)
      for (const Measure& measure : measures) {
        // Log axes: a measure of exactly 0 (no holes) is drawn at 1e-5.
        std::vector<double> error = measure.values;
        for (double& e : error) e = std::max(e, 1e-5);
        PlotPanel panel;
        panel.title = std::string(representationName(rep)) + ": " + measure.title + " against time";
        panel.x_label = "impostor pass, ms per frame";
        panel.y_label = measure.y_label;
        panel.log_y = true;
        for (SearchMethod m : methods) {
          std::vector<Budget> sub;
          std::vector<double> sub_ms, sub_error;
          for (size_t b = 0; b < budgets.size(); ++b)
            if (budgets[b].method == m && budgets[b].representation == rep) {
              sub.push_back(budgets[b]);
              sub_ms.push_back(ms[b]);
              sub_error.push_back(error[b]);
            }
          const std::vector<bool> own = paretoFront(sub, sub_ms, sub_error);
          std::vector<std::pair<double, double>> points;
          for (size_t k = 0; k < sub.size(); ++k)
            if (own[k]) points.push_back({sub_ms[k], sub_error[k]});
          std::sort(points.begin(), points.end());
          PlotSeries s;
          s.title = searchMethodName(m);
          for (auto [x, y] : points) {
            s.x.push_back(x);
            s.y.push_back(y);
          }
          panel.series.push_back(s);
        }
        panels.push_back(panel);
      }
    PlotLayout layout;
    layout.title = "boxcast bench accuracy on " + ctx.deviceName() + " (each method's Pareto front)";
    layout.columns = int(measures.size());  // a row per representation
    writePlotPng(o.plot, panels, layout);
    std::printf("plot: %s\n", o.plot.c_str());
  }
  // Like every bench: non-zero after validation errors, which the figures cannot be trusted with.
  return finishBench(progress, ctx.validationEnabled(), ctx.validationErrors());
}

}  // namespace

Runner addBenchAccuracy(CLI::App& bench) {
  CLI::App* cmd = bench.add_subcommand(
      "accuracy", "error against the mesh ground truth and time, per search method and step budget");
  auto o = std::make_shared<AccuracyOptions>();
  auto methods = std::make_shared<std::string>(), meshes = std::make_shared<std::string>();
  auto linear = std::make_shared<std::string>(), refine = std::make_shared<std::string>();
  auto skip_linear = std::make_shared<std::string>(), skip_refine = std::make_shared<std::string>();
  cmd->add_option("--csv", o->csv, "write every budget's numbers as CSV");
  cmd->add_option("--plot", o->plot, "draw depth error against time as a PNG (gnuplot)");
  cmd->add_flag("--quick", o->quick, "a small set (2 meshes, 64^2 bakes, 96^2 images, 18 budgets): seconds");
  cmd->add_option("--representation", o->representation, "planar, cube or both (default planar)");
  cmd->add_option("--methods", *methods, "comma-separated search methods (default: all)");
  cmd->add_option("--meshes", *meshes, "comma-separated: sphere, cube, torus, asteroid, corpus, open-corpus, corpus mesh names, mesh files");
  cmd->add_option("--linear-steps", *linear, "linear step counts, e.g. 4,10,16");
  cmd->add_option("--refine-steps", *refine, "refinement step counts, e.g. 0,4,8");
  cmd->add_option("--skip-linear", *skip_linear, "minmax-skip: linear_steps (x4 walk steps), e.g. 4,8,12");
  cmd->add_option("--skip-refine", *skip_refine, "minmax-skip: refinement of rays that run out (default 6)");
  cmd->add_option("--resolution", o->resolution, "bake resolution (planar and cube faces)");
  cmd->add_option("--size", o->size, "image side in pixels");
  cmd->add_option("--repeats", o->repeats, "timing passes over all budgets (per view the fastest counts)");
  return [o, methods, meshes, linear, refine, skip_linear, skip_refine]() {
    AccuracyOptions run = *o;
    if (!methods->empty()) run.methods = splitList("--methods", *methods);
    if (!meshes->empty()) run.meshes = splitList("--meshes", *meshes);
    if (!linear->empty()) run.linear = intList("--linear-steps", *linear, 1, 1024);
    if (!refine->empty()) run.refine = intList("--refine-steps", *refine, 0, 64);
    if (!skip_linear->empty()) run.skip_linear = intList("--skip-linear", *skip_linear, 1, 1024);
    if (!skip_refine->empty()) run.skip_refine = intList("--skip-refine", *skip_refine, 0, 64);
    if (run.resolution != 0 && (run.resolution < 8 || run.resolution > 2048))
      throw InputError("--resolution", "expected 8..2048");
    if (run.size != 0 && (run.size < 16 || run.size > 4096)) throw InputError("--size", "expected 16..4096");
    if (run.repeats != 0 && (run.repeats < 1 || run.repeats > 100)) throw InputError("--repeats", "expected 1..100");
    return runBenchAccuracy(run);
  };
}

}  // namespace boxcast::cli
