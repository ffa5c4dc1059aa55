// boxcast bake MESH... -o PACK: one source into one pack folder; several meshes into PACK/<stem>/
// each, baked by a pool of workers (meshes in parallel; each bake splits the remaining cores), and
// listed in PACK/index.json. A folder (`bake LIB/`) is a library: every file under it that
// baker/asset_formats.h names, into PACK/<its path below LIB, without the extension>/; with
// `--shard K/N` only every Nth of them (a cluster's array job, docs/cluster/), listed in
// PACK/index.shard-K-of-N.json for `boxcast index merge` to join.
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "baker/asset_formats.h"
#include "baker/bake_pack.h"
#include "baker/bake_report.h"
#include "baker/mesh_loader.h"
#include "cli_common.h"
#include "core/input_error.h"
#include "core/pack_index.h"

namespace boxcast::cli {
namespace {

struct BakeOptions {
  std::vector<std::string> meshes;
  std::string out;
  int layers = 4;
  int resolution = 256;
  int cube_resolution = 128;
  int cube_layers = 4;
  std::string axis = "auto";
  std::string representation = "both";
  std::string sequence;  // --sequence: the printf pattern of a mesh sequence
  std::string deform;
  int frame_count = 16;
  int fps = 24;
  std::string clips, once;
  bool still = false;
  std::string report;
  std::string shard;  // "K/N" (shard_given): of a library, the share to bake
  bool shard_given = false;
  bool force = false;
  bool strict = false;
  int jobs = 0;
  bool sized_by_user = false;  // --layers, --cube-layers or --cube-resolution given: no growing to fit the mesh
  bool resolution_by_user = false;  // --resolution given: the planar layers may grow, its resolution not
  bool frame_count_given = false, fps_given = false;
};

int axisFromName(const std::string& name) {
  if (name == "auto") return -1;
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  throw InputError("--axis", "expected auto, x, y or z, got '" + name + "'");
}

// "a,b,c" as clip names: none empty, none twice. InputError naming `flag` otherwise.
std::vector<std::string> clipNames(const char* flag, const std::string& text) {
  std::vector<std::string> names;
  for (size_t start = 0; !text.empty() && start <= text.size();) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, comma - start);
    if (name.empty()) throw InputError(flag, "an empty clip name in '" + text + "'");
    if (std::find(names.begin(), names.end(), name) != names.end()) throw InputError(flag, "'" + name + "' named twice");
    names.push_back(name);
    start = comma + 1;
  }
  return names;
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
  s.cube_layers = o.cube_layers;
  if (o.layers < 2 || o.layers > 8 || o.layers % 2 != 0)
    throw InputError("--layers", "expected 2, 4, 6 or 8, got " + std::to_string(o.layers));
  if (o.resolution < 8 || o.resolution > 4096)
    throw InputError("--resolution", "expected 8..4096, got " + std::to_string(o.resolution));
  if (o.cube_resolution < 8 || o.cube_resolution > 4096)
    throw InputError("--cube-resolution", "expected 8..4096, got " + std::to_string(o.cube_resolution));
  // An animation comes from a sequence or from a deformation, never both; its flags mean nothing
  // for a still mesh.
  if (!o.sequence.empty() && !o.deform.empty())
    throw InputError("--sequence", "not with --deform (an animation is a mesh sequence or a deformation)");
  if (o.frame_count_given && o.deform.empty())
    throw InputError("--frame-count", "only with --deform (a sequence has as many frames as files)");
  if ((!o.clips.empty() || o.still) && (!o.sequence.empty() || !o.deform.empty()))
    throw InputError(o.still ? "--still" : "--clips", "not with --sequence or --deform (those make their own animation)");
  if (!o.clips.empty() && o.still) throw InputError("--clips", "not with --still (which bakes no clip)");
  if (o.fps_given && o.deform.empty() && o.sequence.empty() && o.still)
    throw InputError("--fps", "only for an animation (--sequence, --deform, or an asset's clips)");
  if (!o.once.empty() && (o.still || !o.sequence.empty() || !o.deform.empty()))
    throw InputError("--once", "only for an asset's clips (not with --still, --frames or --deform)");
  s.clips = clipNames("--clips", o.clips);
  s.once_clips = clipNames("--once", o.once);
  s.bake_clips = !o.still;
  s.clip_rate_given = o.fps_given && o.deform.empty() && o.sequence.empty();
  if (!o.deform.empty()) {
    s.deform = deformationFromName(o.deform);
    s.frame_count = o.frame_count;
  }
  s.frames_per_second = o.fps;
  s.fit_to_mesh = !o.sized_by_user;
  s.grow_planar_resolution = !o.resolution_by_user;
  s.strict = o.strict;
  return s;
}

