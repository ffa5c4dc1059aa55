// The rig import: assimp's scene (read and flattened by asset_import.h, as the static import reads
// it) made into core/rig.h's nodes, joints, influences and morph targets; clips from the source
// that reads them right for the format.
#include "baker/rig_import.h"

#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "baker/asset_import.h"
#include "baker/format_checks.h"
#include "baker/gltf_animation.h"
#include "baker/gltf_skin_check.h"
#include "baker/md2_frames.h"
#include "baker/mesh_loader.h"
#include "core/input_error.h"

namespace boxcast {
namespace fs = std::filesystem;
namespace {

// assimp's default when a file states no rate (its aiAnimation documentation).
constexpr double kAssimpDefaultTicksPerSecond = 25.0;
// A node transform is taken as translation * rotation * scale when rebuilding it from those three
// changes no entry by more than this, relative to its largest linear entry: float noise, not shear.
constexpr float kShearTolerance = 1e-4f;
// MD2 frames against assimp's reading of the first frame, relative to the model's size.
constexpr float kMd2MatchTolerance = 1e-5f;

glm::mat4 toGlm(const aiMatrix4x4& m) {
  return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4,
                   m.b4, m.c4, m.d4);
}

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// T * R * S from a node's matrix (a mirroring one gets negative scales and a proper rotation; a
// scale of 0, which exporters use to hide a node, keeps a rotation made up for its lost axes).
std::optional<Transform> decompose(const glm::mat4& m) {
  Transform t;
  t.translation = glm::vec3(m[3]);
  const glm::mat3 linear(m);
  glm::vec3 axis[3];
  int kept = 0, lost = -1, some = -1;
  for (int c = 0; c < 3; ++c) {
    t.scale[c] = glm::length(linear[c]);
    axis[c] = t.scale[c] > 0.0f ? linear[c] / t.scale[c] : glm::vec3(0.0f);
    if (t.scale[c] > 0.0f) {
      ++kept;
      some = c;
    } else {
      lost = c;
    }
  }
  if (kept == 3) {
    if (glm::determinant(linear) < 0.0f) {
      t.scale = -t.scale;
      for (glm::vec3& a : axis) a = -a;
    }
  } else if (kept == 2) {
    axis[lost] = glm::cross(axis[(lost + 1) % 3], axis[(lost + 2) % 3]);
  } else if (kept == 1) {
    const int c = some;
    const glm::vec3 other = std::abs(axis[c].x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    axis[(c + 1) % 3] = glm::normalize(glm::cross(other, axis[c]));
    axis[(c + 2) % 3] = glm::cross(axis[c], axis[(c + 1) % 3]);
  } else {
    axis[0] = {1, 0, 0};
    axis[1] = {0, 1, 0};
    axis[2] = {0, 0, 1};
  }
  t.rotation = glm::normalize(glm::quat_cast(glm::mat3(axis[0], axis[1], axis[2])));
  // The rotation and scale rebuilt: what they miss of the matrix is its shear.
  const glm::mat3 turned = glm::mat3_cast(t.rotation);
  const glm::mat3 rebuilt(turned[0] * t.scale.x, turned[1] * t.scale.y, turned[2] * t.scale.z);
  float largest = 0.0f, error = 0.0f;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      largest = std::max(largest, std::abs(m[c][r]));
      error = std::max(error, std::abs(rebuilt[c][r] - m[c][r]));
    }
  if (error > kShearTolerance * largest || m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f ||
      m[3][3] != 1.0f)
    return std::nullopt;
  return t;
}

bool isGltf(const fs::path& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".gltf" || ext == ".glb";
}

// What boxcast reads of a file itself, before assimp reads it: assimp's readers trust what the
// checks here refuse (md2_frames.h, gltf_animation.h).
struct ReadBeforeAssimp {
  std::optional<GltfDocument> gltf;
  std::vector<GltfAnimation> gltf_animations;
  std::optional<Md2Model> md2;
};

class RigBuilder {
 public:
  RigBuilder(AssetScene& asset, Rig& rig) : path_(asset.path()), scene_(asset.scene()), rig_(rig) {
    rig_.bind_mesh = flattenAssetScene(asset, MeshSpace::local, &placements_);
    rig_.model_from_root = assetRootTransform(path_, scene_);
    addNode(*scene_.mRootNode, -1);
  }

