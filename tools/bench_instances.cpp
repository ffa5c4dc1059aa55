// boxcast bench instances: fill rate against instance count (issue 6, point 1). N asteroids (the
// demo's three baked packs) are laid out in front of the camera in two ways:
//
//   fixed-size      every asteroid keeps its size in pixels (--sizes, nominal diameter); they
//                   take a centred patch of a grid that grows with N until it fills the screen,
//                   then further grid layers stack behind, each scaled with its distance so it
//                   projects to the same pixel size (and shifted a little, so the layers are not
//                   perfectly aligned): coverage grows with N, then depth complexity does.
//   fixed-coverage  one screen-filling grid of N cells; the diameter shrinks as 1/sqrt(N), so the
//                   nominal discs cover --coverage of the screen whatever N.
//
// Each layout is drawn as impostors (the renderer, its defaults: 10 linear + 8 binary steps, true
// depth out) and as its polygon peer (runtime/instanced_meshes.h): the source meshes at full
// detail, and with meshoptimizer LODs picked by projected error. Per row: the median frame time
// from GPU timestamps after a warm-up; its vertex part, measured by drawing the same frame into a
// tiny target with the same projection (vertex shading, binning and set-up, almost no fragments;
// on llvmpipe one tile, so set-up there is single-threaded and can cost more than in the full
// frame); the fragment part as the difference, at least 0; covered pixels; fragments shaded per covered pixel (a
// counting variant, one frame); Mpix/s = covered pixels / frame time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>
#include <set>


#include "asteroid_packs.h"
#include "bench_commands.h"
#include "bench_output.h"
#include "core/input_error.h"
#include "mesh_lods.h"
#include "runtime/instanced_meshes.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"