nlohmann::json reportJson(const std::string& source, const Pack& pack) {
  nlohmann::json reps = nlohmann::json::object();
  for (const RepresentationReport& r : pack.manifest.report)
    reps[r.representation] = {{"lost_surface_fraction", r.lost_surface_fraction},
                              {"max_depth_complexity", r.max_depth_complexity},
                              {"view_count", r.view_count},
                              {"silhouette_iou", r.silhouette_iou},
                              {"hole_fraction", r.hole_fraction},
                              {"median_depth_error", r.median_depth_error},
                              {"p99_depth_error", r.p99_depth_error},
                              {"color_error", r.color_error}};
  return {{"source", source}, {"representations", reps}};
}

// Progress: on a terminal one bar for the whole batch, redrawn in place every 100 ms by its own
// thread (overall fraction, then each mesh being baked with its own percentage); every other
// line (reports, warnings, errors) first clears the bar, so nothing is printed into it. Off a
// terminal (a log, a pipe) there is no bar, only those lines.
class ProgressBoard {
 public:
  explicit ProgressBoard(size_t total) : total_(total), tty_(::isatty(2) != 0) {
    if (tty_) drawer_ = std::thread([this] { drawLoop(); });
  }
  ~ProgressBoard() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (drawer_.joinable()) drawer_.join();
    if (tty_) std::fprintf(stderr, "\r\033[K");
  }
  void line(const std::string& text) {
    std::lock_guard lock(mutex_);
    std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", text.c_str());
    if (tty_) draw();
  }
  void started(const std::string& name, const BakeProgress* progress) {
    std::lock_guard lock(mutex_);
    active_.push_back({name, progress});
  }
  // A source is over: `text` (what became of it; empty after a failure, which said so) printed as
  // "[k/N] text" when the batch is counted (several sources), k counting the sources finished.
  void finished(const BakeProgress* progress, const std::string& text, bool counted) {
    std::lock_guard lock(mutex_);
    ++done_;
    std::erase_if(active_, [&](const Active& a) { return a.progress == progress; });
    if (text.empty()) {
      if (tty_) draw();
      return;
    }
    const std::string count = counted ? "[" + std::to_string(done_) + "/" + std::to_string(total_) + "] " : "";
    std::fprintf(stderr, "%s%s%s\n", tty_ ? "\r\033[K" : "", count.c_str(), text.c_str());
    if (tty_) draw();
  }

 private:
  struct Active {
    std::string name;
    const BakeProgress* progress;
  };
  static double fraction(const BakeProgress& p) {
    return std::min(1.0, static_cast<double>(p.rows_done) / std::max(1, p.rows_total.load()));
  }
  void drawLoop() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      draw();
      wake_.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
  // With mutex_ held.
  void draw() {
    double all = static_cast<double>(done_);
    std::string meshes;
    for (const Active& a : active_) {
      all += fraction(*a.progress);
      char part[64];
      std::snprintf(part, sizeof part, " %3.0f %%%s%s", 100.0 * fraction(*a.progress), *a.progress->phase.load() ? " " : "",
                    a.progress->phase.load());
      meshes += "  " + std::filesystem::path(a.name).filename().string() + part;
    }
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(all / static_cast<double>(total_) * kWidth);
    std::string text = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " +
                       std::to_string(done_) + "/" + std::to_string(total_) + meshes;
    if (text.size() > 160) text = text.substr(0, 157) + "...";  // one terminal line, never wrapped
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Active> active_;
  size_t total_, done_ = 0;
  bool tty_, stop_ = false;
  std::thread drawer_;
};