  void build(ReadBeforeAssimp first) {
    influences();
    morphTargets();
    if (first.gltf) {
      gltfClips(*first.gltf, std::move(first.gltf_animations));
    } else if (first.md2) {
      md2Clips(std::move(*first.md2));
    } else {
      for (unsigned a = 0; a < scene_.mNumAnimations; ++a)
        if (scene_.mAnimations[a]) rig_.clips.push_back(assimpClip(*scene_.mAnimations[a], a));
    }
  }

 private:
  // The flattener has already refused loops and missing children: a plain walk, parents first.
  void addNode(const aiNode& node, int parent) {
    const uint32_t index = uint32_t(rig_.nodes.size());
    RigNode& out = rig_.nodes.emplace_back();
    out.name = node.mName.C_Str();
    out.parent = parent;
    const glm::mat4 m = toGlm(node.mTransformation);
    const std::optional<Transform> rest = finite(m) ? decompose(m) : std::nullopt;
    if (!rest)
      throw InputError(
          path_, "node '" + out.name +
                     "': its transform is not a translation, rotation and scale (sheared or not "
                     "finite), which a rig cannot hold");
    out.rest = *rest;
    index_of_[&node] = index;
    by_name_.emplace(out.name, index);
    for (unsigned c = 0; c < node.mNumChildren; ++c) addNode(*node.mChildren[c], int(index));
  }

  // The one node called `name`: InputError for none and for several (which would it be?).
  uint32_t nodeNamed(const std::string& name, const std::string& who) const {
    const auto [begin, end] = by_name_.equal_range(name);
    const auto count = std::distance(begin, end);
    if (count == 0)
      throw InputError(path_, who + " names node '" + name + "', which the scene lacks");
    if (count > 1)
      throw InputError(path_, who + " names node '" + name + "', and " + std::to_string(count) +
                                  " nodes have that name: which is meant?");
    return begin->second;
  }

  uint32_t joint(uint32_t node, const glm::mat4& inverse_bind) {
    std::array<float, 17> key{};
    key[0] = float(node);
    for (int i = 0; i < 16; ++i) key[size_t(i) + 1] = inverse_bind[i / 4][i % 4];
    const auto [found, added] = joint_of_.emplace(key, uint32_t(rig_.joints.size()));
    if (added) rig_.joints.push_back({node, inverse_bind});
    return found->second;
  }

