// Manifest keys (format version 5). Every key listed here is written by writePack and required by
// readPack unless marked optional:
//
//   format_version, source_mesh, source_hash, settings_hash, settings, boundary_edges (optional, 0)
//   box.min, box.max                        [x, y, z] model units
//   bake_report.lost_surface_fraction       of the first representation (compatibility)
//   bake_report.max_depth_complexity
//   bake_report.representations.<rep>       optional: lost_surface_fraction, max_depth_complexity,
//                                           view_count, silhouette_iou (worst view),
//                                           hole_fraction (worst view), median_depth_error,
//                                           p99_depth_error (errors as a fraction of the diagonal),
//                                           color_error (optional, 0: levels of 255, worst view)
//   planar (optional object)                resolution, layer_count, axis, mip_levels, depth_file,
//                                           depth_file_1 (layer_count > 4), normal_files[L],
//                                           albedo_files[L], tiles (animated only), cap_files[L]
//                                           (optional: an open mesh's cap flags)
//   cube (optional object)                  resolution (per face), layer_count, centre [x,y,z],
//                                           radius, face_order "+x -x +y -y +z -z", mip_levels,
//                                           depth_file, normal_files, albedo_files, tiles, cap_files
//   <rep>.tiles                             columns, rows, tile_resolution, gutter (pack.h TileGrid)
//   animation (optional)                    frame_count, source, clips[]: name, first_frame,
//                                           frame_count, frames_per_second, loop (pack.h ClipEntry)
#include "core/pack_manifest.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "core/layer_mips.h"

namespace boxcast {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFaceOrder = "+x -x +y -y +z -z";

json vec3Json(glm::vec3 v) { return {v.x, v.y, v.z}; }

json tilesJson(const TileGrid& t) {
  return {{"columns", t.columns}, {"rows", t.rows}, {"tile_resolution", t.tile_resolution}, {"gutter", t.gutter}};
}

json gridJson(const std::string& key, const PlanarLayers& grid) {
  const LayerImageNames names = layerImageNames(key, grid.layer_count, !grid.cap.empty());
  json out = {{"resolution", grid.resolution},
              {"layer_count", grid.layer_count},
              {"mip_levels", 1 + static_cast<int>(grid.mips.size())},
              {"normal_files", names.normal},
              {"albedo_files", names.albedo}};
  if (!names.cap.empty()) out["cap_files"] = names.cap;
  for (size_t f = 0; f < names.depth.size(); ++f)
    out[f == 0 ? "depth_file" : "depth_file_" + std::to_string(f)] = names.depth[f];
  return out;
}

// Looks up a dotted field ("planar.resolution") and names it in every error.
class ManifestReader {
 public:
  ManifestReader(fs::path file, const json& root) : file_(std::move(file)), root_(root) {}

  bool has(const std::string& name) const {
    const json* node = &root_;
    size_t start = 0;
    while (true) {
      const size_t dot = name.find('.', start);
      const std::string key = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object() || !node->contains(key)) return false;
      node = &(*node)[key];
      if (dot == std::string::npos) return true;
      start = dot + 1;
    }
  }

  const json& field(const std::string& name) const {
    const json* node = &root_;
    size_t start = 0;
    while (true) {
      const size_t dot = name.find('.', start);
      const std::string key = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object() || !node->contains(key)) fail(name, "missing");
      node = &(*node)[key];
      if (dot == std::string::npos) return *node;
      start = dot + 1;
    }
  }

  int integer(const std::string& name, int lo, int hi) const {
    const json& v = field(name);
    if (!v.is_number_integer()) fail(name, "expected an integer");
    const auto value = v.get<long long>();
    if (value < lo || value > hi)
      fail(name, std::to_string(value) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(value);
  }

  double number(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_number()) fail(name, "expected a number");
    const double value = v.get<double>();
    if (!std::isfinite(value)) fail(name, "not finite");
    return value;
  }

  std::string string(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_string()) fail(name, "expected a string");
    return v.get<std::string>();
  }

  glm::vec3 vec3(const std::string& name) const {
    const json& v = field(name);
    if (!v.is_array() || v.size() != 3) fail(name, "expected an array of 3 numbers");
    glm::vec3 out;
    for (int c = 0; c < 3; ++c) {
      if (!v[c].is_number() || !std::isfinite(v[c].get<double>())) fail(name, "expected 3 finite numbers");
      out[c] = v[c].get<float>();
    }
    return out;
  }

  // An image named by the manifest: a plain file name inside the pack folder.
  std::string imageName(const std::string& name, const json& v) const {
    if (!v.is_string()) fail(name, "expected a file name");
    const std::string file = v.get<std::string>();
    if (file.empty() || file.find('/') != std::string::npos || file.find('\\') != std::string::npos ||
        file.find("..") != std::string::npos || fs::path(file).is_absolute() || file.find(':') != std::string::npos ||
        file.find('.') == std::string::npos)
      fail(name, "'" + file + "' is not a file name inside the pack");
    return file;
  }

  std::vector<std::string> imageList(const std::string& name, int count) const {
    const json& list = field(name);
    if (!list.is_array() || static_cast<int>(list.size()) != count)
      fail(name, "expected an array of " + std::to_string(count) + " file names (one per layer)");
    std::vector<std::string> out;
    for (size_t l = 0; l < list.size(); ++l) out.push_back(imageName(name + "[" + std::to_string(l) + "]", list[l]));
    return out;
  }

  const fs::path& file() const { return file_; }

  [[noreturn]] void fail(const std::string& name, const std::string& problem) const {
    throw InputError(file_, "field '" + name + "': " + problem);
  }

 private:
  fs::path file_;
  const json& root_;
};

