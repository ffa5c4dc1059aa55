// Scene files: JSON read with nlohmann-json, every field checked, every error naming the file and
// the field's path (e.g. "scene.json: field 'instances[2].count': expected a whole number").
#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/pack_index.h"

namespace boxcast {
namespace {

using nlohmann::json;

// A JSON value with the path that leads to it, so that every complaint can name the field.
class Field {
 public:
  Field(const json& value, std::string path, const std::filesystem::path& file)
      : value_(value), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(file_, "field '" + path_ + "': " + problem);
  }
  bool has(const char* key) const { return value_.is_object() && value_.contains(key); }
  // "<file>: field '<path>'", for an error found after parsing (a clip name, once packs are read).
  std::string where() const { return file_.string() + ": field '" + path_ + "'"; }
  Field operator[](const char* key) const {
    if (!has(key)) fail(std::string("missing '") + key + "'");
    return Field(value_.at(key), path_.empty() ? key : path_ + "." + key, file_);
  }
  Field operator[](size_t i) const {
    return Field(value_.at(i), path_ + "[" + std::to_string(i) + "]", file_);
  }
  size_t arraySize() const {
    if (!value_.is_array()) fail("expected an array");
    return value_.size();
  }
  void expectObject(std::initializer_list<const char*> allowed) const {
    if (!value_.is_object()) fail("expected an object");
    for (const auto& item : value_.items()) {
      const std::string& key = item.key();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end())
        fail("unknown key '" + key + "'");
    }
  }
  double number(double lo, double hi) const {
    if (!value_.is_number()) fail("expected a number");
    const double v = value_.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
      fail("expected a number in [" + fmt(lo) + ", " + fmt(hi) + "]");
    return v;
  }
  int64_t whole(int64_t lo, int64_t hi) const {
    if (!value_.is_number_integer() && !value_.is_number_unsigned()) fail("expected a whole number");
    const int64_t v = value_.is_number_unsigned() ? int64_t(std::min<uint64_t>(value_.get<uint64_t>(), INT64_MAX))
                                                   : value_.get<int64_t>();
    if (v < lo || v > hi) fail("expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool flag() const {
    if (!value_.is_boolean()) fail("expected true or false");
    return value_.get<bool>();
  }
  std::string text() const {
    if (!value_.is_string()) fail("expected a string");
    return value_.get<std::string>();
  }
  template <int N>
  glm::vec<N, float> vec(double lo = -1e9, double hi = 1e9) const {
    if (!value_.is_array() || value_.size() != N) fail("expected " + std::to_string(N) + " numbers");
    glm::vec<N, float> v;
    for (int i = 0; i < N; ++i) v[i] = float((*this)[size_t(i)].number(lo, hi));
    return v;
  }

 private:
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  const json& value_;
  std::string path_;
  const std::filesystem::path& file_;
};

constexpr double kBig = 1e9;  // any coordinate a scene can sensibly hold, in units

glm::vec3 unitDirection(const Field& f) {
  const glm::vec3 v = f.vec<3>();
  if (glm::length(v) < 1e-6f) f.fail("expected a non-zero direction");
  return glm::normalize(v);
}

glm::vec4 rotation(const Field& f) {
  const glm::vec4 q = f.vec<4>(-2.0, 2.0);
  if (glm::length(q) < 1e-6f) f.fail("expected a non-zero quaternion [x, y, z, w]");
  return glm::normalize(q);
}

glm::vec3 scale(const Field& f, const char* key) {
  if (!f.has(key)) return glm::vec3(1.0f);
  return f[key].vec<3>(1e-6, kBig);  // [x, y, z]: a wrong length is refused, never read as 1
}

void readCamera(const Field& f, Scene& scene) {
  f.expectObject({"eye", "target", "fov", "near", "path"});
  scene.camera.eye = f["eye"].vec<3>(-kBig, kBig);
  scene.camera.target = f["target"].vec<3>(-kBig, kBig);
  if (glm::length(scene.camera.eye - scene.camera.target) <= 0.0f)
    f["target"].fail("the eye and the target are the same point");
  if (f.has("fov")) scene.camera.fov_y_degrees = float(f["fov"].number(0.5, 179.0));
  if (f.has("near")) scene.camera.near_plane = float(f["near"].number(1e-6, 1e6));
  if (!f.has("path")) return;
  const Field path = f["path"];
  for (size_t i = 0; i < path.arraySize(); ++i) {
    const Field key = path[i];
    key.expectObject({"time", "eye", "target"});
    CameraKey k{key["time"].number(0.0, 1e9), key["eye"].vec<3>(-kBig, kBig),
                key["target"].vec<3>(-kBig, kBig)};
    if (!scene.camera_path.empty() && k.time_s <= scene.camera_path.back().time_s)
      key["time"].fail("keys must be in increasing time");
    if (glm::length(k.eye - k.target) <= 0.0f) key["target"].fail("the eye and the target are the same point");
    scene.camera_path.push_back(k);
  }
}

// "simulation": "flock" and its parameters (docs/COMMANDS.md, "Scene files"); every value is checked here,
// cross-field rules too, so that each error names its field.
void readFlock(const Field& f, FlockSettings& flock) {
  if (f.has("radii")) {
    const Field radii = f["radii"];
    radii.expectObject({"neighbour", "separation"});
    if (radii.has("neighbour")) flock.neighbour_radius = float(radii["neighbour"].number(1e-3, 1e6));
    if (radii.has("separation")) flock.separation_radius = float(radii["separation"].number(1e-3, 1e6));
    if (flock.separation_radius > flock.neighbour_radius)
      radii[radii.has("separation") ? "separation" : "neighbour"].fail(
          "the separation radius must not exceed the neighbour radius");
  }
  if (f.has("weights")) {
    const Field w = f["weights"];
    w.expectObject({"separation", "alignment", "cohesion", "walls", "obstacles", "predator"});
    const std::pair<const char*, float*> weights[] = {
        {"separation", &flock.separation_weight}, {"alignment", &flock.alignment_weight},
        {"cohesion", &flock.cohesion_weight},     {"walls", &flock.wall_weight},
        {"obstacles", &flock.obstacle_weight},    {"predator", &flock.predator_weight}};
    for (const auto& [key, value] : weights)
      if (w.has(key)) *value = float(w[key].number(0.0, 1e6));
  }
  if (f.has("speed")) {
    const Field speed = f["speed"];
    speed.expectObject({"min", "max"});
    if (speed.has("min")) flock.min_speed = float(speed["min"].number(0.0, 1e6));
    if (speed.has("max")) flock.max_speed = float(speed["max"].number(1e-3, 1e6));
    if (flock.min_speed > flock.max_speed) speed[speed.has("min") ? "min" : "max"].fail("min must not exceed max");
  }
  if (f.has("max_acceleration")) flock.max_acceleration = float(f["max_acceleration"].number(1e-3, 1e6));
  if (f.has("time_step")) flock.time_step = f["time_step"].number(1e-4, 1.0);
  if (f.has("wall_margin")) flock.wall_margin = float(f["wall_margin"].number(1e-3, 1e6));
  if (f.has("settle")) flock.settle_s = f["settle"].number(0.0, 3600.0);
  if (f.has("domain")) {
    const Field domain = f["domain"];
    domain.expectObject({"min", "max"});
    flock.domain_min = domain["min"].vec<3>(-kBig, kBig);
    flock.domain_max = domain["max"].vec<3>(-kBig, kBig);
    if (!glm::all(glm::lessThan(flock.domain_min, flock.domain_max)))
      domain["max"].fail("expected more than 'min' on every axis");
  }
  // The grid has cells the size of the neighbour radius over the domain: refuse a grid too fine.
  const glm::dvec3 cells = glm::ceil(glm::dvec3(flock.domain_max - flock.domain_min) / double(flock.neighbour_radius));
  if (cells.x * cells.y * cells.z > double(1u << 26))
    (f.has("radii") ? f["radii"] : f["domain"]).fail("the domain holds more than 2^26 grid cells of the neighbour radius");
  if (f.has("obstacles")) {
    const Field obstacles = f["obstacles"];
    for (size_t i = 0; i < obstacles.arraySize(); ++i) {
      const Field o = obstacles[i];
      o.expectObject({"centre", "radius"});
      flock.obstacles.push_back({o["centre"].vec<3>(-kBig, kBig), float(o["radius"].number(1e-3, kBig))});
    }
  }
  if (f.has("predator")) {
    const Field predator = f["predator"];
    predator.expectObject({"released", "speed", "radius"});
    if (predator.has("released")) flock.predator = predator["released"].flag();
    if (predator.has("speed")) flock.predator_speed = float(predator["speed"].number(1e-3, 1e6));
    if (predator.has("radius")) flock.predator_radius = float(predator["radius"].number(1e-3, 1e6));
  }
  if (f.has("scale")) {
    const Field scale = f["scale"];
    scale.expectObject({"min", "max"});
    if (scale.has("min")) flock.min_scale = float(scale["min"].number(1e-6, 1e6));
    if (scale.has("max")) flock.max_scale = float(scale["max"].number(1e-6, 1e6));
    if (flock.min_scale > flock.max_scale) scale[scale.has("min") ? "min" : "max"].fail("min must not exceed max");
  }
}

void readCrowd(const Field& f, SceneCrowd& crowd) {
  if (f.has("walk_clip")) crowd.walk_clip = f["walk_clip"].text();
  if (f.has("stand_clip")) crowd.stand_clip = f["stand_clip"].text();
  if (f.has("scale")) crowd.scale = float(f["scale"].number(1e-6, 1e6));
  if (f.has("model_yaw")) crowd.model_yaw_degrees = float(f["model_yaw"].number(-360.0, 360.0));
  if (f.has("plaza")) crowd.plaza_half_size = float(f["plaza"].number(1.0, 1e5));
  if (f.has("walk_speed")) crowd.walk_speed = float(f["walk_speed"].number(0.01, 100.0));
  if (f.has("walk_clip_pace")) crowd.walk_clip_pace = float(f["walk_clip_pace"].number(0.01, 100.0));
}

// A listed instance's "clip", "speed" and "fade" (ScenePlayback).
ScenePlayback readPlayback(const Field& inst) {
  ScenePlayback p;
  p.field = inst.where();
  if (inst.has("clip")) p.clip = inst["clip"].text();
  if (inst.has("speed")) p.speed = inst["speed"].number(-1000.0, 1000.0);
  if (inst.has("fade")) {
    const Field f = inst["fade"];
    f.expectObject({"to", "phase", "speed", "start", "duration"});
    ScenePlayback::Fade fade;
    fade.to = f["to"].text();
    if (f.has("phase")) fade.time_offset_s = f["phase"].number(-1e6, 1e6);
    if (f.has("speed")) fade.speed = f["speed"].number(-1000.0, 1000.0);
    fade.start_s = f["start"].number(-1e9, 1e9);
    fade.duration_s = f["duration"].number(1e-3, 1e6);
    p.fade = fade;
  }
  return p;
}

SceneInstanceSet readInstanceSet(const Field& f, size_t pack_count) {
  SceneInstanceSet set;
  auto packIndex = [&](const Field& p) {
    if (pack_count == 0) p.fail("the scene lists no packs");
    return uint32_t(p.whole(0, int64_t(pack_count) - 1));
  };
  if (f.has("simulation")) {
    set.simulation = f["simulation"].text();
    if (std::find(std::begin(kKnownSimulations), std::end(kKnownSimulations), set.simulation) ==
        std::end(kKnownSimulations))
      f["simulation"].fail("unknown simulation '" + set.simulation + "' (known: asteroid-ring, flock, crowd)");
    const bool flock = set.simulation == "flock";
    if (set.simulation == "crowd") {
      f.expectObject({"simulation", "count", "seed", "packs", "walk_clip", "stand_clip", "scale", "model_yaw", "plaza",
                      "walk_speed", "walk_clip_pace"});
      readCrowd(f, set.crowd);
    } else if (flock) {
      f.expectObject({"simulation", "count", "seed", "packs", "radii", "weights", "speed", "max_acceleration",
                      "time_step", "wall_margin", "settle", "domain", "obstacles", "predator", "scale"});
    } else {
      f.expectObject({"simulation", "count", "seed", "packs"});
    }
    set.count = uint32_t(f["count"].whole(1, flock ? 4000000 : 2000000));
    if (f.has("seed")) set.seed = uint32_t(f["seed"].whole(0, UINT32_MAX));
    const Field packs = f["packs"];
    if (packs.arraySize() == 0) packs.fail("expected at least one pack index");
    if (flock && packs.arraySize() > 255) packs.fail("a flock has at most 255 species (packs)");
    for (size_t i = 0; i < packs.arraySize(); ++i) set.packs.push_back(packIndex(packs[i]));
    if (flock) readFlock(f, set.flock);
    return set;
  }
  f.expectObject({"list"});
  const Field list = f["list"];
  for (size_t i = 0; i < list.arraySize(); ++i) {
    const Field inst = list[i];
    inst.expectObject({"pack", "position", "rotation", "scale", "phase", "clip", "speed", "fade"});
    if (pack_count == 0) inst.fail("the scene lists no packs");
    const uint32_t pack = inst.has("pack") ? packIndex(inst["pack"]) : 0;
    const glm::vec3 position = inst["position"].vec<3>(-kBig, kBig);
    const glm::vec4 rot = inst.has("rotation") ? rotation(inst["rotation"]) : glm::vec4(0, 0, 0, 1);
    const float phase = inst.has("phase") ? float(inst["phase"].number(-1e6, 1e6)) : 0.0f;
    set.instances.push_back({glm::vec4(position, phase), rot, glm::vec4(scale(inst, "scale"), float(pack)), glm::uvec4(0)});
    set.playbacks.push_back(readPlayback(inst));
  }
  return set;
}

// A pack's "material" (core/material.h): every key optional, defaults the Material's.
Material readMaterial(const Field& f) {
  f.expectObject({"ior", "absorption", "reflectivity"});
  Material m;
  if (f.has("ior")) {
    const Field ior = f["ior"];
    m.ior = float(ior.number(1.0, 10.0));
    if (!(m.ior > 1.0f)) ior.fail("expected an index of refraction above 1 (the outside is 1)");
  }
  if (f.has("absorption")) {
    const Field a = f["absorption"];
    a.expectObject({"colour", "density"});
    if (a.has("colour")) m.absorption_colour = a["colour"].vec<3>(0.0, 1.0);
    if (a.has("density")) m.absorption_density = float(a["density"].number(0.0, 1e6));
  }
  if (f.has("reflectivity")) m.reflectivity = float(f["reflectivity"].number(0.0, 1.0));
  return m;
}

bool isKnownEffect(const std::string& name) {
  return std::find_if(std::begin(kKnownEffects), std::end(kKnownEffects),
                      [&](const char* k) { return name == k; }) != std::end(kKnownEffects);
}

std::string knownEffects() {
  std::string list;
  for (const char* k : kKnownEffects) list += (list.empty() ? "" : ", ") + std::string(k);
  return list;
}

SceneMesh readMesh(const Field& f) {
  f.expectObject({"source", "position", "rotation", "scale", "albedo"});
  SceneMesh mesh;
  mesh.source = f["source"].text();
  if (mesh.source.empty()) f["source"].fail("expected a mesh file or procedural:NAME");
  const glm::vec3 position = f.has("position") ? f["position"].vec<3>(-kBig, kBig) : glm::vec3(0.0f);
  const glm::vec4 q = f.has("rotation") ? rotation(f["rotation"]) : glm::vec4(0, 0, 0, 1);
  const glm::mat4 r = glm::mat4_cast(glm::quat(q.w, q.x, q.y, q.z));
  mesh.model = glm::translate(glm::mat4(1.0f), position) * r * glm::scale(glm::mat4(1.0f), scale(f, "scale"));
  if (f.has("albedo")) mesh.albedo = f["albedo"].vec<3>(0.0, 1.0);
  return mesh;
}

}  // namespace