namespace boxcast::cli {
namespace {

struct InstancesOptions {
  std::vector<int> counts = {1000, 4000, 16000, 64000, 250000, 1000000};
  std::vector<double> sizes = {4.0};  // fixed-size layout: nominal diameters (px)
  std::vector<std::string> layouts = {"fixed-size", "fixed-coverage"};
  std::vector<std::string> methods = {"impostor", "mesh-full", "mesh-lod"};
  double coverage = 0.5;  // fixed-coverage layout: share of the screen the nominal discs cover
  int width = 1024, height = 768;
  int frames = 3, warmup = 1;
  double max_seconds = 10.0;  // per measurement: no further timed frames once this is spent
  double lod_error_px = 1.0;      // mesh-lod: coarsest LOD whose error projects to <= this
  double small_radius_px = kSmallInstanceRadiusPixels;  // impostor: the small-instance pass's bound
  double max_triangles = 1.2e8;   // mesh-full/-lod rows above this many triangles a frame: skipped
  uint32_t seed = 1;
  bool quick = false;
  std::string csv, plot;
  CLI::Option *counts_flag = nullptr, *width_flag = nullptr, *height_flag = nullptr, *frames_flag = nullptr;
};

constexpr float kFovDegrees = 45.0f;
constexpr float kFrontDepth = 20.0f;  // view depth of the first grid layer (world units)
const float kLodRatios[] = {0.5f, 0.1f, 0.02f};  // share of the full mesh's triangles per LOD

uint64_t coveredPixels(const std::vector<float>& depth) {
  return uint64_t(std::count_if(depth.begin(), depth.end(), [](float d) { return std::isfinite(d); }));
}

// World units per pixel at view depth 1.
float worldPerPixelAtUnitDepth(int height) {
  return 2.0f * std::tan(glm::radians(kFovDegrees) * 0.5f) / float(height);
}

// A uniformly random unit quaternion (Shoemake).
glm::vec4 randomRotation(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float u1 = u(rng), u2 = 6.2831853f * u(rng), u3 = 6.2831853f * u(rng);
  const float a = std::sqrt(1.0f - u1), b = std::sqrt(u1);
  return {a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)};
}

struct Field {
  std::vector<shader::InstanceData> instances;
  double object_px = 0;  // nominal diameter on screen
  int layers = 1;
};

// `n` cells of `cell` pixels in a patch centred on the screen, at most cols_max x rows_max, with
// the screen's aspect; appends the pixel centres.
void gridPatch(size_t n, double cell, int cols_max, int rows_max, double offset_x, double offset_y,
               int width, int height, std::vector<glm::dvec2>& centres) {
  int cols = std::min(cols_max, int(std::ceil(std::sqrt(double(n) * cols_max / std::max(rows_max, 1)))));
  cols = std::max(cols, 1);
  int rows = int((n + size_t(cols) - 1) / size_t(cols));
  if (rows > rows_max) {
    rows = rows_max;
    cols = int((n + size_t(rows) - 1) / size_t(rows));
  }
  const double x0 = 0.5 * (width - cols * cell) + offset_x, y0 = 0.5 * (height - rows * cell) + offset_y;
  for (size_t i = 0; i < n; ++i)
    centres.push_back({x0 + (double(i % size_t(cols)) + 0.5) * cell, y0 + (double(i / size_t(cols)) + 0.5) * cell});
}

// The nominal diameter (px) makeField gives the layout.
double makeFieldObjectPx(const std::string& layout, size_t n, double size_px, const InstancesOptions& o) {
  if (layout != "fixed-coverage") return size_px;
  const int cols = int(std::ceil(std::sqrt(double(n) * o.width / o.height)));
  const int rows = int((n + size_t(cols) - 1) / size_t(cols));
  return std::min(double(o.width) / cols, double(o.height) / rows) * std::sqrt(4.0 * o.coverage / 3.14159265358979);
}

// The asteroid's nominal radius is 1 (model units), so scale = world diameter / 2.
Field makeField(const std::string& layout, size_t n, double size_px, const InstancesOptions& o) {
  Field field;
  const double disc_per_cell = std::sqrt(4.0 * o.coverage / 3.14159265358979);  // diameter / cell
  const float wpp = worldPerPixelAtUnitDepth(o.height);
  std::vector<glm::dvec2> centres;
  std::vector<int> layer_of;
  if (layout == "fixed-coverage") {
    const int cols = int(std::ceil(std::sqrt(double(n) * o.width / o.height)));
    const int rows = int((n + size_t(cols) - 1) / size_t(cols));
    const double cell = std::min(double(o.width) / cols, double(o.height) / rows);
    field.object_px = cell * disc_per_cell;
    gridPatch(n, cell, cols, rows, 0, 0, o.width, o.height, centres);
    layer_of.assign(n, 0);
  } else {
    field.object_px = size_px;
    const double cell = size_px / disc_per_cell;
    const int cols_max = std::max(1, int(o.width / cell)), rows_max = std::max(1, int(o.height / cell));
    const size_t capacity = size_t(cols_max) * size_t(rows_max);
    for (size_t done = 0, layer = 0; done < n; ++layer) {
      const size_t here = std::min(capacity, n - done);
      // Golden-ratio shifts of whole layers: no two line up.
      const double fx = std::fmod(double(layer) * 0.6180339887, 1.0), fy = std::fmod(double(layer) * 0.7548776662, 1.0);
      gridPatch(here, cell, cols_max, rows_max, layer ? (fx - 0.5) * cell : 0, layer ? (fy - 0.5) * cell : 0,
                o.width, o.height, centres);
      layer_of.insert(layer_of.end(), here, int(layer));
      done += here;
      field.layers = int(layer) + 1;
    }
  }
  // Layer k sits at depth D0 * r^k, r leaving room for the asteroids' depth (radius up to ~1.4).
  const double r = 1.0 + 3.0 * field.object_px * wpp;
  std::mt19937 rng(o.seed);
  field.instances.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const float depth = kFrontDepth * float(std::pow(r, layer_of[i]));
    const float scale = 0.5f * float(field.object_px) * wpp * depth;
    const float x = float(centres[i].x - 0.5 * o.width) * wpp * depth;
    const float y = -float(centres[i].y - 0.5 * o.height) * wpp * depth;
    const float kind = float(i % kAsteroidKinds);
    field.instances.push_back({glm::vec4(x, y, -depth, 0.0f), randomRotation(rng), glm::vec4(scale, scale, scale, kind)});
  }
  return field;
}

