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

// What the preset leaves open, filled in; true when the bake follows `bake`'s defaults.
bool applyPreset(AccuracyOptions& o) {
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
  return default_bake;
}

// Everything the run measures, settled (and checked) before the device is opened.
struct AccuracyPlan {
  AccuracyOptions o;  // with the preset applied; o.meshes holds the meshes' labels
  bool default_bake = false;
  std::vector<SearchMethod> methods;
  std::vector<Representation> representations;
  std::vector<TriangleMesh> meshes;
  std::vector<Budget> budgets;
  std::vector<glm::vec3> views;

  bool has(Representation r) const {
    return std::find(representations.begin(), representations.end(), r) != representations.end();
  }
};

std::vector<Budget> listBudgets(const AccuracyPlan& plan) {
  std::vector<Budget> budgets;
  for (Representation rep : plan.representations)
    for (SearchMethod m : plan.methods) {
      // The skip's budget is its walk (4 steps per linear step); refine_steps only refine the
      // rays that run out of it.
      const bool skip = m == SearchMethod::minmax_skip;
      for (int n : skip ? plan.o.skip_linear : plan.o.linear)
        for (int r : skip ? plan.o.skip_refine : plan.o.refine) budgets.push_back({m, n, r, rep});
    }
  return budgets;
}

AccuracyPlan planAccuracy(const AccuracyOptions& given) {
  AccuracyPlan plan;
  AccuracyOptions& o = plan.o;
  o = given;
  plan.default_bake = applyPreset(o);
  if (o.methods.empty())
    plan.methods.assign(std::begin(kSearchMethods), std::end(kSearchMethods));
  else
    for (const std::string& m : o.methods) plan.methods.push_back(methodByName(m));
  if (o.representation == "planar" || o.representation == "both") plan.representations.push_back(Representation::planar);
  if (o.representation == "cube" || o.representation == "both") plan.representations.push_back(Representation::cube);
  if (plan.representations.empty())
    throw InputError("--representation", "expected planar, cube or both, got '" + o.representation + "'");
  o.meshes = expandMeshNames(o.meshes);
  for (const std::string& name : o.meshes) plan.meshes.push_back(meshByName(name));
  for (std::string& name : o.meshes) name = meshLabel(name);
  // Fail on an unwritable output before minutes of work, not after.
  for (const std::string& path : {o.csv, o.plot}) {
    if (path.empty()) continue;
    const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    if (!fs::is_directory(parent)) throw InputError(path, "folder '" + parent.string() + "' does not exist");
  }
  plan.budgets = listBudgets(plan);
  plan.views = fourteenViewDirections();
  return plan;
}

// The header's settings, which the CSV's comments repeat.
std::vector<Setting> accuracySettings(const AccuracyPlan& plan, const VulkanContext& ctx) {
  const AccuracyOptions& o = plan.o;
  std::string method_names;
  for (SearchMethod m : plan.methods)
    method_names += (method_names.empty() ? "" : ",") + std::string(searchMethodName(m));
  std::string mesh_names;
  for (const std::string& m : o.meshes) mesh_names += (mesh_names.empty() ? "" : ",") + m;
  return {
      {"preset", o.quick ? "quick" : "full"},
      {"meshes", mesh_names},
      {"representation", o.representation},
      {"bake", plan.default_bake ? std::string("the defaults: 256 planar, 128 a cube face, 4 layers, grown where the report "
                                               "falls short (8 layers, 256 a face)")
                                 : std::to_string(o.resolution) + " (planar and cube faces), 4 layers"},
      {"image", std::to_string(o.size) + "x" + std::to_string(o.size) + ", one instance, 45 deg, 1.4 diagonals away"},
      {"views", std::to_string(plan.views.size()) + " (6 axes + 8 diagonals)"},
      {"methods", method_names},
      {"linear steps", joinInts(o.linear) + " (minmax-skip: " + joinInts(o.skip_linear) + ", 4 walk steps each)"},
      {"refine steps", joinInts(o.refine) + " (minmax-skip: " + joinInts(o.skip_refine) +
                           ", for rays that run out of walk steps)"},
      {"budgets", std::to_string(plan.budgets.size())},
      {"time", "impostor pass, GPU timestamps, per view the fastest of " + std::to_string(o.repeats) +
                   " passes over all budgets, mean over views and meshes (ms per frame)"},
      {"depth error", "|impostor - mesh| view depth / box diagonal, pooled over pixels both cover"},
      {"psnr", "RGB over pixels either covers, 8-bit peak"},
      {"validation", ctx.validationEnabled() ? "on" : "off"}};
}

