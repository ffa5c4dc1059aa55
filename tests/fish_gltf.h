// A skinned fish written as glTF 2.0, and its pose worked out here from the keys it was written
// with: the right answer for a rig import (and for a bake of its frames) that does not come from
// the code under test. The fish is a box along +X cut into segments, one joint per segment,
// each ring of the box weighted to the (up to four) joints nearest it; its clips use all three of
// glTF's interpolations. Tests may change the document before writing it (GltfFile), to make it
// malformed on purpose.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace boxcast::test {

// One sampler and the channel that reads it, as the file holds them.
struct FishTrack {
  int joint = 0;
  std::string path;           // "translation", "rotation" or "scale"
  std::string interpolation;  // "LINEAR", "STEP" or "CUBICSPLINE"
  std::vector<float> times;   // seconds, as written (a clip need not start at 0)
  std::vector<float>
      values;  // glTF's layout: a value per key, (in-tangent, value, out-tangent) for CUBICSPLINE

  int width() const { return path == "rotation" ? 4 : 3; }
};

struct FishClip {
  std::string name;
  std::vector<FishTrack> tracks;

  double start() const {
    double t = INFINITY;
    for (const FishTrack& track : tracks) t = std::min(t, double(track.times.front()));
    return t;
  }
  double duration() const {
    double t = -INFINITY;
    for (const FishTrack& track : tracks) t = std::max(t, double(track.times.back()));
    return t - start();
  }
};

struct Fish {
  int joints = 5;
  float segment = 0.4f;  // metres along +X per joint
  float half_height = 0.12f, half_width = 0.06f;
  std::vector<FishClip> clips;

  int rings() const { return joints + 1; }

  // Four corners per ring, ring r at x = r * segment: (y, z) = (-h, -w), (h, -w), (h, w), (-h, w).
  std::vector<glm::vec3> positions() const {
    std::vector<glm::vec3> out;
    for (int r = 0; r < rings(); ++r) {
      const float x = float(r) * segment;
      out.insert(out.end(), {{x, -half_height, -half_width},
                             {x, half_height, -half_width},
                             {x, half_height, half_width},
                             {x, -half_height, half_width}});
    }
    return out;
  }

  // The box's sides between rings and its two end caps, counter-clockwise seen from outside.
  std::vector<uint16_t> indices() const {
    std::vector<uint16_t> out;
    auto quad = [&](int a, int b, int c, int d) {
      out.insert(out.end(),
                 {uint16_t(a), uint16_t(b), uint16_t(c), uint16_t(a), uint16_t(c), uint16_t(d)});
    };
    for (int r = 0; r < joints; ++r)
      for (int k = 0; k < 4; ++k) {
        const int a = 4 * r + k, b = 4 * r + (k + 1) % 4;
        quad(a, b, b + 4, a + 4);
      }
    quad(0, 3, 2, 1);
    const int last = 4 * joints;
    quad(last, last + 1, last + 2, last + 3);
    return out;
  }

  // Ring r's joints and weights: joint j weighs 2 - |r - (j + 0.5)| (the joints whose segment
  // centre lies within two segments), normalized; at most four.
  std::vector<std::pair<int, float>> weights(int ring) const {
    std::vector<std::pair<int, float>> out;
    float sum = 0.0f;
    for (int j = 0; j < joints; ++j) {
      const float w = 2.0f - std::abs(float(ring) - (float(j) + 0.5f));
      if (w > 0.0f) {
        out.emplace_back(j, w);
        sum += w;
      }
    }
    for (auto& [joint, w] : out) w /= sum;
    return out;
  }

  // Joint j's rest: joint 0 at the origin, each next one a segment further along +X.
  glm::vec3 restTranslation(int joint) const {
    return glm::vec3(joint == 0 ? 0.0f : segment, 0.0f, 0.0f);
  }
};

inline glm::quat fishYaw(float radians) {
  return glm::angleAxis(radians, glm::vec3(0.0f, 1.0f, 0.0f));
}
inline glm::quat fishRoll(float radians) {
  return glm::angleAxis(radians, glm::vec3(0.0f, 0.0f, 1.0f));
}

inline void appendQuat(std::vector<float>& out, const glm::quat& q) {
  out.insert(out.end(), {q.x, q.y, q.z, q.w});
}