  void influences() {
    const size_t vertices = rig_.bind_mesh.positions.size();
    std::vector<std::vector<VertexInfluence>> per_vertex(vertices);
    std::vector<bool> weighed(vertices, false);
    for (const MeshPlacement& placed : placements_) {
      const aiMesh& mesh = *placed.mesh;
      const uint32_t node = index_of_.at(placed.node);
      const std::string name = "mesh '" + std::string(mesh.mName.C_Str()) + "'";
      for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone* bone = mesh.mBones[b];
        if (!bone) throw InputError(path_, name + ": bone " + std::to_string(b) + " is missing");
        const std::string who = name + "'s bone '" + std::string(bone->mName.C_Str()) + "'";
        const glm::mat4 inverse_bind = toGlm(bone->mOffsetMatrix);
        if (!finite(inverse_bind))
          throw InputError(path_, who + ": inverse bind matrix not finite");
        const uint32_t j = joint(nodeNamed(bone->mName.C_Str(), who), inverse_bind);
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
          const aiVertexWeight& weight = bone->mWeights[w];
          if (weight.mVertexId >= mesh.mNumVertices)
            throw InputError(path_, who + " weighs vertex " + std::to_string(weight.mVertexId) +
                                        " of " + std::to_string(mesh.mNumVertices));
          if (!std::isfinite(weight.mWeight) || weight.mWeight < 0.0f)
            throw InputError(path_, who + ": weight " + std::to_string(weight.mWeight) +
                                        " on vertex " + std::to_string(weight.mVertexId) +
                                        " (NaN or negative)");
          const uint32_t v = placed.first_vertex + weight.mVertexId;
          weighed[v] = true;
          if (weight.mWeight > 0.0f) per_vertex[v].push_back({j, weight.mWeight});
        }
      }
      // Vertices no bone weighs (all of an unskinned mesh's) follow the mesh's node.
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const uint32_t at = placed.first_vertex + v;
        if (!weighed[at]) per_vertex[at].push_back({joint(node, glm::mat4(1.0f)), 1.0f});
        if (per_vertex[at].empty())
          throw InputError(path_,
                           name + ": vertex " + std::to_string(v) + "'s bone weights sum to 0");
      }
    }
    rig_.influence_start.assign(1, 0);
    for (std::vector<VertexInfluence>& list : per_vertex) {
      double sum = 0.0;
      for (const VertexInfluence& i : list) sum += i.weight;
      for (VertexInfluence& i : list) rig_.influences.push_back({i.joint, float(i.weight / sum)});
      rig_.influence_start.push_back(uint32_t(rig_.influences.size()));
    }
  }

  void morphTargets() {
    const size_t vertices = rig_.bind_mesh.positions.size();
    std::map<std::pair<uint32_t, uint32_t>, size_t> target_of;  // (node, index) -> morph target
    for (const MeshPlacement& placed : placements_) {
      const aiMesh& mesh = *placed.mesh;
      const uint32_t node = index_of_.at(placed.node);
      for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
        const aiAnimMesh* target = mesh.mAnimMeshes[a];
        const std::string who =
            "mesh '" + std::string(mesh.mName.C_Str()) + "' morph target " + std::to_string(a);
        if (!target) throw InputError(path_, who + " is missing");
        if (target->mVertices && target->mNumVertices != mesh.mNumVertices)
          throw InputError(path_, who + " has " + std::to_string(target->mNumVertices) +
                                      " vertices, its mesh " + std::to_string(mesh.mNumVertices));
        const auto [found, added] =
            target_of.emplace(std::make_pair(node, a), rig_.morph_targets.size());
        if (added) {
          MorphTarget& made = rig_.morph_targets.emplace_back();
          made.name = target->mName.length ? target->mName.C_Str() : "target" + std::to_string(a);
          made.node = node;
          made.index = a;
          made.default_weight = target->mWeight;
          made.position_deltas.assign(vertices, glm::vec3(0.0f));
          rig_.nodes[node].morph_target_count =
              std::max(rig_.nodes[node].morph_target_count, a + 1);
        }
        MorphTarget& morph = rig_.morph_targets[found->second];
        if (!target->mVertices) continue;  // a target of normals only
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
          const aiVector3D d = target->mVertices[v] - mesh.mVertices[v];
          if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z))
            throw InputError(path_, who + ": vertex " + std::to_string(v) + " not finite");
          morph.position_deltas[placed.first_vertex + v] = glm::vec3(d.x, d.y, d.z);
        }
      }
    }
    for (const MorphTarget& m : rig_.morph_targets)
      if (!std::isfinite(m.default_weight))
        throw InputError(path_, "morph target '" + m.name + "': default weight not finite");
  }

  void gltfClips(const GltfDocument& doc, std::vector<GltfAnimation> animations) {
    if (animations.empty() && rig_.morph_targets.empty()) return;
    const std::vector<std::vector<const aiNode*>> matched = matchGltfNodes(doc, scene_);
    std::vector<int> rig_node_of(matched.size(), kNoRigNode);
    std::vector<int> gltf_node_of(rig_.nodes.size(), -1);
    for (size_t g = 0; g < matched.size(); ++g) {
      if (matched[g].size() > 1) rig_node_of[g] = kAmbiguousRigNode;
      for (const aiNode* node : matched[g]) {
        const uint32_t r = index_of_.at(node);
        if (matched[g].size() == 1) rig_node_of[g] = int(r);
        gltf_node_of[r] = int(g);
      }
    }
    // glTF's defaults: the node's own weights, else its mesh's (assimp reads the mesh's only).
    for (MorphTarget& m : rig_.morph_targets) {
      if (gltf_node_of[m.node] < 0) continue;
      const std::vector<float> weights = gltfDefaultWeights(doc, size_t(gltf_node_of[m.node]));
      m.default_weight = m.index < weights.size() ? weights[m.index] : 0.0f;
    }
    rig_.clips = bindGltfAnimations(doc, std::move(animations), rig_node_of, rig_.nodes);
  }

  void md2Clips(Md2Model model) {
    // The rig's keys replace the bind mesh's positions vertex for vertex: the first frame, as this
    // reads it, must be assimp's mesh.
    const std::vector<glm::vec3>& bind = rig_.bind_mesh.positions;
    const float size = glm::length(rig_.bind_mesh.bounds().size());
    bool same = placements_.size() == 1 && placements_[0].first_vertex == 0 &&
                model.frames[0].size() == bind.size();
    for (size_t v = 0; same && v < bind.size(); ++v)
      same = glm::length(model.frames[0][v] - bind[v]) <= kMd2MatchTolerance * size;
    if (!same)
      throw InputError(path_, "MD2 frames read here do not match assimp's mesh of the first frame");
    rig_.clips = boxcast::md2Clips(std::move(model));
  }

  // assimp's keys as a channel: seconds, increasing, finite.
  template <typename Key, typename Value>
  void addChannel(Clip& clip, uint32_t node, ChannelPath path, const Key* keys, unsigned count,
                  double ticks, const std::string& who, Value value) {
    if (count == 0) return;
    if (!keys) throw InputError(path_, who + ": keys missing");
    Channel& channel = clip.channels.emplace_back();
    channel.node = node;
    channel.path = path;
    channel.width = path == ChannelPath::kRotation ? 4 : 3;
    for (unsigned k = 0; k < count; ++k) {
      const float t = float(keys[k].mTime / ticks);
      if (!std::isfinite(t))
        throw InputError(path_, who + ": key " + std::to_string(k) + "'s time not finite");
      if (k > 0 && !(t > channel.times.back()))
        throw InputError(path_, who + ": key times not increasing (key " + std::to_string(k) + ")");
      channel.times.push_back(t);
      value(keys[k].mValue, channel.values);
    }
    for (float v : channel.values)
      if (!std::isfinite(v)) throw InputError(path_, who + ": a key value not finite");
  }

  Clip assimpClip(const aiAnimation& animation, unsigned index) {
    Clip clip;
    clip.name = animation.mName.C_Str();
    const std::string who =
        "clip " + std::to_string(index) + (clip.name.empty() ? "" : " '" + clip.name + "'");
    const double ticks =
        animation.mTicksPerSecond > 0.0 ? animation.mTicksPerSecond : kAssimpDefaultTicksPerSecond;
    if (!std::isfinite(ticks)) throw InputError(path_, who + ": ticks per second not finite");
    auto vec3 = [](const aiVector3D& v, std::vector<float>& out) {
      out.insert(out.end(), {v.x, v.y, v.z});
    };
    auto quat = [](const aiQuaternion& q, std::vector<float>& out) {
      out.insert(out.end(), {q.x, q.y, q.z, q.w});
    };
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      const aiNodeAnim* channel = animation.mChannels[c];
      if (!channel) throw InputError(path_, who + ": channel " + std::to_string(c) + " missing");
      const std::string name = channel->mNodeName.C_Str();
      const std::string of = who + "'s channel for '" + name + "'";
      const uint32_t node = nodeNamed(name, who + "'s channel " + std::to_string(c));
      addChannel(clip, node, ChannelPath::kTranslation, channel->mPositionKeys,
                 channel->mNumPositionKeys, ticks, of + " (translation)", vec3);
      addChannel(clip, node, ChannelPath::kRotation, channel->mRotationKeys,
                 channel->mNumRotationKeys, ticks, of + " (rotation)", quat);
      addChannel(clip, node, ChannelPath::kScale, channel->mScalingKeys, channel->mNumScalingKeys,
                 ticks, of + " (scale)", vec3);
    }
    for (unsigned c = 0; c < animation.mNumMorphMeshChannels; ++c) {
      const aiMeshMorphAnim* morph = animation.mMorphMeshChannels[c];
      if (!morph)
        throw InputError(path_, who + ": morph channel " + std::to_string(c) + " missing");
      const std::string of =
          who + "'s morph channel for '" + std::string(morph->mName.C_Str()) + "'";
      const uint32_t node = nodeNamed(morph->mName.C_Str(), of);
      const uint32_t width = rig_.nodes[node].morph_target_count;
      if (width == 0) throw InputError(path_, of + ": the node has no morph targets");
      Channel& channel = clip.channels.emplace_back();
      channel.node = node;
      channel.path = ChannelPath::kWeights;
      channel.width = width;
      for (unsigned k = 0; k < morph->mNumKeys; ++k) {
        const aiMeshMorphKey& key = morph->mKeys[k];
        const float t = float(key.mTime / ticks);
        if (!std::isfinite(t) || (k > 0 && !(t > channel.times.back())))
          throw InputError(path_,
                           of + ": key times not increasing (key " + std::to_string(k) + ")");
        channel.times.push_back(t);
        channel.values.resize(channel.values.size() + width, 0.0f);
        for (unsigned i = 0; i < key.mNumValuesAndWeights; ++i) {
          if (key.mValues[i] >= width || !std::isfinite(key.mWeights[i]))
            throw InputError(path_, of + ": key " + std::to_string(k) + " weighs target " +
                                        std::to_string(key.mValues[i]) + " of " +
                                        std::to_string(width));
          channel.values[channel.values.size() - width + key.mValues[i]] = float(key.mWeights[i]);
        }
      }
      if (channel.times.empty()) clip.channels.pop_back();
    }
    if (animation.mNumMeshChannels > 0)
      warnAboutMesh("boxcast: WARNING: " + path_.string() + ": " + who + ": " +
                    std::to_string(animation.mNumMeshChannels) +
                    " vertex-animation channel(s) not read");
    return clip;
  }

  const fs::path& path_;
  const aiScene& scene_;
  Rig& rig_;
  std::vector<MeshPlacement> placements_;
  std::map<const aiNode*, uint32_t> index_of_;
  std::multimap<std::string, uint32_t> by_name_;
  std::map<std::array<float, 17>, uint32_t> joint_of_;
};