constexpr double kBakeWork = 4.0;  // per mesh, in units of one budget over one mesh's views

std::vector<Pack> bakeMeshes(const AccuracyPlan& plan, const fs::path& scratch, Progress& progress) {
  const AccuracyOptions& o = plan.o;
  std::vector<Pack> packs;
  for (size_t i = 0; i < plan.meshes.size(); ++i) {
    BakeSettings bake;
    if (!plan.default_bake) {
      bake.planar.resolution = o.resolution;
      bake.cube_resolution = o.resolution;
      bake.fit_to_mesh = false;
    }
    bake.bake_planar = plan.has(Representation::planar);
    bake.bake_cube = plan.has(Representation::cube);
    bake.report = plan.default_bake;  // the fit reads the report
    packs.push_back(bakePackFromMesh(plan.meshes[i], o.meshes[i], scratch / o.meshes[i], bake));
    progress.step("baked " + o.meshes[i], kBakeWork * double(plan.representations.size()));
  }
  return packs;
}

// The ground truth, once per mesh and view: [mesh][view].
struct GroundTruth {
  std::vector<std::vector<ColorImage>> color;
  std::vector<std::vector<std::vector<float>>> depth;
};

GroundTruth renderGroundTruth(VulkanContext& ctx, const AccuracyPlan& plan, const std::vector<Pack>& packs,
                              Progress& progress) {
  const uint32_t size = uint32_t(plan.o.size);
  GroundTruth truth;
  truth.color.resize(plan.meshes.size());
  truth.depth.resize(plan.meshes.size());
  Renderer renderer(ctx, size, size);
  for (size_t i = 0; i < plan.meshes.size(); ++i) {
    const uint32_t mesh_index = renderer.addMesh(plan.meshes[i]);
    for (const glm::vec3& view : plan.views) {
      FrameInput frame;
      frame.camera = cameraFor(packs[i].manifest.box, view);
      frame.meshes = {{mesh_index, glm::mat4(1.0f), groundTruthTint(plan.meshes[i])}};
      renderer.render(frame);
      truth.color[i].push_back(renderer.readColor());
      truth.depth[i].push_back(renderer.readViewDepth());
    }
    progress.step("ground truth " + plan.o.meshes[i], double(plan.representations.size()));
  }
  return truth;
}

// Per budget and mesh, the worst view: the bounds of the real-mesh corpus hold per mesh.
struct MeshAccuracy {
  double iou_min = 1.0, holes_max = 0.0, phantoms_max = 0.0;
  std::vector<float> depth_errors;
};

// Per budget (indexed as plan.budgets), over all meshes and views.
struct BudgetResults {
  std::vector<std::vector<MeshAccuracy>> per_mesh;  // [budget][mesh]
  std::vector<double> ms, median, p99, iou_mean, iou_min, holes_max, phantoms_max, psnr;

  explicit BudgetResults(size_t budgets, size_t meshes)
      : per_mesh(budgets, std::vector<MeshAccuracy>(meshes)), ms(budgets), median(budgets), p99(budgets),
        iou_mean(budgets), iou_min(budgets), holes_max(budgets), phantoms_max(budgets), psnr(budgets) {}
};

void addComparison(const ImageComparison& c, float diagonal, Accumulated& acc, MeshAccuracy& m) {
  for (float e : c.depth_errors) acc.depth_errors.push_back(e / diagonal);
  acc.iou_sum += c.iou;
  acc.iou_min = std::min(acc.iou_min, c.iou);
  acc.holes_max = std::max(acc.holes_max, c.hole_fraction);
  acc.phantoms_max = std::max(acc.phantoms_max, c.phantom_fraction);
  m.iou_min = std::min(m.iou_min, c.iou);
  m.holes_max = std::max(m.holes_max, c.hole_fraction);
  m.phantoms_max = std::max(m.phantoms_max, c.phantom_fraction);
  for (float e : c.depth_errors) m.depth_errors.push_back(e / diagonal);
  acc.color_se += c.color_squared_error;
  acc.color_samples += c.color_samples;
  ++acc.frames;
}

