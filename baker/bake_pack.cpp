// Source -> frames -> bakes -> (atlas) -> report -> pack folder, with the manifest that lets the
// runtime and later bakes tell which source and settings a pack came from.
#include "baker/bake_pack.h"

#include <exception>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <span>

#include "baker/animation_atlas.h"
#include "baker/asset_formats.h"
#include "baker/bake_report.h"
#include "baker/cube_bake.h"
#include "baker/format_checks.h"
#include "baker/layer_grid_bake.h"
#include "baker/mesh_loader.h"
#include "baker/mesh_sequence.h"
#include "baker/obj_materials.h"
#include "baker/rig_frames.h"
#include "baker/rig_import.h"
#include "core/input_error.h"
#include "core/thread_pool.h"

namespace boxcast {
namespace {

std::string axisName(int axis) { return std::string(1, "xyz"[axis]); }

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The box of every frame: one box bounds all frames, so every tile shares one box-to-texture mapping.
Box framesBox(const std::vector<TriangleMesh>& frames, int resolution) {
  Box bounds = frames[0].bounds();
  for (const TriangleMesh& f : frames) {
    const Box b = f.bounds();
    bounds.min = glm::min(bounds.min, b.min);
    bounds.max = glm::max(bounds.max, b.max);
  }
  return paddedBounds(bounds, resolution);
}

// What bakeFrames fills: each frame's tiles, and each representation's report.
struct FrameBakes {
  std::vector<PlanarLayers> planar_tiles;
  std::vector<CubeLayers> cube_tiles;
  RepresentationReport planar_report{"planar"}, cube_report{"cube"};
};

// One frame's bakes, with the representations' settings (the axis and centre frame 0 chose).
struct FrameBake {
  std::optional<PlanarBakeResult> planar;
  std::optional<CubeBakeResult> cube;
};

FrameBake bakeFrame(const BakeMesh& mesh, const BakeSettings& settings, const PlanarBakeSettings& planar,
                    const CubeBakeSettings& cube, const Box& box) {
  FrameBake out;
  if (settings.bake_planar) out.planar = bakePlanarInBox(mesh, planar, box);
  if (settings.bake_cube) out.cube = bakeCube(mesh, cube, box);
  return out;
}

// Frames 1.. on the pool, each worker baking whole frames in turn with `threads` rows at a time
// (frames bake independently once frame 0 chose the axis and the centre); the first error kept.
std::vector<FrameBake> bakeLaterFrames(const std::vector<TriangleMesh>& frames, const BakeSettings& settings,
                                       PlanarBakeSettings planar, CubeBakeSettings cube, const Box& box) {
  std::vector<FrameBake> bakes(frames.size());
  const unsigned later = unsigned(frames.size() - 1), cores = unsigned(bakeThreads(settings.threads));
  const unsigned workers = std::max(1u, std::min(cores, later));
  // Fewer frames than cores: each frame's rows share the rest (the bake is the same on any count).
  planar.threads = cube.threads = int(std::max(1u, cores / workers));
  planar.ray_cache = cube.ray_cache = nullptr;
  std::atomic<unsigned> next{1};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto body = [&](unsigned) {
    for (unsigned f = next++; f < frames.size(); f = next++) {
      try {
        bakes[f] = bakeFrame(BakeMesh(frames[f]), settings, planar, cube, box);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  ThreadPool pool;
  pool.forEachWorker(workers, body);
  if (failure) std::rethrow_exception(failure);
  return bakes;
}

// Every frame's bakes into `out`, frame 0's with `first` (kept for the report and the growth), which
// chooses the planar axis and the cube map's centre for the others. The reports' loss figures are
// summed in frame order, so the pack is the same whatever order the frames baked in.
void bakeEveryFrame(const std::vector<TriangleMesh>& frames, const BakeMesh& first, const BakeSettings& settings,
                    PlanarBakeSettings& planar, CubeBakeSettings& cube, const Box& box, FrameBakes& out) {
  if (settings.bake_cube && !cube.centre) cube.centre = chooseCubeCentre(first, box, cube.layers, settings.threads);
  std::vector<FrameBake> bakes(1);
  bakes[0] = bakeFrame(first, settings, planar, cube, box);
  if (settings.bake_planar) planar.axis = bakes[0].planar->layers.axis;  // auto chooses on frame 0; the others follow
  if (frames.size() > 1) {
    std::vector<FrameBake> later = bakeLaterFrames(frames, settings, planar, cube, box);
    for (size_t f = 1; f < frames.size(); ++f) bakes.push_back(std::move(later[f]));
  }
  const double n = static_cast<double>(frames.size());
  for (FrameBake& b : bakes) {
    if (b.planar) {
      out.planar_report.lost_surface_fraction += b.planar->lost_surface_fraction / n;
      out.planar_report.max_depth_complexity = std::max(out.planar_report.max_depth_complexity, b.planar->max_depth_complexity);
      out.planar_tiles.push_back(std::move(b.planar->layers));
    }
    if (b.cube) {
      out.cube_report.lost_surface_fraction += b.cube->lost_surface_fraction / n;
      out.cube_report.max_depth_complexity = std::max(out.cube_report.max_depth_complexity, b.cube->max_depth_complexity);
      out.cube_tiles.push_back(std::move(b.cube->cube));
    }
  }
}

void fillReport(RepresentationReport& rep, const ReprojectionCheck& c) {
  rep.view_count = c.view_count;
  rep.silhouette_iou = c.silhouette_iou;
  rep.hole_fraction = c.hole_fraction;
  rep.median_depth_error = c.median_depth_error;
  rep.p99_depth_error = c.p99_depth_error;
  rep.color_error = c.color_error;
}

// One representation's growth (BakeSettings::fit_to_mesh), the steps the planar and cube maps
// share: a larger bake of frame 0 replaces the current one only if its report is better, so a pack
// that meets the bar, or that more would not help, keeps its size.
struct Growth {
  std::string key;               // the manifest's "grown_<key>layers=" and "grown_<key>resolution="
  int rows_per_texel_row;        // progress rows a bake adds per texel row: 1 planar, 6 faces cube
  RepresentationReport& report;  // the current bake's
  int layers, resolution;        // the current bake's
  // Bakes frame 0 with these layers and resolution as the candidate, checks it and returns its report.
  std::function<RepresentationReport(int layers, int resolution)> candidate;
  std::function<void()> keep;  // the candidate replaces the current bake
};

// The larger bake measures better: more IoU or fewer holes, by more than the noise.
bool measuresBetter(const RepresentationReport& larger, const RepresentationReport& current) {
  return larger.silhouette_iou > current.silhouette_iou + 1e-3 || larger.hole_fraction < current.hole_fraction - 1e-3;
}

// The candidate at (layers, resolution), kept (with its report) where `take` says so.
bool tryCandidate(Growth& g, int layers, int resolution, bool better_only, BakeProgress* progress) {
  if (progress) progress->rows_total += g.rows_per_texel_row * resolution;
  const RepresentationReport r = g.candidate(layers, resolution);
  if (better_only ? !measuresBetter(r, g.report) : !meetsAccuracyBar(r)) return false;
  g.report = r;
  g.keep();
  g.layers = layers;
  g.resolution = resolution;
  return true;
}

// More layers where the bar is unmet and layers lost surface.
std::string growLayers(Growth& g, int max_layers, BakeProgress* progress) {
  if (meetsAccuracyBar(g.report) || g.report.lost_surface_fraction <= 0.0 || g.layers >= max_layers) return "";
  if (!tryCandidate(g, max_layers, g.resolution, true, progress)) return "";
  return " grown_" + g.key + "layers=" + std::to_string(max_layers);
}

// Each larger resolution in turn while the bar is unmet and the larger bake measures better.
std::string growResolution(Growth& g, std::span<const int> resolutions, BakeProgress* progress) {
  std::string grown;
  for (const int resolution : resolutions) {
    if (meetsAccuracyBar(g.report)) break;
    if (resolution <= g.resolution) continue;
    if (!tryCandidate(g, g.layers, resolution, true, progress)) break;
    grown += " grown_" + g.key + "resolution=" + std::to_string(resolution);
  }
  return grown;
}

// The planar map's growth: more layers (the axis chosen again: with more layers another may lose
// less), then more texels on the axis kept. Returns the manifest's grown_ keys.
std::string growPlanar(const BakeMesh& first, const BakeSettings& settings, const ReportViews& views, const Box& box,
                       PlanarBakeSettings& planar, FrameBakes& bakes, BakeProgress* progress) {
  PlanarLayers& tile = bakes.planar_tiles[0];
  std::optional<PlanarLayers> candidate;
  Growth g{"", 1, bakes.planar_report, tile.layer_count, planar.resolution, {}, {}};
  g.candidate = [&](int layers, int resolution) {
    PlanarBakeSettings more = planar;
    more.layers = layers;
    more.resolution = resolution;
    more.axis = layers != tile.layer_count ? settings.planar.axis : tile.axis;
    PlanarBakeResult r = bakePlanarInBox(first, more, box);
    RepresentationReport report{"planar", r.lost_surface_fraction, r.max_depth_complexity};
    fillReport(report, checkPlanar(views, r.layers));
    candidate = std::move(r.layers);
    return report;
  };
  g.keep = [&] {
    tile = std::move(*candidate);
    planar.axis = tile.axis;
  };
  std::string grown = growLayers(g, kMaxPlanarLayers, progress);
  if (settings.grow_planar_resolution) grown += growResolution(g, kGrownPlanarResolutions, progress);
  planar.resolution = g.resolution;
  return grown;
}

// The cube map's growth, on the same centre (one chosen for 4 layers loses least with 8 too): more
// layers, more texels, and where it grew in both and meets the bar, the layers asked for again (the
// finer texels may have been what the mesh needed, and then they do in half the memory).
std::string growCube(const BakeMesh& first, const BakeSettings& settings, const ReportViews& views, const Box& box,
                     CubeBakeSettings& cube, FrameBakes& bakes, BakeProgress* progress) {
  std::optional<CubeLayers> candidate;
  Growth g{"cube_", kCubeFaces, bakes.cube_report, cube.layers, cube.resolution, {}, {}};
  g.candidate = [&](int layers, int resolution) {
    CubeBakeSettings more = cube;
    more.layers = layers;
    more.resolution = resolution;
    CubeBakeResult r = bakeCube(first, more, box);
    RepresentationReport report{"cube", r.lost_surface_fraction, r.max_depth_complexity};
    fillReport(report, checkCube(views, r.cube));
    candidate = std::move(r.cube);
    return report;
  };
  g.keep = [&] { bakes.cube_tiles[0] = std::move(*candidate); };
  std::string grown = growLayers(g, kMaxCubeLayers, progress);
  grown += growResolution(g, kGrownCubeResolutions, progress);
  if (g.layers > settings.cube_layers && g.resolution > settings.cube_resolution && meetsAccuracyBar(g.report) &&
      tryCandidate(g, settings.cube_layers, g.resolution, false, progress))
    grown = " grown_cube_resolution=" + std::to_string(g.resolution);
  cube.layers = g.layers;
  cube.resolution = g.resolution;
  return grown;
}

// The pack's images: a still's tiles, or an animation's atlases of every frame's.
void placeTiles(FrameBakes& bakes, const BakeSettings& settings, const std::optional<Animation>& animation,
                int frame_count, Pack& pack) {
  if (!animation) {
    if (settings.bake_planar) pack.planar = std::move(bakes.planar_tiles[0]);
    if (settings.bake_cube) pack.cube = std::move(bakes.cube_tiles[0]);
    return;
  }
  Animation a = *animation;
  a.frame_count = frame_count;
  if (settings.bake_planar) {
    a.planar_tiles = tileGridFor(a.frame_count, settings.planar.resolution);
    std::vector<const PlanarLayers*> tiles;
    for (const PlanarLayers& t : bakes.planar_tiles) tiles.push_back(&t);
    pack.planar_atlas = packAtlas(tiles, a.planar_tiles);
  }
  if (settings.bake_cube) {
    a.cube_tiles = tileGridFor(a.frame_count, settings.cube_resolution);
    CubeLayers atlas = bakes.cube_tiles[0];
    for (int f = 0; f < kCubeFaces; ++f) {
      std::vector<const PlanarLayers*> tiles;
      for (const CubeLayers& t : bakes.cube_tiles) tiles.push_back(&t.faces[f]);
      atlas.faces[f] = packAtlas(tiles, a.cube_tiles);
    }
    atlas.resolution = atlas.faces[0].resolution;
    pack.cube = std::move(atlas);
  }
  pack.manifest.animation = a;
}

// `animation`: the clip table of an animated pack (its frame count that of `frames`), or none for
// a still one.
Pack bakeFrames(const std::vector<TriangleMesh>& frames, const std::string& source_name,
                const std::string& source_hash, const std::filesystem::path& pack_dir, const BakeSettings& settings,
                const std::optional<Animation>& animation, BakeProgress* progress) {
  const Box box = framesBox(frames, settings.planar.resolution);
  std::atomic<int>* rows = progress ? &progress->rows_done : nullptr;
  if (progress)
    progress->rows_total = static_cast<int>(frames.size()) *
                           ((settings.bake_planar ? settings.planar.resolution : 0) +
                            (settings.bake_cube ? kCubeFaces * settings.cube_resolution : 0));
  const bool fit = settings.fit_to_mesh && settings.report && !animation;
  // Frame 0's rays, kept so that a re-bake casting the same ones (more layers) casts none.
  BakeRayCache planar_rays, cube_rays;
  PlanarBakeSettings planar = settings.planar;
  planar.threads = settings.threads;
  planar.rows_done = rows;
  planar.ray_cache = fit ? &planar_rays : nullptr;
  CubeBakeSettings cube;
  cube.resolution = settings.cube_resolution;
  cube.layers = settings.cube_layers;
  cube.threads = settings.threads;
  cube.rows_done = rows;
  cube.ray_cache = fit ? &cube_rays : nullptr;
  const BakeMesh first(frames[0]);  // its rays and shading, kept for the report and any re-bake
  FrameBakes bakes;
  bakeEveryFrame(frames, first, settings, planar, cube, box, bakes);

  // The reprojection check runs on frame 0 (for an animation, its tile before atlasing), the mesh's
  // side of every check cast once.
  if (settings.report) enterPhase(progress, "checking");
  const ReportViews views = settings.report ? reportViews(first.rays, first.mesh, box) : ReportViews{};
  if (settings.bake_planar && settings.report) fillReport(bakes.planar_report, checkPlanar(views, bakes.planar_tiles[0]));
  if (settings.bake_cube && settings.report) fillReport(bakes.cube_report, checkCube(views, bakes.cube_tiles[0]));
  std::string grown;
  if (fit && settings.bake_planar) grown += growPlanar(first, settings, views, box, planar, bakes, progress);
  if (fit && settings.bake_cube) grown += growCube(first, settings, views, box, cube, bakes, progress);

  Pack pack;
  PackManifest& m = pack.manifest;
  if (settings.bake_planar) m.report.push_back(bakes.planar_report);
  if (settings.bake_cube) m.report.push_back(bakes.cube_report);
  m.boundary_edges = first.shading.boundary_edges;
  m.source_mesh = source_name;
  m.source_hash = source_hash;
  // The hash covers the settings as requested, so "were these settings baked already?" can be
  // answered without baking; the text also records the axis that auto chose.
  const std::string canonical = settings.canonical();
  m.settings_hash = fnv1a64Hex(canonical.data(), canonical.size());
  m.settings = canonical + (settings.bake_planar ? " chosen_axis=" + axisName(planar.axis) : "") + grown;
  m.box = box;
  m.lost_surface_fraction = m.report.at(0).lost_surface_fraction;
  m.max_depth_complexity = m.report.at(0).max_depth_complexity;
  placeTiles(bakes, settings, animation, static_cast<int>(frames.size()), pack);
  enterPhase(progress, "writing");
  writePack(pack_dir, pack);
  enterPhase(progress, nullptr);
  // The pack as written (half-float depths, 8-bit normals and albedo, the mips), not the bake's
  // full-precision arrays: a pack renders the same the run it is baked as every run that reads it.
  return readPack(pack_dir);
}

void checkSettings(const BakeSettings& s) {
  if (!s.bake_planar && !s.bake_cube) throw InputError("--representation", "nothing to bake");
  if (s.cube_layers != 4 && s.cube_layers != 8)
    throw InputError("--cube-layers", "expected 4 or 8 (the layers a cube map is drawn with), got " +
                                          std::to_string(s.cube_layers));
  if (s.frame_count < 1 || s.frame_count > 4096) throw InputError("--frame-count", "expected 1..4096");
  if (s.frames_per_second < 1 || s.frames_per_second > 1000) throw InputError("--fps", "expected 1..1000");
}

// A mesh file's bytes, then those of the files it names (meshDependencies: material libraries,
// buffers, textures), each preceded by its name, so that editing, adding or renaming a texture
// changes the hash.
void appendSourceBytes(const std::filesystem::path& mesh, const std::vector<std::filesystem::path>& dependencies,
                       std::string& all) {
  all += fileBytes(mesh);
  for (const std::filesystem::path& dependency : dependencies) {
    all += '\0' + dependency.filename().string() + '\0';
    std::error_code error;
    if (std::filesystem::is_regular_file(dependency, error)) all += fileBytes(dependency);
  }
}

// Every mesh file of a source with the files it names (meshDependencies, which has assimp read an
// asset: asked once per file).
std::vector<std::pair<std::filesystem::path, std::vector<std::filesystem::path>>> sourceFiles(
    const BakeSource& source) {
  std::vector<std::filesystem::path> meshes;
  if (source.frames_pattern.empty()) meshes.push_back(source.mesh);
  else meshes = sequenceFrames(source.frames_pattern);
  std::vector<std::pair<std::filesystem::path, std::vector<std::filesystem::path>>> files;
  for (const std::filesystem::path& mesh : meshes) files.emplace_back(mesh, meshDependencies(mesh));
  return files;
}

std::string hashSourceFiles(
    const std::vector<std::pair<std::filesystem::path, std::vector<std::filesystem::path>>>& files) {
  std::string all;
  for (const auto& [mesh, dependencies] : files) appendSourceBytes(mesh, dependencies, all);
  return fnv1a64Hex(all.data(), all.size());
}

}  // namespace

std::string meshHash(const TriangleMesh& mesh) {
  std::string bytes(reinterpret_cast<const char*>(mesh.positions.data()), mesh.positions.size() * sizeof(glm::vec3));
  bytes.append(reinterpret_cast<const char*>(mesh.triangles.data()), mesh.triangles.size() * sizeof(glm::uvec3));
  return fnv1a64Hex(bytes.data(), bytes.size());
}

std::string BakeSettings::canonical() const {
  std::string text = bake_planar ? planar.canonical() : "";
  if (bake_cube) {
    CubeBakeSettings cube;
    cube.resolution = cube_resolution;
    cube.layers = cube_layers;
    text += (text.empty() ? "" : " + ") + cube.canonical();
  }
  if (deform) text += " deform=" + std::string(deformationName(*deform)) + " frames=" + std::to_string(frame_count);
  for (const DeformClip& c : deform_clips)
    text += " clip=" + c.name + ":" + deformationName(c.deformation) + ":" + std::to_string(c.frame_count);
  if (!bake_clips) text += " still";
  if (!clips.empty()) {
    text += " clips=";
    for (size_t c = 0; c < clips.size(); ++c) text += (c ? "," : "") + clips[c];
  }
  if (!once_clips.empty()) {
    text += " once=";
    for (size_t c = 0; c < once_clips.size(); ++c) text += (c ? "," : "") + once_clips[c];
  }
  // The rate shapes every animated bake, a rig's clips included, so any but the default is named.
  if (deform || frame_count > 1 || frames_per_second != 24 || clip_rate_given)
    text += " fps=" + std::to_string(frames_per_second);
  if (fit_to_mesh) text += grow_planar_resolution ? " fit" : " fit=layers";
  return text;
}

std::string sourceHash(const BakeSource& source) { return hashSourceFiles(sourceFiles(source)); }

bool packUpToDate(const BakeSource& source, const std::filesystem::path& pack_dir, const BakeSettings& settings) {
  try {
    // The pack and its settings first: the source's files are read (an asset by assimp) only for
    // a pack that could be up to date.
    const Pack pack = readPack(pack_dir);
    const std::string canonical = settings.canonical();
    if (pack.manifest.settings_hash != fnv1a64Hex(canonical.data(), canonical.size())) return false;
    const auto files = sourceFiles(source);
    // A pack baked without a missing texture is not what --strict asks for: bake, and fail.
    if (settings.strict)
      for (const auto& [mesh, dependencies] : files)
        for (const std::filesystem::path& dependency : dependencies) {
          std::error_code error;
          if (!std::filesystem::is_regular_file(dependency, error)) return false;
        }
    return pack.manifest.source_hash == hashSourceFiles(files);
  } catch (const InputError&) {
    return false;  // missing, damaged or older: bake it
  }
}

namespace {

// Whether the file's format can hold skins, node animation or vertex keys (those assimp reads).
bool assetCarriesRigs(const std::filesystem::path& mesh) {
  const AssetFormat* format = assetFormatOf(mesh);
  return format && format->reader == AssetReader::assimp;
}

// One looping clip over every frame (a deformation's or a sequence's), named after it.
Animation singleClip(const std::string& source, const std::string& name, int frame_count, int fps) {
  Animation a;
  a.source = source;
  a.frame_count = frame_count;
  ClipEntry clip;
  clip.name = name;
  clip.frame_count = frame_count;
  clip.frames_per_second = fps;
  a.clips.push_back(clip);
  return a;
}

// The most frames an atlas of `settings`' tiles holds inside kMaxImageSide (the smaller of the
// planar and cube tiles' limits, and the manifest's 4096) and inside kMaxPackBytes decoded (what
// readPack will take: depth RGBA per 4 layers, normal and albedo RGB and a cap flag per layer, as
// floats, the mips a third more), so that a bake never writes a pack it could not read back.
int maxAtlasFrames(const BakeSettings& settings) {
  int most = 4096;
  double frame_bytes = 0.0;
  auto limit = [&](int tile, int layers, int faces) {
    const int pitch = tile + 2 * kAtlasGutter, columns = kMaxImageSide / pitch;
    most = std::min(most, columns * columns);
    const double per_texel = 4.0 * (4 * ((layers + 3) / 4) + 7 * layers);
    frame_bytes += 4.0 / 3.0 * double(pitch) * pitch * faces * per_texel;
  };
  if (settings.bake_planar) limit(settings.planar.resolution, settings.planar.layers, 1);
  if (settings.bake_cube) limit(settings.cube_resolution, settings.cube_layers, kCubeFaces);
  return std::max(1, std::min(most, int(double(kMaxPackBytes) / std::max(frame_bytes, 1.0))));
}

}  // namespace

Pack bakePackFromSource(const BakeSource& source, const std::filesystem::path& pack_dir, const BakeSettings& settings,
                        BakeProgress* progress) {
  checkSettings(settings);
  enterPhase(progress, "loading");
  std::vector<TriangleMesh> frames;
  std::optional<Animation> animation;
  std::string source_name;
  std::shared_ptr<AssetScene> reading;
  if (!source.frames_pattern.empty()) {
    for (const std::filesystem::path& path : sequenceFrames(source.frames_pattern)) frames.push_back(loadMesh(path, settings.strict));
    animation = singleClip("sequence " + source.frames_pattern, "sequence", int(frames.size()), settings.frames_per_second);
    source_name = std::filesystem::absolute(formatFramePath(source.frames_pattern, 0)).lexically_normal().string();
  } else {
    // An asset's one reading by assimp (asset_import.h): the static mesh, the rig and the source
    // hash all come from it.
    frames.push_back(loadMesh(source.mesh, settings.strict, reading));  // validates first: a bad mesh writes nothing
    // Absolute, so `render --mode mesh` finds the source from any working folder.
    source_name = std::filesystem::absolute(source.mesh).lexically_normal().string();
  }
  if (settings.deform) {
    const TriangleMesh rest = frames[0];
    frames.clear();
    for (int f = 0; f < settings.frame_count; ++f) frames.push_back(deformFrame(rest, *settings.deform, f, settings.frame_count));
    animation = singleClip(std::string("deform ") + deformationName(*settings.deform), deformationName(*settings.deform),
                           settings.frame_count, settings.frames_per_second);
  } else if (source.frames_pattern.empty() && settings.bake_clips && assetCarriesRigs(source.mesh)) {
    const Rig rig = reading ? importRig(*reading) : importRig(source.mesh, settings.strict);
    if (!rig.clips.empty()) {
      RigFrames posed = poseClipFrames(rig, source.mesh, settings.clips, settings.once_clips,
                                       settings.clip_rate_given ? settings.frames_per_second : 0.0,
                                       maxAtlasFrames(settings), unsigned(std::max(settings.threads, 0)));
      frames = std::move(posed.meshes);
      animation = std::move(posed.animation);
    }
  }
  if (!animation && settings.clip_rate_given)
    throw InputError("--fps", "only for an animation (--frames, --deform, or an asset's clips); " + source.name() +
                                  " has none");
  if (!animation && (!settings.clips.empty() || !settings.once_clips.empty()))
    throw InputError(settings.clips.empty() ? "--once" : "--clips", source.name() + " has no animation clips to choose from");
  const std::string hash =
      reading ? hashSourceFiles({{source.mesh, reading->dependencies()}}) : sourceHash(source);
  reading.reset();  // assimp's scene, no longer needed
  enterPhase(progress, "baking");
  return bakeFrames(frames, source_name, hash, pack_dir, settings, animation, progress);
}

void BakeProgress::enter(const char* next) {
  const auto now = std::chrono::steady_clock::now();
  const char* current = phase.load();
  if (*current) phase_seconds.emplace_back(current, std::chrono::duration<double>(now - phase_start_).count());
  phase_start_ = now;
  phase = next ? next : "";
}

Pack bakePackFromFile(const std::filesystem::path& mesh_path, const std::filesystem::path& pack_dir,
                      const PlanarBakeSettings& settings) {
  BakeSettings all;
  all.planar = settings;
  all.bake_cube = false;
  return bakePackFromSource({mesh_path, ""}, pack_dir, all);
}

Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const BakeSettings& settings) {
  checkSettings(settings);
  std::vector<TriangleMesh> frames;
  if (settings.deform)
    for (int f = 0; f < settings.frame_count; ++f) frames.push_back(deformFrame(mesh, *settings.deform, f, settings.frame_count));
  else
    frames.push_back(mesh);
  std::optional<Animation> animation;
  if (settings.deform)
    animation = singleClip(std::string("deform ") + deformationName(*settings.deform), deformationName(*settings.deform),
                           settings.frame_count, settings.frames_per_second);
  if (!settings.deform_clips.empty()) {
    // "deform swim,dart": each clip's deformation in table order (what the ground truth replays).
    frames.clear();
    Animation a;
    a.source = "deform ";
    for (const DeformClip& c : settings.deform_clips) {
      if (c.frame_count < 1 || c.frame_count > 4096) throw InputError(c.name, "a clip of 1..4096 frames");
      a.source += std::string(a.clips.empty() ? "" : ",") + deformationName(c.deformation);
      a.clips.push_back({c.name, int(frames.size()), c.frame_count, double(settings.frames_per_second), true});
      for (int f = 0; f < c.frame_count; ++f) frames.push_back(deformFrame(mesh, c.deformation, f, c.frame_count));
    }
    a.frame_count = int(frames.size());
    animation = a;
  }
  return bakeFrames(frames, source_name, meshHash(mesh), pack_dir, settings, animation, nullptr);
}

std::optional<Pack> cachedPackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                                       const std::filesystem::path& pack_dir, const BakeSettings& settings) {
  const std::string canonical = settings.canonical();
  try {
    Pack cached = readPack(pack_dir);
    if (cached.manifest.source_mesh == source_name && cached.manifest.source_hash == meshHash(mesh) &&
        cached.manifest.settings_hash == fnv1a64Hex(canonical.data(), canonical.size()))
      return cached;
  } catch (const InputError&) {
    // not baked yet, or by an older build
  }
  return std::nullopt;
}

Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const PlanarBakeSettings& settings) {
  BakeSettings all;
  all.planar = settings;
  all.bake_cube = false;
  return bakePackFromMesh(mesh, source_name, pack_dir, all);
}

}  // namespace boxcast