// Every clip starts at 0 and has a name of its own (rig_import.h gives the rules).
void finishClips(const fs::path& path, std::vector<Clip>& clips) {
  std::map<std::string, int> uses;
  for (size_t k = 0; k < clips.size(); ++k) {
    Clip& clip = clips[k];
    double first = INFINITY, last = -INFINITY;
    for (const Channel& c : clip.channels) {
      first = std::min(first, double(c.times.front()));
      last = std::max(last, double(c.times.back()));
    }
    if (!clip.vertex_keys.times.empty()) {
      first = std::min(first, double(clip.vertex_keys.times.front()));
      last = std::max(last, double(clip.vertex_keys.times.back()));
    }
    if (first > last) first = last = 0.0;  // a clip without keys: a still rest pose
    for (Channel& c : clip.channels)
      for (float& t : c.times) t = float(t - first);
    for (float& t : clip.vertex_keys.times) t = float(t - first);
    clip.duration_s = last - first;
    if (clip.name.empty()) clip.name = "clip" + std::to_string(k);
    const std::string asked = clip.name;
    while (uses[clip.name]++ > 0) clip.name = asked + "_" + std::to_string(uses[asked]);
    if (clip.name != asked)
      warnAboutMesh("boxcast: WARNING: " + path.string() + ": a second clip named '" + asked +
                    "' is called '" + clip.name + "'");
  }
}

