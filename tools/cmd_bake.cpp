// boxcast bake MESH... -o PACK: one source into one pack folder; several meshes into PACK/<stem>/
// each, baked by a pool of workers (meshes in parallel; each bake splits the remaining cores).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "baker/bake_pack.h"
#include "baker/bake_report.h"
#include "cli_common.h"
#include "core/input_error.h"

namespace boxcast::cli {
namespace {

struct BakeOptions {
  std::vector<std::string> meshes;
  std::string out;
  int layers = 4;
  int resolution = 256;
  int cube_resolution = 128;
  std::string axis = "auto";
  std::string representation = "both";
  std::string frames;
  std::string deform;
  int frame_count = 16;
  int fps = 24;
  std::string report;
  bool force = false;
  int jobs = 0;
};

int axisFromName(const std::string& name) {
  if (name == "auto") return -1;
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  throw InputError("--axis", "expected auto, x, y or z, got '" + name + "'");
}

BakeSettings settingsFrom(const BakeOptions& o) {
  BakeSettings s;
  s.planar.resolution = o.resolution;
  s.planar.layers = o.layers;
  s.planar.axis = axisFromName(o.axis);
  if (o.representation != "planar" && o.representation != "cube" && o.representation != "both")
    throw InputError("--representation", "expected planar, cube or both, got '" + o.representation + "'");
  s.bake_planar = o.representation != "cube";
  s.bake_cube = o.representation != "planar";
  s.cube_resolution = o.cube_resolution;
  if (o.layers < 2 || o.layers > 8 || o.layers % 2 != 0)
    throw InputError("--layers", "expected 2, 4, 6 or 8, got " + std::to_string(o.layers));
  if (o.resolution < 8 || o.resolution > 4096)
    throw InputError("--resolution", "expected 8..4096, got " + std::to_string(o.resolution));
  if (o.cube_resolution < 8 || o.cube_resolution > 4096)
    throw InputError("--cube-resolution", "expected 8..4096, got " + std::to_string(o.cube_resolution));
  if (!o.deform.empty()) {
    s.deform = deformationFromName(o.deform);
    s.frame_count = o.frame_count;
  }
  s.frames_per_second = o.fps;
  return s;
}

nlohmann::json reportJson(const std::string& source, const Pack& pack) {
  nlohmann::json reps = nlohmann::json::object();
  for (const RepresentationReport& r : pack.manifest.report)
    reps[r.representation] = {{"lost_surface_fraction", r.lost_surface_fraction},
                              {"max_depth_complexity", r.max_depth_complexity},
                              {"view_count", r.view_count},
                              {"silhouette_iou", r.silhouette_iou},
                              {"median_depth_error", r.median_depth_error},
                              {"p99_depth_error", r.p99_depth_error}};
  return {{"source", source}, {"representations", reps}};
}

// Progress: a redrawn bar when stderr is a terminal, plain lines otherwise.
class ProgressBoard {
 public:
  ProgressBoard(size_t total) : total_(total), tty_(::isatty(2) != 0) {}
  void line(const std::string& text) {
    std::lock_guard lock(mutex_);
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  void finished() {
    std::lock_guard lock(mutex_);
    ++done_;
  }
  void draw(const std::string& name, const BakeProgress& p) {
    if (!tty_) return;
    std::lock_guard lock(mutex_);
    const int total = std::max(1, p.rows_total.load());
    const double mesh = std::min(1.0, static_cast<double>(p.rows_done) / total);
    const double all = (static_cast<double>(done_) + mesh) / static_cast<double>(total_);
    const int width = 30, filled = static_cast<int>(all * width);
    std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu  %s %3.0f %%", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done_, total_, name.c_str(), 100.0 * mesh);
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  size_t total_, done_ = 0;
  bool tty_;
};

int runBake(const BakeOptions& o) {
  const BakeSettings base = settingsFrom(o);
  std::vector<BakeSource> sources;
  if (!o.frames.empty()) sources.push_back({"", o.frames});
  for (const std::string& mesh : o.meshes) sources.push_back({mesh, ""});
  if (sources.empty()) throw InputError("bake", "no mesh given (MESH... or --frames PATTERN)");
  const bool many = sources.size() > 1;

  // Meshes in parallel, each bake with its share of the cores, so the pool never runs more
  // threads than cores (plus a watcher that only redraws the bar).
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, static_cast<int>(sources.size()));
  BakeSettings settings = base;
  settings.threads = std::max(1, cores / workers);

  ProgressBoard board(sources.size());
  std::atomic<size_t> next{0};
  std::atomic<int> failures{0};
  std::mutex report_mutex;
  nlohmann::json reports = nlohmann::json::array();
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (size_t k = next++; k < sources.size(); k = next++) {
        const BakeSource& source = sources[k];
        std::filesystem::path pack_dir = o.out;
        if (many) pack_dir /= std::filesystem::path(source.frames_pattern.empty() ? source.mesh : "frames").stem();
        try {
          if (!o.force && packUpToDate(source, pack_dir, settings)) {
            board.line(source.name() + " -> " + pack_dir.string() + ": up to date");
            board.finished();
            continue;
          }
          const auto start = std::chrono::steady_clock::now();
          BakeProgress progress;
          std::atomic<bool> baking{true};
          std::thread watcher([&] {
            while (baking) {
              board.draw(source.name(), progress);
              std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
          });
          Pack pack;
          try {
            pack = bakePackFromSource(source, pack_dir, settings, &progress);
          } catch (...) {
            baking = false;
            watcher.join();
            throw;
          }
          baking = false;
          watcher.join();
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          char head[512];
          std::snprintf(head, sizeof head, "baked %s -> %s (%.2f s)", source.name().c_str(), pack_dir.string().c_str(),
                        seconds);
          board.line(std::string(head) + "\n" + formatReport(pack.manifest.report));
          std::printf("baked %s -> %s\n", source.name().c_str(), pack_dir.string().c_str());
          std::lock_guard lock(report_mutex);
          reports.push_back(reportJson(source.name(), pack));
        } catch (const std::exception& e) {
          board.line(std::string("boxcast: ") + e.what());
          ++failures;
        }
        board.finished();
      }
    });
  for (std::thread& t : pool) t.join();
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    out << (reports.size() == 1 && !many ? reports[0] : reports).dump(2) << "\n";
    if (!out) throw InputError(o.report, "cannot write the report");
  }
  return failures > 0 ? 2 : 0;
}

}  // namespace