// "swim": every joint yaws in a travelling wave (LINEAR), and joint 0 hops up halfway (STEP).
// "dart": keyed from 0.5 s on (the import starts it at 0): joint 0 lunges forward and the last
// joint rolls (both CUBICSPLINE, tangents in units per second).
inline Fish swimmingFish(int joints = 5) {
  Fish fish;
  fish.joints = joints;
  FishClip swim{"swim", {}};
  for (int j = 0; j < joints; ++j) {
    FishTrack yaw{j, "rotation", "LINEAR", {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}, {}};
    for (float t : yaw.times)
      appendQuat(yaw.values, fishYaw(0.35f * std::sin(6.2831853f * t - 0.8f * float(j))));
    swim.tracks.push_back(yaw);
  }
  swim.tracks.push_back(
      {0, "translation", "STEP", {0.0f, 0.5f}, {0.0f, 0.0f, 0.0f, 0.0f, 0.05f, 0.0f}});
  fish.clips.push_back(swim);

  FishClip dart{"dart", {}};
  dart.tracks.push_back({0,
                         "translation",
                         "CUBICSPLINE",
                         {0.5f, 0.9f, 1.5f},
                         {0.0f, 0.0f, 0.0f, 0.0f, 0.0f,  0.0f, 1.0f, 0.0f,  0.0f,  //
                          0.5f, 0.2f, 0.0f, 0.3f, 0.05f, 0.0f, 0.5f, -0.1f, 0.0f,  //
                          0.2f, 0.0f, 0.0f, 0.6f, 0.0f,  0.0f, 0.0f, 0.0f,  0.0f}});
  FishTrack roll{joints - 1, "rotation", "CUBICSPLINE", {0.5f, 1.0f, 1.5f}, {}};
  const float angles[3] = {0.0f, 0.6f, -0.2f};
  for (float a : angles) {
    // Tangents: the roll's rate (about 1 rad/s) as a quaternion derivative, half the angle rate.
    const glm::quat q = fishRoll(a), rate = glm::quat(0.0f, 0.0f, 0.0f, 0.5f) * q;
    appendQuat(roll.values, rate);
    appendQuat(roll.values, q);
    appendQuat(roll.values, rate);
  }
  dart.tracks.push_back(roll);
  fish.clips.push_back(dart);
  return fish;
}

// A glTF document and its one buffer, open to change before it is written.
struct GltfFile {
  nlohmann::json json;
  std::vector<uint8_t> bin;

  // Appends `bytes` (4-byte aligned) as a new bufferView; its index.
  int addView(const void* bytes, size_t size) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.resize(offset + size);
    std::memcpy(bin.data() + offset, bytes, size);
    json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    json["buffers"][0]["byteLength"] = bin.size();
    return int(json["bufferViews"].size() - 1);
  }
  // Appends an accessor of `count` elements of `type` over a new view of `values`; its index.
  template <typename T>
  int addAccessor(const std::vector<T>& values, int component_type, const char* type,
                  size_t count) {
    const int view = addView(values.data(), values.size() * sizeof(T));
    json["accessors"].push_back({{"bufferView", view},
                                 {"componentType", component_type},
                                 {"count", count},
                                 {"type", type}});
    return int(json["accessors"].size() - 1);
  }
  int addFloats(const std::vector<float>& values, const char* type, size_t width) {
    return addAccessor(values, 5126, type, values.size() / width);
  }
};

enum class GltfContainer { gltf_with_bin, gltf_embedded, glb };

// JOINTS_0 and WEIGHTS_0 as fishGltf writes them: four of each per vertex, unused ones 0.
inline void fishSkin(const Fish& fish, std::vector<uint16_t>& joints, std::vector<float>& weights) {
  for (int r = 0; r < fish.rings(); ++r) {
    std::vector<std::pair<int, float>> w = fish.weights(r);
    w.resize(4, {0, 0.0f});
    for (int corner = 0; corner < 4; ++corner)
      for (const auto& [joint, weight] : w) {
        joints.push_back(uint16_t(joint));
        weights.push_back(weight);
      }
  }
}

