// The CPU pose evaluator, after the glTF 2.0 specification: its animation samplers (section 3.11;
// CUBICSPLINE is Appendix C's Hermite spline), node hierarchy, morph targets and linear blend
// skinning. Posed frames are the ground truth that baked animations are compared against.
#include "core/rig.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace boxcast {
namespace {

// The keys around a time: the value is key k0's blended with key k1's by s in [0, 1]. Outside the
// keys both are the end key and s is 0, so every interpolation mode returns that key's value.
struct KeySpan {
  size_t k0 = 0;
  size_t k1 = 0;
  float s = 0.0f;
};

KeySpan findKeySpan(const std::vector<float>& times, double time_s) {
  const size_t last = times.size() - 1;
  // `!(a > b)` rather than `a <= b`, so that a NaN time lands on the first key.
  if (!(time_s > times.front())) return {0, 0, 0.0f};
  if (time_s >= times[last]) return {last, last, 0.0f};
  // The first key after time_s exists and is not key 0 (time_s is inside the keys).
  const size_t k1 = size_t(std::upper_bound(times.begin(), times.end(), time_s) - times.begin());
  const size_t k0 = k1 - 1;
  const double t0 = times[k0];
  const double span = double(times[k1]) - t0;  // > 0: upper_bound skips keys at equal times
  return {k0, k1, float((time_s - t0) / span)};
}

glm::quat quatFrom(const float* xyzw) {
  return glm::quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}

void storeQuat(const glm::quat& q, float* xyzw) {
  xyzw[0] = q.x;
  xyzw[1] = q.y;
  xyzw[2] = q.z;
  xyzw[3] = q.w;
}

// A zero quaternion (a cubic spline through opposite keys can pass through one) has no rotation to
// normalize to; the identity is the least surprising answer.
glm::quat normalizedOrIdentity(const glm::quat& q) {
  const float length = glm::length(q);
  return length > 0.0f ? q / length : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
}

// Slerp along the shorter of the two arcs between a and b (q and -q are one rotation, and glTF
// asks for the shorter way), normalized.
glm::quat slerpShortest(const glm::quat& a, glm::quat b, float s) {
  float cos_angle = glm::dot(a, b);
  if (cos_angle < 0.0f) {
    b = -b;
    cos_angle = -cos_angle;
  }
  // Near-equal rotations: sin(angle) vanishes and the slerp weights lose their precision, while
  // the straight line between the two is indistinguishable from the arc.
  if (cos_angle > 1.0f - 1e-6f) return normalizedOrIdentity(a * (1.0f - s) + b * s);
  const float angle = std::acos(std::min(cos_angle, 1.0f));
  const float sin_angle = std::sin(angle);
  const float wa = std::sin((1.0f - s) * angle) / sin_angle;
  const float wb = std::sin(s * angle) / sin_angle;
  return normalizedOrIdentity(a * wa + b * wb);
}

size_t floatsPerKey(const Channel& channel) {
  return channel.interpolation == Interpolation::kCubicSpline ? 3 * channel.width : channel.width;
}

void checkChannel(const Channel& channel) {
  if (channel.times.empty()) throw std::invalid_argument("sampleChannel: the channel has no keys");
  if (channel.width == 0) throw std::invalid_argument("sampleChannel: the channel's width is 0");
  if (channel.values.size() != channel.times.size() * floatsPerKey(channel))
    throw std::invalid_argument("sampleChannel: " + std::to_string(channel.values.size()) +
                                " values for " + std::to_string(channel.times.size()) +
                                " keys of width " + std::to_string(channel.width));
  if (channel.path == ChannelPath::kWeights) return;  // as wide as its node's morph targets
  const uint32_t expected = channel.path == ChannelPath::kRotation ? 4 : 3;
  if (channel.width != expected)
    throw std::invalid_argument("sampleChannel: a " +
                                std::string(expected == 4 ? "rotation" : "translation or scale") +
                                " channel of width " + std::to_string(channel.width) +
                                " (expected " + std::to_string(expected) + ")");
}

// Affine: skin matrices and model_from_root carry no projection, so the bottom row is not read.
glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m[0]) * p.x + glm::vec3(m[1]) * p.y + glm::vec3(m[2]) * p.z + glm::vec3(m[3]);
}