Scene parseScene(const std::string& json_text, const std::filesystem::path& file) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400
    throw InputError(file, std::string("not valid JSON (") + e.what() + ")");
  }
  const Field root(doc, "", file);
  root.expectObject({"camera", "image", "light", "meshes", "packs", "instances", "effects", "march", "environment"});
  Scene scene;
  readCamera(root["camera"], scene);
  if (root.has("image")) {
    const Field image = root["image"];
    image.expectObject({"width", "height", "background"});
    if (image.has("width")) scene.width = int(image["width"].whole(1, 8192));
    if (image.has("height")) scene.height = int(image["height"].whole(1, 8192));
    if (image.has("background")) scene.background = image["background"].vec<4>(0.0, 1.0);
  }
  if (root.has("light")) {
    const Field light = root["light"];
    light.expectObject({"direction", "color", "ambient", "angular_radius", "samples"});
    if (light.has("direction")) scene.light.direction_to_light = unitDirection(light["direction"]);
    if (light.has("color")) scene.light.color = light["color"].vec<3>(0.0, 100.0);
    if (light.has("ambient")) scene.light.ambient = float(light["ambient"].number(0.0, 1.0));
    // A soft light needs both: samples without a size, or a size with one sample, would be a
    // setting nothing reads.
    if (light.has("angular_radius"))
      scene.light.angular_radius = float(glm::radians(light["angular_radius"].number(0.0, 30.0)));
    if (light.has("samples")) scene.light.shadow_samples = int(light["samples"].whole(1, 64));
    if ((scene.light.shadow_samples > 1) != (scene.light.angular_radius > 0.0f))
      light[light.has("samples") ? "samples" : "angular_radius"].fail(
          "a soft light takes both angular_radius (degrees, > 0) and samples (> 1)");
  }
  if (root.has("packs")) {
    const Field packs = root["packs"];
    for (size_t i = 0; i < packs.arraySize(); ++i) {
      const Field p = packs[i];
      p.expectObject({"path", "index", "name", "albedo", "representation", "material"});
      ScenePack pack;
      if (p.has("index")) {
        // A pack of a batch bake, by its name in the folder's index.json (core/pack_index.h).
        if (p.has("path")) p["path"].fail("a pack is named by 'path' or by 'index' and 'name', not both");
        const std::string index = p["index"].text();
        const std::string name = p["name"].text();
        const std::filesystem::path dir = file.parent_path() / index;  // an absolute index stays as it is
        const std::optional<std::filesystem::path> folder = findInPackIndex(dir, name);
        if (!folder) p["name"].fail("no pack '" + name + "' in " + (dir / kPackIndexName).string());
        pack.path = std::filesystem::absolute(*folder).lexically_normal().string();  // already resolved
      } else {
        if (p.has("name")) p["name"].fail("'name' picks a pack from an 'index'; this pack has none");
        pack.path = p["path"].text();
      }
      if (pack.path.empty()) p["path"].fail("expected a pack folder");
      if (p.has("albedo")) pack.albedo = p["albedo"].vec<3>(0.0, 4.0);
      if (p.has("representation")) {
        pack.representation = p["representation"].text();
        if (pack.representation != "auto" && pack.representation != "planar" &&
            pack.representation != "cube")
          p["representation"].fail("expected auto, planar or cube");
      }
      if (p.has("material")) pack.material = readMaterial(p["material"]);
      scene.packs.push_back(pack);
    }
  }
  if (root.has("meshes")) {
    const Field meshes = root["meshes"];
    for (size_t i = 0; i < meshes.arraySize(); ++i) scene.meshes.push_back(readMesh(meshes[i]));
  }
  if (root.has("instances")) {
    const Field sets = root["instances"];
    for (size_t i = 0; i < sets.arraySize(); ++i)
      scene.instance_sets.push_back(readInstanceSet(sets[i], scene.packs.size()));
  }
  if (root.has("effects")) {
    const Field effects = root["effects"];
    std::vector<std::string> listed;
    for (size_t i = 0; i < effects.arraySize(); ++i) {
      const std::string name = effects[i].text();
      if (!isKnownEffect(name)) effects[i].fail("unknown effect '" + name + "' (known: " + knownEffects() + ")");
      listed.push_back(name);
    }
    listEffects(scene, std::move(listed));
  }
  if (root.has("environment")) {
    const Field environment = root["environment"];
    environment.expectObject({"image", "faces"});
    if (environment.has("image")) {
      scene.environment.image = environment["image"].text();
      if (scene.environment.image.empty()) environment["image"].fail("expected an image file (EXR, HDR or PNG)");
    }
    if (environment.has("faces")) {
      const Field faces = environment["faces"];
      if (environment.has("image")) faces.fail("an environment is one image or six faces, not both");
      if (faces.arraySize() != 6) faces.fail("expected six images: +x, -x, +y, -y, +z, -z");
      for (size_t i = 0; i < 6; ++i) {
        scene.environment.faces.push_back(faces[i].text());
        if (scene.environment.faces.back().empty()) faces[i].fail("expected an image file (EXR, HDR or PNG)");
      }
    }
  }
  if (root.has("march")) {
    const Field march = root["march"];
    march.expectObject({"method", "linear_steps", "refine_steps"});
    if (march.has("method")) {
      const Field method = march["method"];
      const std::string name = method.text();
      const std::optional<SearchMethod> m = searchMethodFromName(name);
      if (!m) method.fail(unknownSearchMethod(name));
      scene.search = *m;
    }
    if (march.has("linear_steps")) scene.linear_steps = int(march["linear_steps"].whole(1, 1024));
    if (march.has("refine_steps")) scene.refine_steps = int(march["refine_steps"].whole(0, 64));
  }
  return scene;
}