TileGrid readTiles(const ManifestReader& r, const std::string& key, int resolution) {
  TileGrid t;
  t.columns = r.integer(key + ".columns", 1, kMaxImageSide);
  t.rows = r.integer(key + ".rows", 1, kMaxImageSide);
  t.tile_resolution = r.integer(key + ".tile_resolution", 1, kMaxImageSide);
  t.gutter = r.integer(key + ".gutter", 0, kMaxImageSide);
  if (t.rows != t.columns) r.fail(key + ".rows", "must equal columns (square atlas)");
  if (static_cast<long long>(t.columns) * t.pitch() != resolution)
    r.fail(key, "columns * (tile_resolution + 2 * gutter) must equal the resolution " + std::to_string(resolution));
  return t;
}

// The clip table: names unique and non-empty, frames in atlas order, together covering every frame
// exactly once, so that a clip never shows another clip's frame or an empty tile.
std::vector<ClipEntry> readClips(const ManifestReader& r, int frame_count) {
  const json& list = r.field("animation.clips");
  if (!list.is_array() || list.empty()) r.fail("animation.clips", "expected a non-empty array of clips");
  if (list.size() > size_t(frame_count)) r.fail("animation.clips", "more clips than frames");
  std::vector<ClipEntry> clips;
  int next_frame = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string key = "animation.clips[" + std::to_string(i) + "]";
    if (!list[i].is_object()) r.fail(key, "expected an object");
    auto at = [&](const char* field) { return key + "." + field; };
    auto fail = [&](const char* field, const std::string& problem) { r.fail(at(field), problem); };
    ClipEntry c;
    if (!list[i].contains("name") || !list[i]["name"].is_string()) fail("name", "expected a string");
    c.name = list[i]["name"].get<std::string>();
    if (c.name.empty() || c.name.size() > 256) fail("name", "expected 1..256 characters");
    for (const ClipEntry& earlier : clips)
      if (earlier.name == c.name) fail("name", "'" + c.name + "' names an earlier clip too");
    auto integer = [&](const char* field, int lo, int hi) {
      const json& v = list[i].contains(field) ? list[i][field] : json();
      if (!v.is_number_integer()) fail(field, "expected an integer");
      const long long value = v.get<long long>();
      if (value < lo || value > hi) fail(field, std::to_string(value) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
      return int(value);
    };
    c.first_frame = integer("first_frame", 0, frame_count - 1);
    if (c.first_frame != next_frame)
      fail("first_frame", std::to_string(c.first_frame) + ", expected " + std::to_string(next_frame) +
                              " (clips lie in the atlas in order, each after the one before)");
    c.frame_count = integer("frame_count", 1, frame_count - c.first_frame);
    next_frame = c.first_frame + c.frame_count;
    const json& fps = list[i].contains("frames_per_second") ? list[i]["frames_per_second"] : json();
    if (!fps.is_number() || !std::isfinite(fps.get<double>()) || !(fps.get<double>() > 0.0) || fps.get<double>() > 1000.0)
      fail("frames_per_second", "expected a number above 0, at most 1000");
    c.frames_per_second = fps.get<double>();
    if (!list[i].contains("loop") || !list[i]["loop"].is_boolean()) fail("loop", "expected true or false");
    c.loop = list[i]["loop"].get<bool>();
    clips.push_back(c);
  }
  if (next_frame != frame_count)
    r.fail("animation.clips", "the clips hold " + std::to_string(next_frame) + " frames, animation.frame_count " +
                                  std::to_string(frame_count));
  return clips;
}

Animation readAnimation(const ManifestReader& reader) {
  Animation a;
  a.frame_count = reader.integer("animation.frame_count", 1, 1 << 16);
  a.source = reader.string("animation.source");
  a.clips = readClips(reader, a.frame_count);
  return a;
}

