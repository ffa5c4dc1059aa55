// A rigged asset as the pose evaluator sees it: a node hierarchy with rest transforms, one bind
// mesh whose vertices follow joints (skinning, any number of weights per vertex), morph targets
// driven by a node's weights, and named clips of keyframed channels or keyed whole-mesh vertices.
//
// Posing runs in three steps, so that a crossfade blends the clips' poses before anything is
// skinned (what an engine does, and what the ground truth of a fade must be):
//   samplePose (per clip, local transforms) -> blendPoses (optional) -> posedPositions (skinning).
//
// Convention (glTF's, which assimp's bone offsets follow for every format): a vertex's posed
// position is  model_from_root * sum_j w_j * global(joint_j) * inverse_bind_j * p,  with p the bind
// mesh's position and global() the node's transform up the hierarchy. A mesh that is not skinned
// gets one influence of weight 1 on the node that carries it, with an identity inverse bind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/triangle_mesh.h"

namespace boxcast {

// A sampler's interpolation between keys (glTF 2.0's three; FBX, Collada and X keys are linear).
enum class Interpolation { kStep, kLinear, kCubicSpline };
enum class ChannelPath { kTranslation, kRotation, kScale, kWeights };

// The floats of one key's value: 3 (translation, scale), 4 (rotation, quaternion x y z w), or the
// morph target count of the node (weights).
struct Channel {
  uint32_t node = 0;  // index into Rig::nodes
  ChannelPath path = ChannelPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  uint32_t width = 3;
  std::vector<float> times;  // seconds, increasing, at least one key
  // times.size() * width floats; kCubicSpline: 3 * width per key, glTF's order (in-tangent,
  // value, out-tangent), the tangents in value units per second.
  std::vector<float> values;
};

// Whole-mesh vertex keys (Quake's MD2 frames): key k replaces the bind positions by positions[k],
// interpolated linearly between keys. Every key has the bind mesh's vertex count.
struct VertexKeys {
  std::vector<float> times;
  std::vector<std::vector<glm::vec3>> positions;
};

struct Clip {
  std::string name;
  double duration_s = 0.0;  // the last key's time (a clip's time runs over [0, duration_s])
  std::vector<Channel> channels;
  VertexKeys vertex_keys;   // empty unless the clip keys whole meshes
};

struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z (glm's constructor order)
  glm::vec3 scale{1.0f};
  glm::mat4 matrix() const;  // T * R * S
};

struct RigNode {
  std::string name;
  int parent = -1;   // an earlier node, or -1 for a root
  Transform rest;
  uint32_t morph_target_count = 0;  // length of a weights channel on this node
};

struct Joint {
  uint32_t node = 0;
  glm::mat4 inverse_bind{1.0f};  // bind mesh space to the joint's space at bind time
};

struct VertexInfluence {
  uint32_t joint = 0;  // index into Rig::joints
  float weight = 0.0f;
};

// Position offsets per bind vertex, weighted by its node's weight `index` (glTF morph targets).
struct MorphTarget {
  std::string name;
  uint32_t node = 0;   // the node whose weights drive it
  uint32_t index = 0;  // which of that node's weights
  float default_weight = 0.0f;
  std::vector<glm::vec3> position_deltas;  // bind mesh vertex count
};

struct Rig {
  std::vector<RigNode> nodes;  // parents before children
  TriangleMesh bind_mesh;      // positions as the influences expect them; materials, uvs, colours
  glm::mat4 model_from_root{1.0f};  // units and axes (an FBX file's), after the hierarchy
  std::vector<Joint> joints;
  // The influences of bind vertex v are influences[influence_start[v] .. influence_start[v + 1]),
  // their weights summing to 1 (normalized at import). influence_start has vertex count + 1 entries.
  std::vector<uint32_t> influence_start;
  std::vector<VertexInfluence> influences;
  std::vector<MorphTarget> morph_targets;
  std::vector<Clip> clips;

  // The clip named `name`, or -1.
  int findClip(const std::string& name) const;
};

// Every node's local transform, every morph target's weight, and (for a clip with vertex keys)
// the bind positions it replaces.
struct LocalPose {
  std::vector<Transform> nodes;
  std::vector<float> morph_weights;        // per Rig::morph_targets
  std::vector<glm::vec3> keyed_positions;  // empty: the bind mesh's own
};

// The bind pose: rest transforms and default morph weights.
LocalPose restPose(const Rig& rig);

// Clip `clip` at `time_s`, clamped to [0, duration_s] (looping is the player's: clip_player.h).
// Nodes the clip has no channel for keep their rest transform.
LocalPose samplePose(const Rig& rig, size_t clip, double time_s);

// The pose `weight_b` of the way from a to b: translations, scales, weights and keyed positions
// linearly, rotations by shortest-arc slerp. Both poses must come from the same rig.
LocalPose blendPoses(const LocalPose& a, const LocalPose& b, float weight_b);

// Each node's transform to the hierarchy's root (model_from_root not applied).
std::vector<glm::mat4> nodeGlobals(const Rig& rig, const LocalPose& pose);

// The bind mesh's vertices posed: morphed, skinned, then model_from_root.
std::vector<glm::vec3> posedPositions(const Rig& rig, const LocalPose& pose);

// One channel's value at `time_s` (clamped to its keys) into out[0 .. width): rotations are
// normalized after interpolation (slerp for kLinear, as glTF asks).
void sampleChannel(const Channel& channel, double time_s, float* out);

}  // namespace boxcast