// The pack names of a batch: each source's stem ("frames" for a sequence). Two sources with one
// stem would bake into one folder, the second replacing the first: refused before anything bakes.
std::vector<std::string> batchNames(const std::vector<BakeSource>& sources) {
  std::vector<std::string> names;
  for (const BakeSource& source : sources) {
    const std::string name =
        std::filesystem::path(source.frames_pattern.empty() ? source.mesh : "frames").stem().string();
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == name)
        throw InputError(source.name(), "has the stem '" + name + "' of " + sources[k].name() +
                                            ": both would bake into the pack folder '" + name +
                                            "' (rename one, or bake them into two folders)");
    names.push_back(name);
  }
  return names;
}

// A library (`bake LIB/`): every file under `root` that assetFormatOf() names, in the byte order of
// their paths below it, each named by that path without its extension ("rocks/granite" for
// LIB/rocks/granite.obj), which is also its pack folder below PACK. Files and folders whose names
// start with '.' are passed over (version control, editors' and macOS's "._x.obj" leftovers); the
// files other tools need beside an asset (textures, .bin buffers, .mtl) are not assets.
struct LibraryAsset {
  std::filesystem::path file;
  std::string relative;  // below the library, '/'-separated: the sort key
  std::string name;
};

std::vector<LibraryAsset> listLibrary(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  std::vector<LibraryAsset> assets;
  std::error_code error;
  for (fs::recursive_directory_iterator it(root, error), end; !error && it != end; it.increment(error)) {
    const fs::path& path = it->path();
    std::error_code ignored;
    if (path.filename().string().starts_with(".")) {
      if (it->is_directory(ignored)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ignored) || assetFormatOf(path) == nullptr) continue;
    const fs::path relative = path.lexically_relative(root);
    assets.push_back({path, relative.generic_string(), (relative.parent_path() / relative.stem()).generic_string()});
  }
  if (error) throw InputError(root, "cannot read the folder: " + error.message());
  if (assets.empty())
    throw InputError(root, "no file boxcast reads in this folder or below it (it reads " + assetFormatList() + ")");
  std::sort(assets.begin(), assets.end(), [](const auto& a, const auto& b) { return a.relative < b.relative; });

  // Two files of one name would bake into one folder, and a pack folder holding another pack's
  // (LIB/rocks.obj beside LIB/rocks/) would lose it when rebaked (a pack is replaced whole):
  // both refused before anything bakes, in every shard alike.
  std::map<std::string, const LibraryAsset*> by_name;
  for (const LibraryAsset& a : assets) {
    const auto [it, added] = by_name.try_emplace(a.name, &a);
    if (!added)
      throw InputError(a.file, "has the name '" + a.name + "' of " + it->second->file.string() +
                                   ": both would bake into the pack folder '" + a.name + "' (rename one)");
  }
  for (const LibraryAsset& a : assets)
    for (size_t slash = a.name.find('/'); slash != std::string::npos; slash = a.name.find('/', slash + 1))
      if (const auto it = by_name.find(a.name.substr(0, slash)); it != by_name.end())
        throw InputError(a.file, "would bake into the pack folder '" + a.name + "', inside the pack folder '" +
                                     it->first + "' of " + it->second->file.string() + " (rename one)");
  return assets;
}

struct Shard {
  int k = 1, n = 1;  // shard k of n, k counting from 1
};

