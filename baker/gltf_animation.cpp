// glTF 2.0's animations (specification section 3.11): samplers of input times and output values,
// and channels that point a sampler at a node's translation, rotation, scale or morph weights.
#include "baker/gltf_animation.h"

#include <assimp/scene.h>

#include <cmath>
#include <set>
#include <utility>

namespace boxcast {
using nlohmann::json;
namespace {

// Deeper than this, the walk refuses (a loop that assimp let through).
constexpr int kMaxNodeDepth = 256;

std::string indexed(const char* array, size_t index) {
  return std::string(array) + "[" + std::to_string(index) + "]";
}

class NodeMatcher {
 public:
  NodeMatcher(const GltfDocument& doc, std::vector<std::vector<const aiNode*>>& out)
      : doc_(doc), nodes_(gltfArray(doc, doc.json(), "nodes", "nodes")), out_(out) {}

  void walk(const json& reference, const std::string& field, const aiNode& node, int depth) {
    const size_t g = gltfIndex(doc_, reference, nodes_.size(), field, "node");
    const std::string here = indexed("nodes", g);
    if (depth > kMaxNodeDepth)
      doc_.fail(here, "nested deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    const std::string expected = assimpGltfNodeName(doc_, g);
    if (expected != node.mName.C_Str())
      doc_.fail(here, "assimp named it '" + std::string(node.mName.C_Str()) + "', not '" +
                          expected +
                          "': its nodes cannot be matched to the file's for the animations");
    out_[g].push_back(&node);
    const json& children = gltfArray(doc_, nodes_[g], "children", here + ".children");
    if (children.size() != node.mNumChildren)
      doc_.fail(here + ".children", std::to_string(children.size()) +
                                        " children, assimp's node has " +
                                        std::to_string(node.mNumChildren));
    for (size_t c = 0; c < children.size(); ++c)
      walk(children[c], here + ".children[" + std::to_string(c) + "]", *node.mChildren[c],
           depth + 1);
  }

 private:
  const GltfDocument& doc_;
  const json& nodes_;
  std::vector<std::vector<const aiNode*>>& out_;
};

ChannelPath pathNamed(const GltfDocument& doc, const json& value, const std::string& field) {
  const std::string path = value.is_string() ? value.get<std::string>() : "";
  if (path == "translation") return ChannelPath::kTranslation;
  if (path == "rotation") return ChannelPath::kRotation;
  if (path == "scale") return ChannelPath::kScale;
  if (path == "weights") return ChannelPath::kWeights;
  doc.fail(field, "'" + (value.is_string() ? path : value.dump()) +
                      "' is not translation, rotation, scale or weights");
}

Interpolation interpolationNamed(const GltfDocument& doc, const json& sampler,
                                 const std::string& field) {
  const json& value = gltfMember(sampler, "interpolation");
  if (value.is_null()) return Interpolation::kLinear;
  const std::string name = value.is_string() ? value.get<std::string>() : value.dump();
  if (name == "LINEAR") return Interpolation::kLinear;
  if (name == "STEP") return Interpolation::kStep;
  if (name == "CUBICSPLINE") return Interpolation::kCubicSpline;
  doc.fail(field, "'" + name + "' is not LINEAR, STEP or CUBICSPLINE");
}

// The channel's keys from its sampler: times strictly increasing, and as many values as the
// interpolation needs per key.
void readSampler(const GltfDocument& doc, const json& sampler, const std::string& field,
                 Channel& channel) {
  if (!sampler.is_object()) doc.fail(field, "not an object");
  channel.interpolation = interpolationNamed(doc, sampler, field + ".interpolation");
  const std::vector<float> times = doc.readFloats(gltfMember(sampler, "input"), field + ".input",
                                                  {"SCALAR", Components::floats});
  for (size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      doc.fail(field + ".input", "times not increasing (key " + std::to_string(k) + " at " +
                                     std::to_string(times[k]) + " s after " +
                                     std::to_string(times[k - 1]) + " s)");
  AccessorRule rule;
  switch (channel.path) {
    case ChannelPath::kTranslation:
    case ChannelPath::kScale:
      rule = {"VEC3", Components::floats};
      break;
    case ChannelPath::kRotation:
      rule = {"VEC4", Components::floats_or_normalized};
      break;
    case ChannelPath::kWeights:
      rule = {"SCALAR", Components::floats_or_normalized};
      break;
  }
  std::vector<float> values =
      doc.readFloats(gltfMember(sampler, "output"), field + ".output", rule);
  const size_t parts = channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
  // A weights channel is as wide as its node has morph targets, which only the scene knows
  // (bindGltfAnimations checks it): here, as wide as its values make it.
  if (channel.path == ChannelPath::kWeights)
    channel.width = uint32_t(values.size() / (times.size() * parts));
  const size_t per_key = channel.width * parts;
  if (values.size() != times.size() * per_key)
    doc.fail(
        field + ".output",
        std::to_string(values.size()) + " floats for " + std::to_string(times.size()) +
            " keys of " + std::to_string(per_key) + " (width " + std::to_string(channel.width) +
            (channel.interpolation == Interpolation::kCubicSpline ? ", cubic spline" : "") + ")");
  channel.times = times;
  channel.values = std::move(values);
}

}  // namespace

std::string assimpGltfNodeName(const GltfDocument& doc, size_t node) {
  const json& nodes = gltfArray(doc, doc.json(), "nodes", "nodes");
  const json& name =
      node < nodes.size() && nodes[node].is_object() ? gltfMember(nodes[node], "name") : json();
  if (name.is_string() && !name.get<std::string>().empty()) return name.get<std::string>();
  return indexed("nodes", node);
}

std::vector<std::vector<const aiNode*>> matchGltfNodes(const GltfDocument& doc,
                                                       const aiScene& scene) {
  const json& nodes = gltfArray(doc, doc.json(), "nodes", "nodes");
  std::vector<std::vector<const aiNode*>> out(nodes.size());
  const json& scenes = gltfArray(doc, doc.json(), "scenes", "scenes");
  if (scenes.empty() || !scene.mRootNode) return out;
  const json& chosen = gltfMember(doc.json(), "scene");
  const size_t s = chosen.is_null() ? 0 : gltfIndex(doc, chosen, scenes.size(), "scene", "scene");
  const std::string field = indexed("scenes", s) + ".nodes";
  const json& roots =
      scenes[s].is_object() ? gltfArray(doc, scenes[s], "nodes", field) : json::array();
  NodeMatcher matcher(doc, out);
  const aiNode& root = *scene.mRootNode;
  if (roots.size() == 1) {
    matcher.walk(roots[0], field + "[0]", root, 0);
  } else if (roots.size() > 1) {
    if (std::string(root.mName.C_Str()) != "ROOT" || root.mNumChildren != roots.size())
      doc.fail(field, std::to_string(roots.size()) + " root nodes, which assimp's root '" +
                          root.mName.C_Str() + "' does not hold as its children");
    for (size_t r = 0; r < roots.size(); ++r)
      matcher.walk(roots[r], field + "[" + std::to_string(r) + "]", *root.mChildren[r], 1);
  }
  return out;
}

std::vector<GltfAnimation> readGltfAnimations(const GltfDocument& doc) {
  const json& animations = gltfArray(doc, doc.json(), "animations", "animations");
  const size_t node_count = gltfArray(doc, doc.json(), "nodes", "nodes").size();
  std::vector<GltfAnimation> out;
  for (size_t a = 0; a < animations.size(); ++a) {
    const std::string here = indexed("animations", a);
    const json& animation = animations[a];
    if (!animation.is_object()) doc.fail(here, "not an object");
    GltfAnimation& read = out.emplace_back();
    const json& name = gltfMember(animation, "name");
    if (name.is_string()) read.name = name.get<std::string>();
    const json& samplers = gltfArray(doc, animation, "samplers", here + ".samplers");
    const json& channels = gltfArray(doc, animation, "channels", here + ".channels");
    std::set<std::pair<size_t, ChannelPath>> targets;
    for (size_t c = 0; c < channels.size(); ++c) {
      const std::string field = here + ".channels[" + std::to_string(c) + "]";
      const json& channel = channels[c];
      if (!channel.is_object()) doc.fail(field, "not an object");
      const size_t s = gltfIndex(doc, gltfMember(channel, "sampler"), samplers.size(),
                                 field + ".sampler", "sampler");
      const json& target = gltfMember(channel, "target");
      if (!target.is_object()) doc.fail(field + ".target", "missing or not an object");
      // Without a node, a channel targets what an extension names (KHR_animation_pointer): not
      // a node's transform, nothing for a rig.
      if (!target.contains("node")) continue;
      GltfChannel& made = read.channels.emplace_back();
      made.field = field;
      made.node = gltfIndex(doc, target["node"], node_count, field + ".target.node", "node");
      made.channel.path = pathNamed(doc, gltfMember(target, "path"), field + ".target.path");
      if (!targets.insert({made.node, made.channel.path}).second)
        doc.fail(field + ".target",
                 "node " + std::to_string(made.node) + "'s " +
                     gltfMember(target, "path").get<std::string>() +
                     " is the target of an earlier channel of this animation too");
      made.channel.width = made.channel.path == ChannelPath::kRotation ? 4 : 3;
      readSampler(doc, samplers[s], here + ".samplers[" + std::to_string(s) + "]", made.channel);
    }
  }
  return out;
}

std::vector<Clip> bindGltfAnimations(const GltfDocument& doc, std::vector<GltfAnimation> animations,
                                     const std::vector<int>& rig_node_of_gltf_node,
                                     const std::vector<RigNode>& rig_nodes) {
  std::vector<Clip> clips;
  for (GltfAnimation& animation : animations) {
    Clip& clip = clips.emplace_back();
    clip.name = animation.name;
    for (GltfChannel& read : animation.channels) {
      const std::string g = std::to_string(read.node);
      const int rig_node =
          read.node < rig_node_of_gltf_node.size() ? rig_node_of_gltf_node[read.node] : kNoRigNode;
      if (rig_node == kNoRigNode)
        doc.fail(read.field + ".target.node", "node " + g + " is not in the scene assimp imports");
      if (rig_node == kAmbiguousRigNode)
        doc.fail(read.field + ".target.node",
                 "node " + g +
                     " is the child of more than one node (glTF forbids it): which is animated?");
      if (read.channel.path == ChannelPath::kWeights) {
        const uint32_t targets = rig_nodes[size_t(rig_node)].morph_target_count;
        if (targets == 0)
          doc.fail(read.field + ".target", "weights of node " + g + ", which has no morph targets");
        if (read.channel.width != targets)
          doc.fail(read.field + ".target", std::to_string(read.channel.width) +
                                               " weights a key for node " + g + "'s " +
                                               std::to_string(targets) + " morph targets");
      }
      read.channel.node = uint32_t(rig_node);
      clip.channels.push_back(std::move(read.channel));
    }
  }
  return clips;
}

std::vector<float> gltfDefaultWeights(const GltfDocument& doc, size_t node) {
  const json& nodes = gltfArray(doc, doc.json(), "nodes", "nodes");
  if (node >= nodes.size() || !nodes[node].is_object()) return {};
  auto numbers = [&](const json& object, const std::string& field) {
    std::vector<float> out;
    for (const json& w : gltfArray(doc, object, "weights", field)) {
      if (!w.is_number() || !std::isfinite(w.get<double>())) doc.fail(field, "not a finite number");
      out.push_back(w.get<float>());
    }
    return out;
  };
  const std::string here = indexed("nodes", node);
  if (nodes[node].contains("weights")) return numbers(nodes[node], here + ".weights");
  const json& mesh = gltfMember(nodes[node], "mesh");
  const json& meshes = gltfArray(doc, doc.json(), "meshes", "meshes");
  if (mesh.is_null()) return {};
  const size_t m = gltfIndex(doc, mesh, meshes.size(), here + ".mesh", "mesh");
  return meshes[m].is_object() ? numbers(meshes[m], indexed("meshes", m) + ".weights")
                               : std::vector<float>{};
}

}  // namespace boxcast