ReadBeforeAssimp readBeforeAssimp(const fs::path& path, bool strict) {
  ReadBeforeAssimp first;
  if (isGltf(path)) {
    try {
      first.gltf.emplace(path);
      first.gltf_animations = readGltfAnimations(*first.gltf);
      checkGltfSkinWeights(*first.gltf, strict);
    } catch (const nlohmann::json::exception& e) {
      // A member of a type the reader does not check for: still the file's fault.
      throw InputError(path, std::string("malformed glTF: ") + e.what());
    }
  } else if (lowerExtension(path) == ".md2") {
    first.md2 = readMd2(path);
  }
  return first;
}

Rig buildRig(AssetScene& asset, ReadBeforeAssimp first) {
  Rig rig;
  RigBuilder builder(asset, rig);
  builder.build(std::move(first));
  asset.sayRepairs();
  finishClips(asset.path(), rig.clips);
  return rig;
}

}  // namespace

Rig importRig(AssetScene& asset) {
  return buildRig(asset, readBeforeAssimp(asset.path(), asset.strict()));
}

Rig importRig(const fs::path& path, bool strict) {
  // The file's own fields are checked before assimp reads it, so that the error names the field.
  ReadBeforeAssimp first = readBeforeAssimp(path, strict);
  AssetScene asset(path, strict);
  return buildRig(asset, std::move(first));
}

}  // namespace boxcast