struct Measurement {
  double frame_ms = NAN, vertex_ms = NAN;
  uint64_t covered = 0, shaded = 0, triangles = 0;
  std::string lods;
};

// Seconds a frame takes on lavapipe, 2 cores, roughly (fitted to this machine's runs; for the ETA
// only): impostors by instances and fragments (~ diameter^2), meshes by triangles.
double estimatedFrameSeconds(const std::string& method, size_t n, double object_px, uint64_t triangles, bool tiny) {
  if (method == "impostor") return double(n) * (tiny ? 3e-6 : 35e-6 + 0.65e-6 * object_px * object_px);
  const double full = double(n) * 15e-6 + double(triangles) * 0.16e-6;
  return tiny ? 0.55 * full : full;
}

// A measurement: warm-up (where a frame is cheap), timed frames up to --frames or --max-seconds,
// at full size and tiny, and one counting frame.
double estimatedSeconds(const std::string& method, size_t n, double object_px, uint64_t triangles,
                        const InstancesOptions& o) {
  double total = 0.5;
  for (bool tiny : {false, true}) {
    const double frame = estimatedFrameSeconds(method, n, object_px, triangles, tiny);
    const int timed = std::clamp(int(std::ceil(o.max_seconds / std::max(frame, 1e-6))), 1, o.frames);
    total += frame * (timed + (frame < 2.0 ? o.warmup : 0) + (tiny ? 0 : 1));
  }
  return total;
}

// --quick's small defaults; flags given explicitly still win.
void applyQuickDefaults(InstancesOptions& o) {
  if (!o.quick) return;
  if (!o.counts_flag->count()) o.counts = {300, 3000};
  if (!o.width_flag->count()) o.width = 320;
  if (!o.height_flag->count()) o.height = 240;
  if (!o.frames_flag->count()) o.frames = 2;
}

void checkInstancesOptions(const InstancesOptions& o) {
  if (o.counts.empty()) throw InputError("--counts", "expected at least one count");
  for (int n : o.counts)
    if (n < 1 || n > 4000000) throw InputError("--counts", "expected counts in 1..4000000, got " + std::to_string(n));
  for (double s : o.sizes)
    if (!(s >= 0.5 && s <= 512)) throw InputError("--sizes", "expected diameters in 0.5..512 pixels");
  for (const std::string& l : o.layouts)
    if (l != "fixed-size" && l != "fixed-coverage")
      throw InputError("--layouts", "unknown layout '" + l + "' (fixed-size, fixed-coverage)");
  for (const std::string& m : o.methods)
    if (m != "impostor" && m != "mesh-full" && m != "mesh-lod")
      throw InputError("--methods", "unknown method '" + m + "' (impostor, mesh-full, mesh-lod)");
  if (!(o.coverage > 0 && o.coverage <= 1)) throw InputError("--coverage", "expected a share in (0, 1]");
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw InputError("--width/--height", "expected 16..8192");
  if (o.frames < 1 || o.frames > 1000) throw InputError("--frames", "expected 1..1000");
  if (o.warmup < 0 || o.warmup > 100) throw InputError("--warmup", "expected 0..100");
  if (!(o.lod_error_px > 0)) throw InputError("--lod-error", "expected a positive number of pixels");
  if (!(o.small_radius_px >= 0) || !std::isfinite(o.small_radius_px))
    throw InputError("--small-radius", "expected a radius in pixels >= 0");
  if (!(o.max_triangles > 0)) throw InputError("--max-triangles", "expected a positive number");
  if (!(o.max_seconds > 0)) throw InputError("--max-seconds", "expected a positive number of seconds");
  // Refuse a bad output path now, not after the whole run.
  checkOutputFolders({o.csv, o.plot});
}