ManifestGrid readGrid(const ManifestReader& r, const std::string& key, int faces, int max_layers) {
  ManifestGrid g;
  g.present = true;
  g.faces = faces;
  g.resolution = r.integer(key + ".resolution", 1, kMaxImageSide);
  if (static_cast<long long>(g.resolution) * faces > kMaxImageSide * 6ll)
    r.fail(key + ".resolution", "too large");
  g.layer_count = r.integer(key + ".layer_count", 2, max_layers);
  if (g.layer_count % 2 != 0) r.fail(key + ".layer_count", "must be even (entry/exit pairs)");
  g.mip_levels = r.integer(key + ".mip_levels", 1, mipLevelCount(g.resolution));
  g.names.key = key;
  const LayerImageNames expected = layerImageNames(key, g.layer_count);
  for (size_t f = 0; f < expected.depth.size(); ++f) {
    const std::string field = key + (f == 0 ? ".depth_file" : ".depth_file_" + std::to_string(f));
    g.names.depth.push_back(r.imageName(field, r.field(field)));
  }
  g.names.normal = r.imageList(key + ".normal_files", g.layer_count);
  g.names.albedo = r.imageList(key + ".albedo_files", g.layer_count);
  if (r.has(key + ".cap_files")) g.names.cap = r.imageList(key + ".cap_files", g.layer_count);
  return g;
}

// Bytes the grid's images take decoded as float (depth RGBA files + normal and albedo RGB).
uint64_t decodedBytes(const ManifestGrid& g) {
  uint64_t bytes = 0;
  for (int level = 0; level < g.mip_levels; ++level) {
    const uint64_t texels = static_cast<uint64_t>(g.resolution >> level) * (g.resolution >> level) * g.faces;
    bytes += texels * (4 * g.names.depth.size() + 6ull * g.layer_count) * sizeof(float);
  }
  bytes += static_cast<uint64_t>(g.resolution) * g.resolution * g.faces * g.names.cap.size() * sizeof(float);
  return bytes;
}

}  // namespace

json manifestJson(const Pack& pack) {
  const PackManifest& m = pack.manifest;
  json representations = json::object();
  for (const RepresentationReport& rep : m.report)
    representations[rep.representation] = {{"lost_surface_fraction", rep.lost_surface_fraction},
                                           {"max_depth_complexity", rep.max_depth_complexity},
                                           {"view_count", rep.view_count},
                                           {"silhouette_iou", rep.silhouette_iou},
                                           {"hole_fraction", rep.hole_fraction},
                                           {"median_depth_error", rep.median_depth_error},
                                           {"p99_depth_error", rep.p99_depth_error},
                                           {"color_error", rep.color_error}};
  json root = {{"format_version", m.format_version},
               {"source_mesh", m.source_mesh},
               {"source_hash", m.source_hash},
               {"settings_hash", m.settings_hash},
               {"settings", m.settings},
               {"boundary_edges", m.boundary_edges},
               {"box", {{"min", vec3Json(m.box.min)}, {"max", vec3Json(m.box.max)}}},
               {"bake_report",
                {{"lost_surface_fraction", m.lost_surface_fraction},
                 {"max_depth_complexity", m.max_depth_complexity},
                 {"representations", representations}}}};
  const PlanarLayers& planar = m.animation ? pack.planar_atlas : pack.planar;
  if (planar.resolution > 0) {
    root["planar"] = gridJson("planar", planar);
    root["planar"]["axis"] = planar.axis;
    if (m.animation) root["planar"]["tiles"] = tilesJson(m.animation->planar_tiles);
  }
  if (pack.cube) {
    const CubeLayers& c = *pack.cube;
    root["cube"] = gridJson("cube", c.faces[0]);
    root["cube"]["centre"] = vec3Json(c.centre);
    root["cube"]["radius"] = c.radius;
    root["cube"]["face_order"] = kFaceOrder;
    if (m.animation) root["cube"]["tiles"] = tilesJson(m.animation->cube_tiles);
  }
  if (m.animation) {
    json clips = json::array();
    for (const ClipEntry& c : m.animation->clips)
      clips.push_back({{"name", c.name},
                       {"first_frame", c.first_frame},
                       {"frame_count", c.frame_count},
                       {"frames_per_second", c.frames_per_second},
                       {"loop", c.loop}});
    root["animation"] = {{"frame_count", m.animation->frame_count}, {"source", m.animation->source}, {"clips", clips}};
  }
  return root;
}