void checkSkinning(const Rig& rig, size_t vertex_count) {
  for (size_t j = 0; j < rig.joints.size(); ++j)
    if (rig.joints[j].node >= rig.nodes.size())
      throw std::invalid_argument("posedPositions: joint " + std::to_string(j) + " names node " +
                                  std::to_string(rig.joints[j].node) + " of " +
                                  std::to_string(rig.nodes.size()));
  if (rig.influence_start.empty()) return;
  if (rig.influence_start.size() != vertex_count + 1)
    throw std::invalid_argument("posedPositions: influence_start has " +
                                std::to_string(rig.influence_start.size()) + " entries for " +
                                std::to_string(vertex_count) + " vertices (expected one more)");
  for (size_t v = 0; v < vertex_count; ++v)
    if (rig.influence_start[v] > rig.influence_start[v + 1])
      throw std::invalid_argument("posedPositions: influence_start decreases at vertex " +
                                  std::to_string(v));
  if (rig.influence_start.back() > rig.influences.size())
    throw std::invalid_argument("posedPositions: influence_start ends at " +
                                std::to_string(rig.influence_start.back()) + " past " +
                                std::to_string(rig.influences.size()) + " influences");
  for (size_t i = rig.influence_start.front(); i < rig.influence_start.back(); ++i)
    if (rig.influences[i].joint >= rig.joints.size())
      throw std::invalid_argument("posedPositions: influence " + std::to_string(i) +
                                  " names joint " + std::to_string(rig.influences[i].joint) +
                                  " of " + std::to_string(rig.joints.size()));
}

}  // namespace