const glm::vec3 kRockColors[kAsteroidKinds] = {{0.8f, 0.72f, 0.64f}, {0.85f, 0.82f, 0.78f}, {0.72f, 0.64f, 0.56f}};

// Every target a row is drawn into: the full frame, a tiny one for the vertex part (the same
// frame, same projection, into about 1/64 of the width and height), and a fragment-counting one;
// as impostors and as meshes.
struct InstancesTargets {
  uint32_t width, height, tiny_w, tiny_h;
  Renderer impostors, impostors_tiny, impostors_counting;
  InstancedMeshes meshes, meshes_tiny, meshes_counting;
  std::vector<float> radii;  // the packs' bounding radii, which the cull reads

  static ImpostorVariant countingVariant() {
    ImpostorVariant counting_variant;
    counting_variant.count_fragments = true;
    return counting_variant;
  }

  InstancesTargets(VulkanContext& ctx, const InstancesOptions& o, const std::vector<Pack>& packs,
                   const std::vector<std::vector<MeshLod>>& lods)
      : width(uint32_t(o.width)), height(uint32_t(o.height)), tiny_w(std::max(4u, width / 64)),
        tiny_h(std::max(3u, uint32_t(std::lround(double(tiny_w) * height / width)))),
        impostors(ctx, width, height), impostors_tiny(ctx, tiny_w, tiny_h),
        impostors_counting(ctx, width, height, countingVariant()), meshes(ctx, width, height),
        meshes_tiny(ctx, tiny_w, tiny_h), meshes_counting(ctx, width, height, true) {
    for (Renderer* r : {&impostors, &impostors_counting}) r->setSmallInstanceRadius(float(o.small_radius_px));
    // The tiny target sends the instances the full one does to the small-instance pass.
    impostors_tiny.setSmallInstanceRadius(float(o.small_radius_px) * float(tiny_h) / float(height));
    for (int k = 0; k < kAsteroidKinds; ++k) {
      for (Renderer* r : {&impostors, &impostors_tiny, &impostors_counting})
        r->addPack(packs[size_t(k)], kRockColors[k], Representation::automatic, asteroidPackFolder(k).string());
      for (InstancedMeshes* m : {&meshes, &meshes_tiny, &meshes_counting}) m->addMesh(lods[size_t(k)], kRockColors[k]);
    }
    meshes_tiny.setLodReferenceHeight(height);  // the tiny target draws the LODs the full one draws
    radii = impostors.packRadii();
  }
};