// Nodes: 0 "fish" (the mesh and its skin), its child 1 "joint0", then each "joint<j>" the child
// of the one before. Each joint's inverse bind is the inverse of its rest transform to the root,
// so the rest pose is the bind mesh.
inline GltfFile fishGltf(const Fish& fish) {
  GltfFile file;
  nlohmann::json& j = file.json;
  j["asset"] = {{"version", "2.0"}, {"generator", "boxcast tests/fish_gltf.h"}};
  j["buffers"] = nlohmann::json::array({nlohmann::json{{"byteLength", 0}}});
  j["bufferViews"] = nlohmann::json::array();
  j["accessors"] = nlohmann::json::array();
  std::vector<float> positions;
  for (const glm::vec3& p : fish.positions()) positions.insert(positions.end(), {p.x, p.y, p.z});
  const int position = file.addFloats(positions, "VEC3", 3);
  j["accessors"][position]["min"] = {0.0f, -fish.half_height, -fish.half_width};
  j["accessors"][position]["max"] = {float(fish.joints) * fish.segment, fish.half_height,
                                     fish.half_width};
  const std::vector<uint16_t> indices = fish.indices();
  const int index = file.addAccessor(indices, 5123, "SCALAR", indices.size());
  std::vector<uint16_t> joint_ids;
  std::vector<float> weights;
  fishSkin(fish, joint_ids, weights);
  const int joints_accessor = file.addAccessor(joint_ids, 5123, "VEC4", joint_ids.size() / 4);
  const int weights_accessor = file.addFloats(weights, "VEC4", 4);
  std::vector<float> inverse_binds;
  for (int joint = 0; joint < fish.joints; ++joint) {
    const glm::mat4 m =
        glm::translate(glm::mat4(1.0f), glm::vec3(-float(joint) * fish.segment, 0.0f, 0.0f));
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) inverse_binds.push_back(m[c][r]);
  }
  const int ibm = file.addFloats(inverse_binds, "MAT4", 16);
  using Json = nlohmann::json;
  const Json attributes = {
      {"POSITION", position}, {"JOINTS_0", joints_accessor}, {"WEIGHTS_0", weights_accessor}};
  const Json primitive = {{"attributes", attributes}, {"indices", index}};
  j["meshes"] = Json::array({Json{{"name", "fish"}, {"primitives", Json::array({primitive})}}});
  Json skin_joints = Json::array();
  j["nodes"] = Json::array(
      {Json{{"name", "fish"}, {"mesh", 0}, {"skin", 0}, {"children", Json::array({1})}}});
  for (int joint = 0; joint < fish.joints; ++joint) {
    const glm::vec3 t = fish.restTranslation(joint);
    Json node = {{"name", "joint" + std::to_string(joint)},
                 {"translation", Json::array({t.x, t.y, t.z})}};
    if (joint + 1 < fish.joints) node["children"] = Json::array({joint + 2});
    j["nodes"].push_back(node);
    skin_joints.push_back(joint + 1);
  }
  j["skins"] = Json::array({Json{{"joints", skin_joints}, {"inverseBindMatrices", ibm}}});
  j["scenes"] = Json::array({Json{{"nodes", Json::array({0})}}});
  j["scene"] = 0;

  j["animations"] = Json::array();
  for (const FishClip& clip : fish.clips) {
    Json animation = {
        {"name", clip.name}, {"samplers", Json::array()}, {"channels", Json::array()}};
    for (const FishTrack& track : clip.tracks) {
      const int input = file.addFloats(track.times, "SCALAR", 1);
      const int output =
          file.addFloats(track.values, track.width() == 4 ? "VEC4" : "VEC3", size_t(track.width()));
      const Json target = {{"node", track.joint + 1}, {"path", track.path}};
      animation["channels"].push_back(
          Json{{"sampler", animation["samplers"].size()}, {"target", target}});
      animation["samplers"].push_back(
          Json{{"input", input}, {"output", output}, {"interpolation", track.interpolation}});
    }
    j["animations"].push_back(animation);
  }
  return file;
}

inline std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 |
                       (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
    out += alphabet[n >> 18 & 63];
    out += alphabet[n >> 12 & 63];
    out += i + 1 < bytes.size() ? alphabet[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[n & 63] : '=';
  }
  return out;
}

// Writes `file` to `path` (.gltf or .glb as `container` says; a .bin beside it for gltf_with_bin).
inline void writeGltf(GltfFile file, const std::filesystem::path& path, GltfContainer container) {
  nlohmann::json& buffer = file.json["buffers"][0];
  if (container == GltfContainer::gltf_with_bin) {
    const std::filesystem::path bin = std::filesystem::path(path).replace_extension(".bin");
    buffer["uri"] = bin.filename().string();
    std::ofstream(bin, std::ios::binary)
        .write(reinterpret_cast<const char*>(file.bin.data()), std::streamsize(file.bin.size()));
  } else if (container == GltfContainer::gltf_embedded) {
    buffer["uri"] = "data:application/octet-stream;base64," + base64(file.bin);
  }
  std::ofstream out(path, std::ios::binary);
  if (container != GltfContainer::glb) {
    out << file.json.dump(1);
    return;
  }
  std::string text = file.json.dump();
  while (text.size() % 4) text += ' ';
  std::vector<uint8_t> bin = file.bin;
  while (bin.size() % 4) bin.push_back(0);
  auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  u32(uint32_t(text.size()));
  u32(0x4E4F534A);  // "JSON"
  out.write(text.data(), std::streamsize(text.size()));
  u32(uint32_t(bin.size()));
  u32(0x004E4942);  // "BIN"
  out.write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
}