glm::mat4 Transform::matrix() const {
  const glm::mat3 r = glm::mat3_cast(rotation);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(r[0] * scale.x, 0.0f);
  m[1] = glm::vec4(r[1] * scale.y, 0.0f);
  m[2] = glm::vec4(r[2] * scale.z, 0.0f);
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

int Rig::findClip(const std::string& name) const {
  for (size_t c = 0; c < clips.size(); ++c)
    if (clips[c].name == name) return int(c);
  return -1;
}

void sampleChannel(const Channel& channel, double time_s, float* out) {
  checkChannel(channel);
  const KeySpan span = findKeySpan(channel.times, time_s);
  const size_t width = channel.width;
  const bool rotation = channel.path == ChannelPath::kRotation;
  const float* values = channel.values.data();

  switch (channel.interpolation) {
    case Interpolation::kStep:
      std::copy_n(values + span.k0 * width, width, out);
      break;
    case Interpolation::kLinear: {
      const float* v0 = values + span.k0 * width;
      const float* v1 = values + span.k1 * width;
      if (rotation) {
        storeQuat(slerpShortest(quatFrom(v0), quatFrom(v1), span.s), out);
        return;  // already normalized
      }
      for (size_t i = 0; i < width; ++i) out[i] = v0[i] + (v1[i] - v0[i]) * span.s;
      break;
    }
    case Interpolation::kCubicSpline: {
      // Key k holds [in-tangent a_k, value v_k, out-tangent b_k], each `width` floats; the
      // tangents are per second, hence the scale by the interval's length.
      const float td = float(double(channel.times[span.k1]) - double(channel.times[span.k0]));
      const float s = span.s, s2 = s * s, s3 = s2 * s;
      const float h_v0 = 2 * s3 - 3 * s2 + 1;
      const float h_b0 = td * (s3 - 2 * s2 + s);
      const float h_v1 = -2 * s3 + 3 * s2;
      const float h_a1 = td * (s3 - s2);
      const float* key0 = values + span.k0 * 3 * width;
      const float* key1 = values + span.k1 * 3 * width;
      for (size_t i = 0; i < width; ++i)
        out[i] = h_v0 * key0[width + i] + h_b0 * key0[2 * width + i] + h_v1 * key1[width + i] +
                 h_a1 * key1[i];
      break;
    }
  }
  if (rotation) storeQuat(normalizedOrIdentity(quatFrom(out)), out);
}

LocalPose restPose(const Rig& rig) {
  LocalPose pose;
  pose.nodes.reserve(rig.nodes.size());
  for (const RigNode& node : rig.nodes) pose.nodes.push_back(node.rest);
  pose.morph_weights.reserve(rig.morph_targets.size());
  for (const MorphTarget& target : rig.morph_targets)
    pose.morph_weights.push_back(target.default_weight);
  return pose;
}

LocalPose samplePose(const Rig& rig, size_t clip_index, double time_s) {
  if (clip_index >= rig.clips.size())
    throw std::invalid_argument("samplePose: clip " + std::to_string(clip_index) + " of " +
                                std::to_string(rig.clips.size()));
  const Clip& clip = rig.clips[clip_index];
  const double duration = std::max(clip.duration_s, 0.0);
  const double t = !(time_s > 0.0) ? 0.0 : std::min(time_s, duration);  // NaN: the start

  LocalPose pose = restPose(rig);
  std::vector<float> value;
  for (size_t c = 0; c < clip.channels.size(); ++c) {
    const Channel& channel = clip.channels[c];
    const std::string where = "samplePose: clip '" + clip.name + "' channel " + std::to_string(c);
    if (channel.node >= rig.nodes.size())
      throw std::invalid_argument(where + " names node " + std::to_string(channel.node) + " of " +
                                  std::to_string(rig.nodes.size()));
    value.resize(std::max<size_t>(channel.width, 4));
    sampleChannel(channel, t, value.data());

    Transform& node = pose.nodes[channel.node];
    switch (channel.path) {
      case ChannelPath::kTranslation:
        node.translation = glm::vec3(value[0], value[1], value[2]);
        break;
      case ChannelPath::kRotation:
        node.rotation = quatFrom(value.data());
        break;
      case ChannelPath::kScale:
        node.scale = glm::vec3(value[0], value[1], value[2]);
        break;
      case ChannelPath::kWeights:
        for (size_t m = 0; m < rig.morph_targets.size(); ++m) {
          const MorphTarget& target = rig.morph_targets[m];
          if (target.node != channel.node) continue;
          if (target.index >= channel.width)
            throw std::invalid_argument(where + " has " + std::to_string(channel.width) +
                                        " weights, but morph target '" + target.name +
                                        "' reads weight " + std::to_string(target.index));
          pose.morph_weights[m] = value[target.index];
        }
        break;
    }
  }

  const VertexKeys& keys = clip.vertex_keys;
  if (!keys.times.empty()) {
    const size_t vertex_count = rig.bind_mesh.positions.size();
    if (keys.positions.size() != keys.times.size())
      throw std::invalid_argument("samplePose: clip '" + clip.name + "' has " +
                                  std::to_string(keys.times.size()) + " vertex key times and " +
                                  std::to_string(keys.positions.size()) + " keys");
    for (size_t k = 0; k < keys.positions.size(); ++k)
      if (keys.positions[k].size() != vertex_count)
        throw std::invalid_argument("samplePose: clip '" + clip.name + "' vertex key " +
                                    std::to_string(k) + " has " +
                                    std::to_string(keys.positions[k].size()) +
                                    " positions for a mesh of " + std::to_string(vertex_count));
    const KeySpan span = findKeySpan(keys.times, t);
    const std::vector<glm::vec3>& p0 = keys.positions[span.k0];
    const std::vector<glm::vec3>& p1 = keys.positions[span.k1];
    pose.keyed_positions.resize(vertex_count);
    for (size_t v = 0; v < vertex_count; ++v)
      pose.keyed_positions[v] = p0[v] + (p1[v] - p0[v]) * span.s;
  }
  return pose;
}

LocalPose blendPoses(const LocalPose& a, const LocalPose& b, float weight_b) {
  if (a.nodes.size() != b.nodes.size() || a.morph_weights.size() != b.morph_weights.size())
    throw std::invalid_argument("blendPoses: the poses have " + std::to_string(a.nodes.size()) +
                                " and " + std::to_string(b.nodes.size()) + " nodes, " +
                                std::to_string(a.morph_weights.size()) + " and " +
                                std::to_string(b.morph_weights.size()) + " morph weights");
  // A keyed pose replaces the bind positions and a skeletal one keeps them; a fade between the two
  // has no positions to blend from until the caller says what the bind mesh should be.
  if (a.keyed_positions.size() != b.keyed_positions.size())
    throw std::invalid_argument("blendPoses: the poses have " +
                                std::to_string(a.keyed_positions.size()) + " and " +
                                std::to_string(b.keyed_positions.size()) +
                                " keyed positions (both must key the same mesh, or neither)");

  LocalPose pose;
  pose.nodes.resize(a.nodes.size());
  for (size_t n = 0; n < a.nodes.size(); ++n) {
    const Transform& ta = a.nodes[n];
    const Transform& tb = b.nodes[n];
    pose.nodes[n].translation = glm::mix(ta.translation, tb.translation, weight_b);
    pose.nodes[n].rotation = slerpShortest(ta.rotation, tb.rotation, weight_b);
    pose.nodes[n].scale = glm::mix(ta.scale, tb.scale, weight_b);
  }
  pose.morph_weights.resize(a.morph_weights.size());
  for (size_t m = 0; m < a.morph_weights.size(); ++m)
    pose.morph_weights[m] =
        a.morph_weights[m] + (b.morph_weights[m] - a.morph_weights[m]) * weight_b;
  pose.keyed_positions.resize(a.keyed_positions.size());
  for (size_t v = 0; v < a.keyed_positions.size(); ++v)
    pose.keyed_positions[v] = glm::mix(a.keyed_positions[v], b.keyed_positions[v], weight_b);
  return pose;
}

std::vector<glm::mat4> nodeGlobals(const Rig& rig, const LocalPose& pose) {
  if (pose.nodes.size() != rig.nodes.size())
    throw std::invalid_argument("nodeGlobals: the pose has " + std::to_string(pose.nodes.size()) +
                                " nodes, the rig " + std::to_string(rig.nodes.size()));
  std::vector<glm::mat4> globals(rig.nodes.size());
  for (size_t n = 0; n < rig.nodes.size(); ++n) {
    const int parent = rig.nodes[n].parent;
    // One pass down the array is only right when every parent's global is already known.
    if (parent < -1 || parent >= int(n))
      throw std::invalid_argument("nodeGlobals: node " + std::to_string(n) + " ('" +
                                  rig.nodes[n].name + "') has parent " + std::to_string(parent) +
                                  " (parents must come before their children)");
    const glm::mat4 local = pose.nodes[n].matrix();
    globals[n] = parent < 0 ? local : globals[size_t(parent)] * local;
  }
  return globals;
}

std::vector<glm::vec3> posedPositions(const Rig& rig, const LocalPose& pose) {
  const std::vector<glm::vec3>& bind = rig.bind_mesh.positions;
  const size_t vertex_count = bind.size();
  if (!pose.keyed_positions.empty() && pose.keyed_positions.size() != vertex_count)
    throw std::invalid_argument("posedPositions: the pose keys " +
                                std::to_string(pose.keyed_positions.size()) +
                                " positions for a mesh of " + std::to_string(vertex_count));
  if (pose.morph_weights.size() != rig.morph_targets.size())
    throw std::invalid_argument("posedPositions: the pose has " +
                                std::to_string(pose.morph_weights.size()) + " morph weights for " +
                                std::to_string(rig.morph_targets.size()) + " morph targets");
  for (const MorphTarget& target : rig.morph_targets)
    if (target.position_deltas.size() != vertex_count)
      throw std::invalid_argument("posedPositions: morph target '" + target.name + "' has " +
                                  std::to_string(target.position_deltas.size()) +
                                  " deltas for a mesh of " + std::to_string(vertex_count));
  checkSkinning(rig, vertex_count);

  std::vector<glm::vec3> positions = pose.keyed_positions.empty() ? bind : pose.keyed_positions;
  for (size_t m = 0; m < rig.morph_targets.size(); ++m) {
    const float weight = pose.morph_weights[m];
    if (weight == 0.0f) continue;
    const std::vector<glm::vec3>& deltas = rig.morph_targets[m].position_deltas;
    for (size_t v = 0; v < vertex_count; ++v) positions[v] += weight * deltas[v];
  }

  // model_from_root folded into each skin matrix: one matrix per influence instead of a second
  // transform per vertex; vertices without influences get it on its own.
  const std::vector<glm::mat4> globals = nodeGlobals(rig, pose);
  std::vector<glm::mat4> skin(rig.joints.size());
  for (size_t j = 0; j < rig.joints.size(); ++j)
    skin[j] = rig.model_from_root * globals[rig.joints[j].node] * rig.joints[j].inverse_bind;

  const bool skinned = !rig.influence_start.empty();
  for (size_t v = 0; v < vertex_count; ++v) {
    const uint32_t begin = skinned ? rig.influence_start[v] : 0;
    const uint32_t end = skinned ? rig.influence_start[v + 1] : 0;
    if (begin == end) {
      positions[v] = transformPoint(rig.model_from_root, positions[v]);
      continue;
    }
    glm::vec3 posed(0.0f);
    for (uint32_t i = begin; i < end; ++i) {
      const VertexInfluence& influence = rig.influences[i];
      posed += influence.weight * transformPoint(skin[influence.joint], positions[v]);
    }
    positions[v] = posed;
  }
  return positions;
}

}  // namespace boxcast