std::vector<Setting> instancesSettings(const InstancesOptions& o, const std::vector<std::vector<MeshLod>>& lods,
                                       const InstancesTargets& t) {
  auto join = [](const auto& values) {
    std::string s;
    for (const auto& v : values) s += (s.empty() ? "" : ",") + Cell(v).text();
    return s;
  };
  std::string lod_text;
  for (size_t l = 0; l < lods[0].size(); ++l)
    lod_text += (l ? ", " : "") + std::to_string(lods[0][l].mesh.triangles.size()) + " tris (error " +
                Cell(double(lods[0][l].error_model), 3).text() + ")";
  return {
      {"resolution", std::to_string(t.width) + "x" + std::to_string(t.height)},
      {"counts", join(o.counts)},
      {"layouts", join(o.layouts)},
      {"fixed-size diameters (px)", join(o.sizes)},
      {"fixed-coverage share", Cell(o.coverage).text()},
      {"methods", join(o.methods)},
      {"frames", "up to " + std::to_string(o.frames) + " timed (median; fewer once a measurement has spent " +
                     Cell(o.max_seconds).text() + " s) after " + std::to_string(o.warmup) +
                     " warm-up (skipped where a frame takes over 2 s: its cost is then the work itself)"},
      {"impostor", std::string("the renderer's default variant: 3 planar packs (128^2, 4 layers), ") +
                       searchMethodName(ImpostorVariant{}.search) + " " + std::to_string(ImpostorVariant{}.linear_steps) +
                       "+" + std::to_string(ImpostorVariant{}.refine_steps) + " steps, " +
                       (ImpostorVariant{}.write_depth ? "true depth output" : "box-face depth") +
                       ", instances up to " + Cell(o.small_radius_px, 3).text() + " px radius by the small-instance pass"},
      {"mesh", "indexed, back faces culled, early depth, front to back; asteroid LODs (kind 0): " + lod_text},
      {"mesh-lod rule", "coarsest LOD whose error projects to <= " + Cell(o.lod_error_px).text() + " px"},
      {"mesh skipped above", Cell(o.max_triangles, 3).text() + " triangles a frame (--max-triangles)"},
      {"vertex_ms", "the same frame at " + std::to_string(t.tiny_w) + "x" + std::to_string(t.tiny_h) +
                        " with the same projection; fragment_ms = frame_ms - vertex_ms (at least 0). On llvmpipe that "
                        "target is one 64x64 tile, so its triangle set-up runs on one thread: for many small "
                        "triangles vertex_ms can exceed frame_ms"},
      {"mpix_per_s", "covered pixels / frame_ms"},
      {"camera", "fov 45, first layer at depth 20, asteroids of nominal radius 1 (model units)"},
      {"seed", std::to_string(o.seed)},
  };
}

// One field of the work list: a layout at one size (0 for fixed-coverage) and count.
struct FieldJob {
  std::string layout;
  double size_px;
  size_t n;
};

std::vector<FieldJob> listJobs(const InstancesOptions& o) {
  std::vector<FieldJob> jobs;
  for (const std::string& layout : o.layouts)
    for (double size : layout == "fixed-size" ? o.sizes : std::vector<double>{0.0})
      for (int n : o.counts) jobs.push_back({layout, size, size_t(n)});
  return jobs;
}

// Triangles per instance of the mesh methods, from the LOD rule at the nominal size (estimates).
uint64_t trianglesPerInstance(const std::string& method, double object_px, const std::vector<std::vector<MeshLod>>& lods,
                              const InstancesOptions& o) {
  if (method == "impostor") return 12;
  size_t lod = 0;
  if (method == "mesh-lod")
    for (size_t l = lods[0].size() - 1; l > 0 && lod == 0; --l)
      if (lods[0][l].error_model * 0.5 * object_px <= o.lod_error_px) lod = l;
  return lods[0][lod].mesh.triangles.size();
}

// The estimated seconds of one row (0 for a mesh row over --max-triangles, which is not drawn).
double estimatedRowSeconds(const std::string& method, size_t n, double object_px,
                           const std::vector<std::vector<MeshLod>>& lods, const InstancesOptions& o) {
  const uint64_t triangles = n * trianglesPerInstance(method, object_px, lods, o);
  return method == "impostor" || double(triangles) <= o.max_triangles
             ? estimatedSeconds(method, n, object_px, triangles, o)
             : 0.0;
}

// The median of timed frames of `draw` (ms): warm-up only where a frame is cheap; timing stops
// once max_seconds are spent. *count, when given, is the number of frames timed.
template <typename Draw>
double timedMedian(const InstancesOptions& o, Draw&& draw, int* count) {
  std::vector<double> ms;
  double spent = 0;
  int warm = o.warmup;
  while (int(ms.size()) < o.frames) {
    const double t = draw();
    spent += t / 1000.0;
    if (warm > 0 && t < 2000.0) {
      --warm;
      continue;
    }
    warm = 0;
    ms.push_back(t);
    if (spent >= o.max_seconds) break;
  }
  if (count) *count = int(ms.size());
  return median(ms);
}