// "K/N": whole numbers with 1 <= K <= N.
Shard parseShard(const std::string& text) {
  Shard s;
  const size_t slash = text.find('/');
  const auto whole = [](const std::string& digits, int& value) {
    if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
    value = std::stoi(digits);
    return true;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.k) || !whole(text.substr(slash + 1), s.n) ||
      s.n < 1 || s.k < 1 || s.k > s.n)
    throw InputError("--shard", "expected K/N, shard K of N with 1 <= K <= N (K counts from 1), got '" + text + "'");
  return s;
}

// The file a shard's index is written to, beside its packs: the shards of one library may share
// PACK/ (a cluster's shared file system), and `boxcast index merge` joins them into index.json.
std::string shardIndexName(const Shard& s) {
  return "index.shard-" + std::to_string(s.k) + "-of-" + std::to_string(s.n) + ".json";
}

// The batch's index.json (core/pack_index.h): every pack of this batch that is baked or up to date,
// and the entries of an earlier index whose packs are still there and not part of this batch.
// A shard's index (`shard`) lists its own packs only.
void writeBatchIndex(const std::filesystem::path& out, const std::vector<std::string>& names,
                     const std::optional<Shard>& shard) {
  std::vector<PackIndexEntry> entries;
  for (const std::string& name : names) {
    try {
      entries.push_back(packIndexEntry(name, name, readPackManifest(out / name)));
    } catch (const InputError&) {
      // failed to bake: said above, and not indexed
    }
  }
  if (shard) {
    writePackIndexFile(out / shardIndexName(*shard), entries);
    return;
  }
  std::vector<PackIndexEntry> earlier;
  try {
    earlier = readPackIndex(out);
  } catch (const InputError&) {
    // none yet, or one this bake replaces
  }
  for (const PackIndexEntry& e : earlier) {
    std::error_code error;
    if (std::find(names.begin(), names.end(), e.name) == names.end() &&
        std::filesystem::is_regular_file(out / e.folder / "manifest.json", error))
      entries.push_back(e);
  }
  writePackIndex(out, entries);
}