ParsedManifest parseManifest(const fs::path& manifest_path, const json& root) {
  const ManifestReader reader(manifest_path, root);
  ParsedManifest parsed;
  Pack& pack = parsed.pack;
  PackManifest& m = pack.manifest;
  m.format_version = reader.integer("format_version", 0, 1 << 30);
  if (m.format_version != kPackFormatVersion)
    reader.fail("format_version", std::to_string(m.format_version) + ", this build reads version " +
                                      std::to_string(kPackFormatVersion) + " (re-bake the pack)");
  m.source_mesh = reader.string("source_mesh");
  m.source_hash = reader.string("source_hash");
  m.settings_hash = reader.string("settings_hash");
  m.settings = reader.string("settings");
  if (reader.has("boundary_edges")) m.boundary_edges = uint64_t(reader.integer("boundary_edges", 0, 1 << 30));
  m.box.min = reader.vec3("box.min");
  m.box.max = reader.vec3("box.max");
  if (!glm::all(glm::lessThan(m.box.min, m.box.max))) reader.fail("box", "min must be below max on every axis");
  m.lost_surface_fraction = reader.number("bake_report.lost_surface_fraction");
  if (m.lost_surface_fraction < 0.0 || m.lost_surface_fraction > 1.0)
    reader.fail("bake_report.lost_surface_fraction", "outside 0..1");
  m.max_depth_complexity = reader.integer("bake_report.max_depth_complexity", 0, 1 << 30);
  if (reader.has("bake_report.representations")) {
    const json& reps = reader.field("bake_report.representations");
    if (!reps.is_object()) reader.fail("bake_report.representations", "expected an object");
    for (const auto& [name, value] : reps.items()) {
      const std::string key = "bake_report.representations." + name;
      RepresentationReport rep;
      rep.representation = name;
      rep.lost_surface_fraction = reader.number(key + ".lost_surface_fraction");
      rep.max_depth_complexity = reader.integer(key + ".max_depth_complexity", 0, 1 << 30);
      rep.view_count = reader.integer(key + ".view_count", 0, 1 << 20);
      rep.silhouette_iou = reader.number(key + ".silhouette_iou");
      rep.hole_fraction = reader.number(key + ".hole_fraction");
      rep.median_depth_error = reader.number(key + ".median_depth_error");
      rep.p99_depth_error = reader.number(key + ".p99_depth_error");
      if (reader.has(key + ".color_error")) rep.color_error = reader.number(key + ".color_error");
      m.report.push_back(rep);
    }
    // JSON objects come back in key order; the bake order is planar first, then cube.
    std::stable_sort(m.report.begin(), m.report.end(), [](const RepresentationReport& a, const RepresentationReport& b) {
      return (a.representation == "planar") > (b.representation == "planar");
    });
  }

  if (reader.has("animation")) m.animation = readAnimation(reader);
  if (!reader.has("planar") && !reader.has("cube")) reader.fail("planar", "missing (the pack has no representation)");

  uint64_t bytes = 0;
  if (reader.has("planar")) {
    parsed.planar = readGrid(reader, "planar", 1, 8);
    PlanarLayers& p = m.animation ? pack.planar_atlas : pack.planar;
    p.resolution = parsed.planar.resolution;
    p.layer_count = parsed.planar.layer_count;
    p.axis = reader.integer("planar.axis", 0, 2);
    if (m.animation) {
      m.animation->planar_tiles = readTiles(reader, "planar.tiles", p.resolution);
      if (m.animation->frame_count > m.animation->planar_tiles.columns * m.animation->planar_tiles.rows)
        reader.fail("planar.tiles", "fewer tiles than animation.frame_count");
    }
    bytes += decodedBytes(parsed.planar);
  }
  if (reader.has("cube")) {
    parsed.cube = readGrid(reader, "cube", kCubeFaces, 8);
    CubeLayers c;
    c.resolution = parsed.cube.resolution;
    c.layer_count = parsed.cube.layer_count;
    c.centre = reader.vec3("cube.centre");
    c.radius = static_cast<float>(reader.number("cube.radius"));
    if (!(c.radius > 0.0f)) reader.fail("cube.radius", "must be positive");
    if (reader.string("cube.face_order") != kFaceOrder)
      reader.fail("cube.face_order", std::string("expected \"") + kFaceOrder + "\"");
    for (PlanarLayers& face : c.faces) {
      face.resolution = c.resolution;
      face.layer_count = c.layer_count;
    }
    if (m.animation) {
      m.animation->cube_tiles = readTiles(reader, "cube.tiles", c.resolution);
      if (m.animation->frame_count > m.animation->cube_tiles.columns * m.animation->cube_tiles.rows)
        reader.fail("cube.tiles", "fewer tiles than animation.frame_count");
    }
    pack.cube = std::move(c);
    bytes += decodedBytes(parsed.cube);
  }
  if (bytes > kMaxPackBytes)
    reader.fail(parsed.planar.present ? "planar.resolution" : "cube.resolution",
                "the images would take " + std::to_string(bytes >> 20) + " MiB decoded, more than the " +
                    std::to_string(kMaxPackBytes >> 20) + " MiB limit");
  return parsed;
}

}  // namespace boxcast