// A track's value at file time `t`, by the glTF 2.0 specification's formulas written out here:
// STEP holds the key before; LINEAR lerps (rotations slerp); CUBICSPLINE is Appendix C's Hermite
// spline, rotations normalized after it. Clamped to the first and last keys.
inline std::vector<float> fishTrackValue(const FishTrack& track, double t) {
  const size_t w = size_t(track.width()), n = track.times.size();
  const bool cubic = track.interpolation == "CUBICSPLINE";
  auto value = [&](size_t k, size_t part) {  // part: 0 in-tangent, 1 value, 2 out-tangent
    const float* p = track.values.data() + (cubic ? (3 * k + part) * w : k * w);
    return std::vector<float>(p, p + w);
  };
  if (t <= track.times.front()) return value(0, 1);
  if (t >= track.times.back()) return value(n - 1, 1);
  size_t k = 0;
  while (track.times[k + 1] <= t) ++k;
  const double t0 = track.times[k], t1 = track.times[k + 1], td = t1 - t0, s = (t - t0) / td;
  if (track.interpolation == "STEP") return value(k, 1);
  std::vector<float> out(w);
  if (!cubic) {
    const std::vector<float> a = value(k, 1), b = value(k + 1, 1);
    if (w == 4) {
      const glm::quat q = glm::slerp(glm::quat(a[3], a[0], a[1], a[2]),
                                     glm::quat(b[3], b[0], b[1], b[2]), float(s));
      return {q.x, q.y, q.z, q.w};
    }
    for (size_t i = 0; i < w; ++i) out[i] = float(a[i] + (b[i] - a[i]) * s);
    return out;
  }
  const std::vector<float> v0 = value(k, 1), b0 = value(k, 2), v1 = value(k + 1, 1),
                           a1 = value(k + 1, 0);
  const double s2 = s * s, s3 = s2 * s;
  for (size_t i = 0; i < w; ++i)
    out[i] = float((2 * s3 - 3 * s2 + 1) * v0[i] + td * (s3 - 2 * s2 + s) * b0[i] +
                   (-2 * s3 + 3 * s2) * v1[i] + td * (s3 - s2) * a1[i]);
  if (w == 4) {
    const glm::quat q = glm::normalize(glm::quat(out[3], out[0], out[1], out[2]));
    return {q.x, q.y, q.z, q.w};
  }
  return out;
}

// The fish's vertices (fish.positions() order) posed by clip `clip` at `clip_time` seconds from
// the clip's first key: each joint's local transform from its tracks (its rest where it has
// none), chained down the joints, and linear blend skinning with the weights written.
inline std::vector<glm::vec3> fishPosedPositions(const Fish& fish, int clip, double clip_time) {
  const FishClip& c = fish.clips[size_t(clip)];
  const double t = c.start() + clip_time;
  std::vector<glm::mat4> globals(size_t(fish.joints));
  for (int joint = 0; joint < fish.joints; ++joint) {
    glm::vec3 translation = fish.restTranslation(joint), scale(1.0f);
    glm::quat rotation(1.0f, 0.0f, 0.0f, 0.0f);
    for (const FishTrack& track : c.tracks) {
      if (track.joint != joint) continue;
      const std::vector<float> v = fishTrackValue(track, t);
      if (track.path == "translation") translation = glm::vec3(v[0], v[1], v[2]);
      if (track.path == "scale") scale = glm::vec3(v[0], v[1], v[2]);
      if (track.path == "rotation") rotation = glm::quat(v[3], v[0], v[1], v[2]);
    }
    const glm::mat4 local = glm::translate(glm::mat4(1.0f), translation) *
                            glm::mat4_cast(rotation) * glm::scale(glm::mat4(1.0f), scale);
    globals[size_t(joint)] = joint == 0 ? local : globals[size_t(joint - 1)] * local;
  }
  std::vector<glm::vec3> out;
  const std::vector<glm::vec3> bind = fish.positions();
  for (size_t v = 0; v < bind.size(); ++v) {
    glm::vec3 posed(0.0f);
    // A joint's inverse bind undoes its rest offset along +X (fishGltf writes exactly that).
    for (const auto& [joint, w] : fish.weights(int(v / 4))) {
      const glm::vec4 at_joint(bind[v] - glm::vec3(float(joint) * fish.segment, 0.0f, 0.0f), 1.0f);
      posed += w * glm::vec3(globals[size_t(joint)] * at_joint);
    }
    out.push_back(posed);
  }
  return out;
}

}  // namespace boxcast::test