// The CPUs this process may run on: a cluster's job gets a share of a node (Slurm's cpuset, a
// Kubernetes pod under the static CPU manager, taskset), which hardware_concurrency() does not see.
int usableCores() {
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int runBake(const BakeOptions& o) {
  const BakeSettings base = settingsFrom(o);
  std::vector<BakeSource> sources;
  std::vector<std::string> names;  // the pack folders below o.out of a batch
  std::optional<Shard> shard;
  std::error_code not_a_folder;
  const bool library = o.meshes.size() == 1 && std::filesystem::is_directory(o.meshes[0], not_a_folder);
  for (const std::string& mesh : o.meshes)
    if (std::error_code e; std::filesystem::is_directory(mesh, e) && (o.meshes.size() > 1 || !o.sequence.empty()))
      throw InputError(mesh, "a folder is baked alone (not with other meshes or --sequence)");
  if (o.shard_given && !library) throw InputError("--shard", "only with a folder (bake LIB/ --shard K/N)");
  if (library) {
    if (o.shard_given) shard = parseShard(o.shard);
    const std::vector<LibraryAsset> assets = listLibrary(o.meshes[0]);
    for (size_t i = 0; i < assets.size(); ++i)
      if (!shard || static_cast<int>(i % static_cast<size_t>(shard->n)) == shard->k - 1) {
        sources.push_back({assets[i].file, ""});
        names.push_back(assets[i].name);
      }
    std::string line = "bake: " + o.meshes[0] + ": " + std::to_string(assets.size()) + " asset" +
                       (assets.size() == 1 ? "" : "s");
    if (shard)
      line += ", shard " + std::to_string(shard->k) + "/" + std::to_string(shard->n) + " bakes " +
              std::to_string(sources.size()) + " of them";
    std::fprintf(stderr, "%s\n", line.c_str());
    if (sources.empty()) {  // more shards than assets: this one has nothing to do, and says so in its index
      writeBatchIndex(o.out, names, shard);
      return 0;
    }
  } else {
    if (!o.sequence.empty()) sources.push_back({"", o.sequence});
    for (const std::string& mesh : o.meshes) sources.push_back({mesh, ""});
    if (sources.empty()) throw InputError("bake", "no mesh given (MESH..., LIB/ or --sequence PATTERN)");
    if (sources.size() > 1) names = batchNames(sources);
  }
  const bool many = library || sources.size() > 1;

  // Meshes in parallel, each bake with its share of the cores, so the pool never runs more
  // threads than cores (plus the board's thread that only redraws the bar).
  const int cores = usableCores();
  const int workers = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, static_cast<int>(sources.size()));
  BakeSettings settings = base;
  settings.threads = std::max(1, cores / workers);

  ProgressBoard board(sources.size());
  setMeshWarningHandler([&board](const std::string& text) { board.line(text); });
  const bool stdout_tty = ::isatty(1) != 0;
  std::atomic<size_t> next{0};
  std::atomic<int> status{0};  // the worst failure so far (worseExitStatus)
  std::mutex report_mutex;
  nlohmann::json reports = nlohmann::json::array();
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (size_t k = next++; k < sources.size(); k = next++) {
        const BakeSource& source = sources[k];
        std::filesystem::path pack_dir = o.out;
        if (many) pack_dir /= names[k];
        BakeProgress progress;
        std::string outcome;  // the line (and report) once it is over; empty after a failure
        try {
          if (!o.force && packUpToDate(source, pack_dir, settings)) {
            outcome = source.name() + " -> " + pack_dir.string() + ": up to date";
          } else {
            const auto start = std::chrono::steady_clock::now();
            board.started(source.name(), &progress);
            const Pack pack = bakePackFromSource(source, pack_dir, settings, &progress);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            char head[512];
            std::snprintf(head, sizeof head, "baked %s -> %s (%.2f s", source.name().c_str(),
                          pack_dir.string().c_str(), seconds);
            std::string timing = head;
            for (size_t p = 0; p < progress.phase_seconds.size(); ++p) {
              std::snprintf(head, sizeof head, "%s %s %.2f", p == 0 ? ":" : ",", progress.phase_seconds[p].first,
                            progress.phase_seconds[p].second);
              timing += head;
            }
            timing += ")";
            std::string report = "  surface " + surfaceDescription(pack.manifest.boundary_edges) + "\n" +
                                 formatReport(pack.manifest.report);
            if (!report.empty() && report.back() == '\n') report.pop_back();
            outcome = timing + "\n" + report;
            for (const RepresentationReport& r : pack.manifest.report) {
              // Per frame: an animation's tile, else the whole image.
              const bool cube = r.representation == "cube";
              const std::optional<Animation>& a = pack.manifest.animation;
              const int resolution = a ? (cube ? a->cube_tiles : a->planar_tiles).tile_resolution
                                       : (cube ? pack.cube->resolution : pack.planar.resolution);
              const int layers = cube ? pack.cube->layer_count : (a ? pack.planar_atlas : pack.planar).layer_count;
              const std::string warning =
                  shortfallWarning(pack_dir.string(), r, layers, resolution, pack.manifest.boundary_edges);
              if (!warning.empty()) outcome += "\nboxcast: " + warning;
            }
            // For scripts: one line per pack on stdout (on a terminal the report above says it).
            if (!stdout_tty) std::printf("baked %s -> %s\n", source.name().c_str(), pack_dir.string().c_str());
            std::lock_guard lock(report_mutex);
            reports.push_back(reportJson(source.name(), pack));
          }
        } catch (const std::exception& e) {
          board.line(errorLine(e));
          const int failed = exitStatusOf(e);
          for (int seen = status.load(); !status.compare_exchange_weak(seen, worseExitStatus(seen, failed));) {
          }
        }
        board.finished(&progress, outcome, many);
      }
    });
  for (std::thread& t : pool) t.join();
  setMeshWarningHandler(nullptr);
  if (many) writeBatchIndex(o.out, names, shard);
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    out << (reports.size() == 1 && !many ? reports[0] : reports).dump(2) << "\n";
    if (!out) throw InputError(o.report, "cannot write the report");
  }
  return status.load();
}

}  // namespace