// What one pass of the timing loop shares across budgets.
struct PassInputs {
  VulkanContext& ctx;
  const AccuracyPlan& plan;
  const std::vector<Pack>& packs;
  const GroundTruth& truth;
  Progress& progress;
};

// One pass of budget b over every mesh and view: each frame's time lowers best (its fastest pass,
// [mesh * views + view]); on the first pass the images are compared too, into results.
void measureBudgetPass(const PassInputs& in, int pass, size_t b, std::vector<double>& best, BudgetResults& results) {
  const AccuracyPlan& plan = in.plan;
  const Budget& budget = plan.budgets[b];
  const uint32_t size = uint32_t(plan.o.size);
  ImpostorVariant variant;
  variant.search = budget.method;
  variant.linear_steps = budget.linear;
  variant.refine_steps = budget.refine;
  Renderer renderer(in.ctx, size, size, variant);
  for (const Pack& pack : in.packs) renderer.addPack(pack, glm::vec3(1.0f), budget.representation);
  Accumulated acc;
  for (size_t i = 0; i < plan.meshes.size(); ++i) {
    VisibleSet one;
    one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, float(i))});
    one.pack_offsets.assign(in.packs.size() + 1, 0);
    for (size_t p = i + 1; p <= in.packs.size(); ++p) one.pack_offsets[p] = 1;
    const float diagonal = in.packs[i].manifest.box.diagonal();
    for (size_t v = 0; v < plan.views.size(); ++v) {
      FrameInput frame;
      frame.camera = cameraFor(in.packs[i].manifest.box, plan.views[v]);
      frame.impostors = &one;
      if (i == 0 && v == 0) renderer.render(frame);  // compiles the pipeline: not timed
      renderer.render(frame);
      double& t = best[i * plan.views.size() + v];
      t = std::min(t, renderer.lastPassTimes().impostor_ms);
      if (pass > 0) continue;
      const ImageComparison c = compareImages(renderer.readColor(), renderer.readViewDepth(),
                                              in.truth.color[i][v], in.truth.depth[i][v], true);
      addComparison(c, diagonal, acc, results.per_mesh[b][i]);
    }
    in.progress.step("pass " + std::to_string(pass + 1) + "/" + std::to_string(plan.o.repeats) + " " +
                         searchMethodName(budget.method) + " " + std::to_string(budget.linear) + "+" +
                         std::to_string(budget.refine) + " " + representationName(budget.representation) +
                         " " + plan.o.meshes[i],
                     1.0);
  }
  if (pass > 0) return;
  results.median[b] = quantile(acc.depth_errors, 0.5);
  results.p99[b] = quantile(acc.depth_errors, 0.99);
  results.iou_mean[b] = acc.iou_sum / double(acc.frames);
  results.iou_min[b] = acc.iou_min;
  results.holes_max[b] = acc.holes_max;
  results.phantoms_max[b] = acc.phantoms_max;
  results.psnr[b] = acc.color_samples ? psnrFromMse(acc.color_se / double(acc.color_samples)) : 0.0;
}

BudgetResults measureBudgets(const PassInputs& in) {
  const AccuracyPlan& plan = in.plan;
  BudgetResults results(plan.budgets.size(), plan.meshes.size());
  // Timing passes go over every budget in turn and each frame keeps its fastest pass: other work on
  // a shared machine then slows one pass of every budget, not every repeat of a few of them. The
  // images are compared on the first pass (they do not change between passes).
  const size_t frames = plan.meshes.size() * plan.views.size();
  std::vector<std::vector<double>> best(plan.budgets.size(),
                                        std::vector<double>(frames, std::numeric_limits<double>::infinity()));
  for (int pass = 0; pass < plan.o.repeats; ++pass)
    for (size_t b = 0; b < plan.budgets.size(); ++b) measureBudgetPass(in, pass, b, best[b], results);
  for (size_t b = 0; b < plan.budgets.size(); ++b) {
    double sum = 0.0;
    for (double t : best[b]) sum += t;
    results.ms[b] = sum / double(frames);
  }
  return results;
}