struct Row {
  Measurement m;
  std::string note;
  int frames_timed = 0;
};

Row measureImpostors(InstancesTargets& t, const FrameInput& frame, const VisibleSet& visible,
                     const InstancesOptions& o) {
  Row row;
  Measurement& m = row.m;
  m.frame_ms = timedMedian(o, [&] { t.impostors.render(frame); return t.impostors.lastPassTimes().total_ms; },
                           &row.frames_timed);
  m.covered = coveredPixels(t.impostors.readViewDepth());
  m.vertex_ms = timedMedian(o, [&] { t.impostors_tiny.render(frame); return t.impostors_tiny.lastPassTimes().total_ms; },
                            nullptr);
  t.impostors_counting.render(frame);
  m.shaded = t.impostors_counting.lastShadedFragments();
  m.triangles = 12 * uint64_t(visible.instances.size());
  return row;
}

Row measureMeshes(InstancesTargets& t, const std::string& method, const FrameInput& frame, const VisibleSet& visible,
                  const InstancesOptions& o) {
  Row row;
  Measurement& m = row.m;
  const Camera& camera = frame.camera;
  const float lod_error = method == "mesh-lod" ? float(o.lod_error_px) : -1.0f;
  // The triangle count is known before drawing: a frame over the budget is not drawn.
  std::vector<uint64_t> lod_instances;
  m.triangles = t.meshes.plannedTriangles(camera, visible, lod_error, &lod_instances);
  std::string mix;
  for (uint64_t c : lod_instances) {
    if (!mix.empty()) mix += '/';
    mix += std::to_string(c);
  }
  m.lods = method == "mesh-lod" ? mix : "";
  if (double(m.triangles) > o.max_triangles) {
    row.note = "skipped: " + Cell(double(m.triangles), 3).text() + " triangles > --max-triangles";
    return row;
  }
  m.frame_ms = timedMedian(
      o, [&] { t.meshes.render(camera, frame.light, visible, lod_error); return t.meshes.lastTimes().total_ms; },
      &row.frames_timed);
  m.covered = coveredPixels(t.meshes.readViewDepth());
  m.vertex_ms = timedMedian(
      o, [&] { t.meshes_tiny.render(camera, frame.light, visible, lod_error); return t.meshes_tiny.lastTimes().total_ms; },
      nullptr);
  t.meshes_counting.render(camera, frame.light, visible, lod_error);
  m.shaded = t.meshes_counting.lastShadedFragments();
  return row;
}

// The table's row and the progress line's text.
std::string recordRow(Table& table, const FieldJob& job, const Field& field, const std::string& method, const Row& row,
                   const InstancesTargets& t) {
  const Measurement& m = row.m;
  const bool drawn = std::isfinite(m.frame_ms);
  const double covered = drawn ? double(m.covered) : NAN;
  table.addRow({job.layout, Cell(field.object_px, 3), job.n, method, drawn ? Cell(row.frames_timed) : Cell(NAN),
                Cell(m.frame_ms, 4), Cell(m.vertex_ms, 4),
                Cell(std::max(m.frame_ms - m.vertex_ms, 0.0), 4), drawn ? Cell(m.covered) : Cell(NAN),
                Cell(covered / (double(t.width) * t.height), 3), drawn ? Cell(m.shaded) : Cell(NAN),
                Cell(double(m.shaded) / std::max(covered, 1.0), 3),
                Cell(covered / m.frame_ms / 1000.0, 4), m.triangles, m.lods, row.note});
  char line[256];
  std::snprintf(line, sizeof(line), "%s %.3g px, N=%zu, %s: %s", job.layout.c_str(), field.object_px, job.n,
                method.c_str(),
                drawn ? (Cell(m.frame_ms, 4).text() + " ms/frame, " + std::to_string(m.covered) + " px covered").c_str()
                      : row.note.c_str());
  return line;
}