Runner addBakeCommand(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* cmd = app.add_subcommand("bake", "bake meshes into impostor packs; formats: " + assetFormatList());
  cmd->add_option("meshes", o->meshes,
                  "mesh files, or one folder (a library: every file below it in a format boxcast reads, "
                  "into PACK/<its path below the folder, without the extension>/)");
  cmd->add_option("-o,--out", o->out, "pack folder (several meshes or a folder: a folder of packs)")->required();
  CLI::Option* layers =
      cmd->add_option("--layers", o->layers,
                      "planar depth layers per texel (2..8). Default: 4, or 8 where the bake report shows 4 "
                      "fall short");
  CLI::Option* cube_layers = cmd->add_option(
      "--cube-layers", o->cube_layers,
      "cube-map depth layers per texel (4 or 8). Default: 4, or 8 where the bake report shows 4 fall short");
  CLI::Option* resolution = cmd->add_option(
      "--resolution", o->resolution,
      "planar texels along each side (per frame). Default: 256, or 512 where the bake report shows 256 falls short");
  CLI::Option* cube_resolution = cmd->add_option(
      "--cube-resolution", o->cube_resolution,
      "cube-map texels along each face side (per frame). Default: 128, or 256 then 384 where the bake report "
      "shows the smaller falls short");
  cmd->add_option("--axis", o->axis, "bake axis: auto, x, y or z");
  cmd->add_option("--representation", o->representation, "planar, cube or both");
  cmd->add_option("--sequence", o->sequence, "an animation from a mesh sequence: its files' printf pattern, e.g. fish_%03d.obj");
  cmd->add_option("--deform", o->deform, "built-in deformation: swim, flap, wobble, dart or rest");
  CLI::Option* frame_count = cmd->add_option("--frame-count", o->frame_count, "frames of --deform");
  CLI::Option* fps = cmd->add_option("--fps", o->fps,
                                     "animation frames per second (whole number; a rig's clips get about this many, "
                                     "exactly as many as make each loop whole)");
  cmd->add_option("--clips", o->clips, "a rigged or keyframed asset's clips to bake, e.g. run,stand (default: every clip)");
  cmd->add_option("--once", o->once, "of the clips baked, those that play once and hold their last frame, e.g. death "
                                    "(the others loop)");
  cmd->add_flag("--still", o->still, "bake a rigged asset's rest pose alone, none of its clips");
  cmd->add_option("--report", o->report, "write the bake report as JSON");
  cmd->add_flag("--force", o->force, "bake even when the pack is up to date");
  cmd->add_flag("--strict", o->strict, "a texture the OBJ's materials name but that is missing is an error (else a warning)");
  cmd->add_option("--jobs", o->jobs, "meshes baked at once (default: cores)");
  CLI::Option* shard = cmd->add_option("--shard", o->shard,
                  "K/N: of a folder's files (sorted by path), bake those whose place i (from 0) has i % N == K-1, "
                  "K counting from 1, and list them in PACK/index.shard-K-of-N.json (join the shards with "
                  "`boxcast index merge`)");
  return [o, layers, cube_layers, resolution, cube_resolution, frame_count, fps, shard] {
    o->shard_given = shard->count() > 0;
    o->sized_by_user = layers->count() > 0 || cube_layers->count() > 0 || cube_resolution->count() > 0;
    o->resolution_by_user = resolution->count() > 0;
    o->frame_count_given = frame_count->count() > 0;
    o->fps_given = fps->count() > 0;
    return runBake(*o);
  };
}

}  // namespace boxcast::cli