// What each front trades against time; all lower-is-better, so IoU enters as its loss.
struct Measure {
  const char* title;
  const char* y_label;
  std::vector<double> values;
};

std::vector<Measure> frontMeasures(const BudgetResults& r) {
  std::vector<double> iou_loss(r.iou_min.size());
  for (size_t b = 0; b < r.iou_min.size(); ++b) iou_loss[b] = 1.0 - r.iou_min[b];
  return {{"median depth error", "depth error / box diagonal", r.median},
          {"99th percentile depth error", "depth error / box diagonal", r.p99},
          {"1 - worst-view IoU", "1 - IoU (worst view of any mesh)", iou_loss},
          {"worst-view holes", "holes / mesh pixels (worst view)", r.holes_max}};
}

// Every budget's row, as printed and written to the CSV; fronts[k] per frontMeasures()[k].
Table budgetTable(const std::vector<Budget>& budgets, const BudgetResults& r,
                  const std::vector<std::vector<bool>>& fronts) {
  Table table({"method", "representation", "linear", "refine", "iou_mean", "iou_min", "holes_max", "phantoms_max",
               "depth_median",
               "depth_p99", "psnr_db", "ms", "pareto_median", "pareto_p99", "pareto_iou", "pareto_holes"});
  for (size_t b = 0; b < budgets.size(); ++b)
    table.addRow({searchMethodName(budgets[b].method), representationName(budgets[b].representation),
                  budgets[b].linear, budgets[b].refine, Cell(r.iou_mean[b], 5), Cell(r.iou_min[b], 5),
                  Cell(r.holes_max[b], 4), Cell(r.phantoms_max[b], 4),
                  Cell(r.median[b], 4), Cell(r.p99[b], 4), Cell(r.psnr[b], 4), Cell(r.ms[b], 4), int(fronts[0][b]),
                  int(fronts[1][b]), int(fronts[2][b]), int(fronts[3][b])});
  return table;
}

// quantile() reorders the depth errors it reads, hence the results taken as mutable.
void printPerMesh(const AccuracyPlan& plan, BudgetResults& r) {
  Table meshes_table({"method", "representation", "linear", "refine", "mesh", "iou_min", "holes_max",
                      "phantoms_max", "depth_median"});
  for (size_t b = 0; b < plan.budgets.size(); ++b)
    for (size_t i = 0; i < plan.meshes.size(); ++i) {
      MeshAccuracy& m = r.per_mesh[b][i];
      const Budget& budget = plan.budgets[b];
      meshes_table.addRow({searchMethodName(budget.method), representationName(budget.representation),
                           budget.linear, budget.refine, plan.o.meshes[i], Cell(m.iou_min, 5),
                           Cell(m.holes_max, 4), Cell(m.phantoms_max, 4), Cell(quantile(m.depth_errors, 0.5), 4)});
    }
  std::printf("\nPer mesh, worst view:\n%s", meshes_table.aligned().c_str());
}

// The fronts, fastest first.
void printFronts(const AccuracyPlan& plan, const BudgetResults& r, const std::vector<Measure>& measures,
                 const std::vector<std::vector<bool>>& fronts) {
  const std::vector<Budget>& budgets = plan.budgets;
  for (size_t which = 0; which < measures.size(); ++which) {
    const std::vector<bool>& front = fronts[which];
    for (Representation rep : plan.representations) {
      Table f({"method", "linear", "refine", "iou_min", "holes_max", "depth_median", "depth_p99", "ms"});
      std::vector<size_t> rows;
      for (size_t b = 0; b < budgets.size(); ++b)
        if (front[b] && budgets[b].representation == rep) rows.push_back(b);
      std::sort(rows.begin(), rows.end(), [&](size_t x, size_t y) { return r.ms[x] < r.ms[y]; });
      for (size_t b : rows)
        f.addRow({searchMethodName(budgets[b].method), budgets[b].linear, budgets[b].refine, Cell(r.iou_min[b], 5),
                  Cell(r.holes_max[b], 4), Cell(r.median[b], 4), Cell(r.p99[b], 4), Cell(r.ms[b], 4)});
      std::printf("\nPareto front, %s, %s against time:\n%s", representationName(rep), measures[which].title,
                  f.aligned().c_str());
    }
  }
}