void writeInstancesPlot(const Table& table, const InstancesOptions& o, const std::string& device_name,
                        const InstancesTargets& t) {
  std::vector<PlotPanel> panels = {
      {"frame time (GPU timestamps, median)", "instances", "ms per frame", true, true, {}, "below"},
      {"fill rate", "instances", "covered Mpix/s", true, true, {}, "below"},
      {"fragments shaded per covered pixel", "instances", "fragments / covered pixel", true, true, {}, "below"},
      {"vertex part (tiny target, same projection)", "instances", "ms per frame", true, true, {}, "below"}};
  const char* columns[] = {"frame_ms", "mpix_per_s", "fragments_per_covered_px", "vertex_ms"};
  std::set<std::pair<std::string, std::string>> series;  // (layout, object_px) in row order
  std::vector<std::pair<std::string, std::string>> order;
  for (size_t r = 0; r < table.rows().size(); ++r) {
    const std::string layout = table.at(r, "layout").text();
    const std::string px = layout == "fixed-size" ? table.at(r, "object_px").text() : "";
    if (series.insert({layout, px}).second) order.push_back({layout, px});
  }
  // Colour by method, dash by layout (and size).
  for (size_t p = 0; p < panels.size(); ++p)
    for (size_t li = 0; li < order.size(); ++li)
      for (size_t mi = 0; mi < o.methods.size(); ++mi) {
        const auto& [layout, px] = order[li];
        const std::string& method = o.methods[mi];
        std::vector<std::pair<std::string, std::string>> where = {{"layout", layout}, {"method", method}};
        if (!px.empty()) where.push_back({"object_px", px});
        const std::string title = method + ", " + layout + (px.empty() ? "" : " " + px + " px");
        panels[p].series.push_back(tableSeries(table, title, "instances", columns[p], where));
        panels[p].series.back().color = int(mi % 8) + 1;
        panels[p].series.back().dash = int(li) + 1;
      }
  writePlotAndPrint(o.plot, panels,
                    {"boxcast bench instances: " + device_name + ", " + std::to_string(t.width) + "x" +
                         std::to_string(t.height),
                     760, 620, 2});
}

int runInstances(InstancesOptions o) {
  applyQuickDefaults(o);
  checkInstancesOptions(o);
  std::sort(o.counts.begin(), o.counts.end());

  std::vector<Pack> packs;
  std::vector<std::vector<MeshLod>> lods;
  for (int k = 0; k < kAsteroidKinds; ++k) {
    packs.push_back(asteroidPack(k, asteroidPackFolder(k)));
    lods.push_back(simplifiedLods(asteroidMesh(k), kLodRatios));
  }
  VulkanContext ctx(ContextOptions{});
  InstancesTargets targets(ctx, o, packs, lods);
  std::vector<Setting> settings = instancesSettings(o, lods, targets);
  printBenchHeader(stdout, "instances", ctx.deviceName(), settings);
  settings.insert(settings.begin(), Setting{"device", ctx.deviceName()});
  settings.insert(settings.begin(), Setting{"bench", "boxcast bench instances"});

  // The work list first, so progress can tell how much is left.
  const std::vector<FieldJob> jobs = listJobs(o);
  double total_work = 0;
  for (const FieldJob& j : jobs) {
    const double px = makeFieldObjectPx(j.layout, j.n, j.size_px, o);
    for (const std::string& m : o.methods) total_work += estimatedRowSeconds(m, j.n, px, lods, o);
  }
  std::printf("  estimated time: %s (a rough model of this machine)\n", formatDuration(total_work).c_str());
  std::fflush(stdout);
  Progress progress("instances", total_work);

  Table table({"layout", "object_px", "instances", "method", "frames", "frame_ms", "vertex_ms", "fragment_ms",
               "covered_px", "coverage", "shaded_fragments", "fragments_per_covered_px", "mpix_per_s",
               "triangles", "lod_instances", "note"});
  Camera camera;
  camera.eye = {0.0f, 0.0f, 0.0f};
  camera.target = {0.0f, 0.0f, -1.0f};
  camera.fov_y_degrees = kFovDegrees;
  camera.near_plane = 0.1f;
  const glm::mat4 view = camera.view();
  const glm::mat4 view_proj = camera.projection(float(targets.width) / float(targets.height)) * view;
  VisibleSet visible;
  VisibilityScratch scratch;
  for (const FieldJob& job : jobs) {
    const Field field = makeField(job.layout, job.n, job.size_px, o);
    cullAndSortFrontToBack(field.instances, targets.radii, view, view_proj, visible, scratch);
    FrameInput frame;
    frame.camera = camera;
    frame.impostors = &visible;
    for (const std::string& method : o.methods) {
      const Row row = method == "impostor" ? measureImpostors(targets, frame, visible, o)
                                           : measureMeshes(targets, method, frame, visible, o);
      progress.step(recordRow(table, job, field, method, row, targets),
                    estimatedRowSeconds(method, job.n, field.object_px, lods, o));
    }
  }
  printTableAndCsv(table, o.csv, settings);
  if (!o.plot.empty()) writeInstancesPlot(table, o, ctx.deviceName(), targets);
  return finishBench(progress, ctx.validationEnabled(), ctx.validationErrors());
}

}  // namespace