Scene loadScene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::filesystem::exists(path) ? "cannot read" : "no such file");
  std::stringstream text;
  text << in.rdbuf();
  Scene scene = parseScene(text.str(), path);
  // Relative paths in a scene are relative to the scene file, not to the working folder.
  const std::filesystem::path folder = path.parent_path();
  for (ScenePack& p : scene.packs)
    if (std::filesystem::path(p.path).is_relative()) p.path = (folder / p.path).string();
  for (SceneMesh& m : scene.meshes)
    if (m.source.rfind("procedural:", 0) != 0 && std::filesystem::path(m.source).is_relative())
      m.source = (folder / m.source).string();
  const auto resolve = [&](std::string& file, const std::string& field) {
    if (std::filesystem::path(file).is_relative()) file = (folder / file).string();
    if (!std::filesystem::is_regular_file(file))
      throw InputError(path, "field '" + field + "': no such file '" + file + "'");
  };
  if (!scene.environment.image.empty()) resolve(scene.environment.image, "environment.image");
  for (size_t i = 0; i < scene.environment.faces.size(); ++i)
    resolve(scene.environment.faces[i], "environment.faces[" + std::to_string(i) + "]");
  return scene;
}

std::vector<std::string> parseEffectList(const std::string& text, const std::string& flag) {
  std::vector<std::string> effects;
  size_t begin = 0;
  while (begin <= text.size() && !text.empty()) {
    const size_t end = std::min(text.find(',', begin), text.size());
    const std::string name = text.substr(begin, end - begin);
    if (!isKnownEffect(name))
      throw InputError(flag, "unknown effect '" + name + "' (known: " + knownEffects() + ")");
    if (hasEffect(effects, name.c_str())) throw InputError(flag, "effect '" + name + "' given twice");
    effects.push_back(name);
    begin = end + 1;
  }
  return effects;
}

void listEffects(Scene& scene, std::vector<std::string> effects) {
  scene.effects = std::move(effects);
  scene.effects_listed = true;
}

bool animationPlays(const Scene& scene) { return !scene.effects_listed || hasEffect(scene.effects, "animation"); }

bool hasEffect(const std::vector<std::string>& effects, const char* name) {
  return std::find(effects.begin(), effects.end(), name) != effects.end();
}

Camera cameraAt(const Scene& scene, double time_s) {
  Camera c = scene.camera;
  const auto& path = scene.camera_path;
  if (path.empty()) return c;
  if (time_s <= path.front().time_s) {
    c.eye = path.front().eye;
    c.target = path.front().target;
    return c;
  }
  for (size_t i = 1; i < path.size(); ++i)
    if (time_s <= path[i].time_s) {
      const float a = float((time_s - path[i - 1].time_s) / (path[i].time_s - path[i - 1].time_s));
      c.eye = glm::mix(path[i - 1].eye, path[i].eye, a);
      c.target = glm::mix(path[i - 1].target, path[i].target, a);
      return c;
    }
  c.eye = path.back().eye;
  c.target = path.back().target;
  return c;
}

}  // namespace boxcast