// One method's own front (its best budgets) for one representation, as a plotted line.
PlotSeries methodFront(const std::vector<Budget>& budgets, const std::vector<double>& ms,
                       const std::vector<double>& error, SearchMethod m, Representation rep) {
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
  return s;
}

// Per measure and representation, each method's own front (its best budgets).
void writeAccuracyPlot(const AccuracyPlan& plan, const BudgetResults& r, const std::vector<Measure>& measures,
                       const std::string& device_name) {
  std::vector<PlotPanel> panels;
  for (Representation rep : plan.representations)
    for (const Measure& measure : measures) {
      // Log axes: a measure of exactly 0 (no holes) is drawn at 1e-5.
      std::vector<double> error = measure.values;
      for (double& e : error) e = std::max(e, 1e-5);
      PlotPanel panel;
      panel.title = std::string(representationName(rep)) + ": " + measure.title + " against time";
      panel.x_label = "impostor pass, ms per frame";
      panel.y_label = measure.y_label;
      panel.log_y = true;
      for (SearchMethod m : plan.methods) panel.series.push_back(methodFront(plan.budgets, r.ms, error, m, rep));
      panels.push_back(panel);
    }
  PlotLayout layout;
  layout.title = "boxcast bench accuracy on " + device_name + " (each method's Pareto front)";
  layout.columns = int(measures.size());  // a row per representation
  writePlotPng(plan.o.plot, panels, layout);
  std::printf("plot: %s\n", plan.o.plot.c_str());
}

// The run's scratch folder, removed however the run ends.
struct ScratchFolder {
  fs::path dir;
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

int runBenchAccuracy(const AccuracyOptions& given) {
  const AccuracyPlan plan = planAccuracy(given);
  const AccuracyOptions& o = plan.o;
  ContextOptions context_options;
  VulkanContext ctx(context_options);
  const std::vector<Setting> settings = accuracySettings(plan, ctx);
  printBenchHeader(stdout, "accuracy", ctx.deviceName(), settings);

  Progress progress("accuracy", double(plan.meshes.size()) * (kBakeWork + 1.0) * double(plan.representations.size()) +
                                    double(plan.budgets.size() * plan.meshes.size()) * double(o.repeats));
  const fs::path scratch = fs::temp_directory_path() / ("boxcast_bench_accuracy_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  const ScratchFolder cleanup{scratch};

  const std::vector<Pack> packs = bakeMeshes(plan, scratch, progress);
  const GroundTruth truth = renderGroundTruth(ctx, plan, packs, progress);
  BudgetResults results = measureBudgets({ctx, plan, packs, truth, progress});

  const std::vector<Measure> measures = frontMeasures(results);
  std::vector<std::vector<bool>> fronts;
  for (const Measure& m : measures) fronts.push_back(paretoFront(plan.budgets, results.ms, m.values));
  const Table table = budgetTable(plan.budgets, results, fronts);
  std::printf("\nAll budgets (depth errors are fractions of the box diagonal; holes and phantoms are the\n"
              "worst view's mesh-covered pixels the impostor misses, or shows where the mesh is not, outside\n"
              "the 1-pixel silhouette band, over the mesh's pixels):\n%s",
              table.aligned().c_str());
  printPerMesh(plan, results);
  printFronts(plan, results, measures, fronts);

  std::vector<Setting> comments = {{"bench", "accuracy"}, {"device", ctx.deviceName()}};
  comments.insert(comments.end(), settings.begin(), settings.end());
  if (!o.csv.empty()) {
    writeCsv(o.csv, table, comments);
    std::printf("\nCSV: %s\n", o.csv.c_str());
  }
  if (!o.plot.empty()) writeAccuracyPlot(plan, results, measures, ctx.deviceName());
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