Runner addBenchInstances(CLI::App& bench) {
  auto o = std::make_shared<InstancesOptions>();
  CLI::App* cmd = bench.add_subcommand("instances", "fill rate against instance count, impostors and their polygon peer");
  o->counts_flag = cmd->add_option("--counts", o->counts, "instance counts (default 1000,4000,16000,64000,250000,1000000)")->delimiter(',');
  cmd->add_option("--sizes", o->sizes, "fixed-size layout: nominal diameters in pixels (default 4)")->delimiter(',');
  cmd->add_option("--layouts", o->layouts, "fixed-size,fixed-coverage (default both)")->delimiter(',');
  cmd->add_option("--methods", o->methods, "impostor,mesh-full,mesh-lod (default all)")->delimiter(',');
  cmd->add_option("--coverage", o->coverage, "fixed-coverage layout: share of the screen covered (default 0.5)");
  o->width_flag = cmd->add_option("--width", o->width, "image width (px, default 1024)");
  o->height_flag = cmd->add_option("--height", o->height, "image height (px, default 768)");
  o->frames_flag = cmd->add_option("--frames", o->frames, "timed frames per measurement, median reported (default 3)");
  cmd->add_option("--warmup", o->warmup, "untimed frames before them, where a frame takes under 2 s (default 1)");
  cmd->add_option("--max-seconds", o->max_seconds, "per measurement: no more timed frames once this is spent (default 10)");
  cmd->add_option("--lod-error", o->lod_error_px, "mesh-lod: largest projected LOD error in pixels (default 1)");
  cmd->add_option("--small-radius", o->small_radius_px,
                  "impostor: instances up to this radius (px) are ray-cast by the small-instance pass, 0 = none "
                  "(default " + Cell(double(kSmallInstanceRadiusPixels), 3).text() + ")");
  cmd->add_option("--max-triangles", o->max_triangles, "skip mesh rows above this many triangles a frame (default 1.2e8)");
  cmd->add_option("--seed", o->seed, "rotations (default 1)");
  cmd->add_flag("--quick", o->quick, "a small run for tests: 300 and 3000 instances at 320x240, 2 frames (unless given)");
  cmd->add_option("--csv", o->csv, "write the table as CSV");
  cmd->add_option("--plot", o->plot, "write a PNG plot (gnuplot)");
  return [o] { return runInstances(*o); };
}

}  // namespace boxcast::cli