Runner addBakeCommand(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* cmd = app.add_subcommand("bake", "bake meshes (OBJ, PLY, OFF, STL) into impostor packs");
  cmd->add_option("meshes", o->meshes, "mesh files");
  cmd->add_option("-o,--out", o->out, "pack folder (several meshes: a folder of packs)")->required();
  cmd->add_option("--layers", o->layers, "planar depth layers per texel (2..8; the cube map has 4)");
  cmd->add_option("--resolution", o->resolution, "planar texels along each side (per frame)");
  cmd->add_option("--cube-resolution", o->cube_resolution, "cube-map texels along each face side (per frame)");
  cmd->add_option("--axis", o->axis, "bake axis: auto, x, y or z");
  cmd->add_option("--representation", o->representation, "planar, cube or both");
  cmd->add_option("--frames", o->frames, "mesh sequence as a printf pattern, e.g. fish_%03d.obj");
  cmd->add_option("--deform", o->deform, "built-in deformation: swim, flap or wobble");
  cmd->add_option("--frame-count", o->frame_count, "frames of --deform");
  cmd->add_option("--fps", o->fps, "animation frames per second (whole number)");
  cmd->add_option("--report", o->report, "write the bake report as JSON");
  cmd->add_flag("--force", o->force, "bake even when the pack is up to date");
  cmd->add_option("--jobs", o->jobs, "meshes baked at once (default: cores)");
  return [o] { return runBake(*o); };
}

}  // namespace boxcast::cli
