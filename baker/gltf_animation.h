// glTF 2.0 animations read from the file itself, not through assimp: Debian's assimp 5.2.5 makes
// every sampler LINEAR (assimp issue #4890), takes a CUBICSPLINE key's value without its tangents,
// and keeps no STEP. The rig import (rig_import.h) takes the scene's nodes from assimp and the
// clips from here, so the two must agree on which node is which: matchGltfNodes finds out.
#pragma once

#include <string>
#include <vector>

#include "baker/gltf_document.h"
#include "core/rig.h"

struct aiNode;
struct aiScene;

namespace boxcast {

// How assimp 5.2.5 names a glTF node: its "name", or "nodes[i]" (its reader's id for node i)
// where it has none.
std::string assimpGltfNodeName(const GltfDocument& doc, size_t node);

// The assimp nodes that each glTF node became, found by walking both hierarchies together from the
// scene assimp imports ("scene", else scenes[0]): assimp takes a single root node as its root and
// puts several under a node "ROOT", children in the file's order. Every name on the way is checked
// against assimpGltfNodeName (InputError naming the file if assimp built something else). A node
// outside that scene has no assimp node; one reached twice (a child of two parents, which glTF
// forbids) has two.
std::vector<std::vector<const aiNode*>> matchGltfNodes(const GltfDocument& doc,
                                                       const aiScene& scene);

// One animation of the file, read before assimp sees the file: its channels with the glTF nodes
// they target.
struct GltfChannel {
  size_t node = 0;    // the glTF node
  std::string field;  // "animations[0].channels[2]", for errors found once the scene is known
  Channel channel;    // times in seconds as the file has them (not yet shifted to start at 0)
};

struct GltfAnimation {
  std::string name;  // empty where it has none
  std::vector<GltfChannel> channels;
};

// Every entry of animations[], in order, a channel per (node, path) with its sampler's times,
// values and interpolation. InputError naming the file and the field for any malformed sampler or
// channel: an accessor out of range or of the wrong type, times not increasing, an output count
// that does not match, a path glTF does not define, a target used twice in one animation. Read
// before assimp, which refuses some of these itself without naming the field, and trusts others.
std::vector<GltfAnimation> readGltfAnimations(const GltfDocument& doc);

// The rig node of each glTF node for bindGltfAnimations: kNoRigNode outside the scene assimp
// imported, kAmbiguousRigNode for a node reached twice.
inline constexpr int kNoRigNode = -1;
inline constexpr int kAmbiguousRigNode = -2;

// The animations as clips of the rig whose nodes are `rig_nodes`: InputError naming the field for
// a channel on a node outside the scene or reached twice, and for weights on a node without as many
// morph targets.
std::vector<Clip> bindGltfAnimations(const GltfDocument& doc, std::vector<GltfAnimation> animations,
                                     const std::vector<int>& rig_node_of_gltf_node,
                                     const std::vector<RigNode>& rig_nodes);

// A glTF node's morph weights before any animation: its own "weights", else its mesh's, else none
// (the caller pads with zeros).
std::vector<float> gltfDefaultWeights(const GltfDocument& doc, size_t node);

}  // namespace boxcast
