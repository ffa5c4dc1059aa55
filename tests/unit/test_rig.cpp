// The pose evaluator (core/rig.h) against poses worked out by hand: each sampler mode, the node
// hierarchy, skinning with two and five influences, inverse binds, morph targets, vertex keys,
// crossfades, model_from_root, and the size checks on malformed rigs.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <stdexcept>
#include <vector>

#include "core/rig.h"

namespace boxcast {
namespace {

// Float precision on values of a few units, after a handful of operations.
constexpr float kTol = 2e-6f;

Channel makeChannel(ChannelPath path, Interpolation interpolation, std::vector<float> times,
                    std::vector<float> values, uint32_t node = 0) {
  Channel channel;
  channel.node = node;
  channel.path = path;
  channel.interpolation = interpolation;
  channel.width = path == ChannelPath::kRotation ? 4 : 3;
  channel.times = std::move(times);
  channel.values = std::move(values);
  return channel;
}

glm::vec3 sample3(const Channel& channel, double time_s) {
  float out[3];
  sampleChannel(channel, time_s, out);
  return glm::vec3(out[0], out[1], out[2]);
}

// The channel's rotation as glm's quaternion (the channel stores x y z w).
glm::quat sampleRotation(const Channel& channel, double time_s) {
  float out[4];
  sampleChannel(channel, time_s, out);
  return glm::quat(out[3], out[0], out[1], out[2]);
}

glm::quat rotationDegrees(float degrees, glm::vec3 axis) {
  return glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
}

// A quaternion's floats as a channel stores them.
std::vector<float> xyzw(const glm::quat& q) {
  return {q.x, q.y, q.z, q.w};
}

void expectNear(const glm::vec3& got, const glm::vec3& expected, float tol = kTol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], expected[i], tol) << "component " << i;
}

void expectNear(const glm::quat& got, const glm::quat& expected, float tol = kTol) {
  EXPECT_NEAR(got.x, expected.x, tol);
  EXPECT_NEAR(got.y, expected.y, tol);
  EXPECT_NEAR(got.z, expected.z, tol);
  EXPECT_NEAR(got.w, expected.w, tol);
}

// q and -q are the same rotation.
void expectSameRotation(const glm::quat& got, const glm::quat& expected, float tol = kTol) {
  expectNear(glm::dot(got, expected) < 0.0f ? -got : got, expected, tol);
}

void expectNear(const glm::mat4& got, const glm::mat4& expected, float tol = kTol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(got[c][r], expected[c][r], tol) << "column " << c << " row " << r;
}

// A matrix from its columns' first three rows (an affine transform).
glm::mat4 affine(glm::vec3 x, glm::vec3 y, glm::vec3 z, glm::vec3 t) {
  return glm::mat4(glm::vec4(x, 0), glm::vec4(y, 0), glm::vec4(z, 0), glm::vec4(t, 1));
}

glm::mat4 translation(glm::vec3 t) {
  return glm::translate(glm::mat4(1.0f), t);
}

RigNode makeNode(int parent, glm::vec3 t = glm::vec3(0.0f),
                 glm::quat r = glm::quat(1.0f, 0.0f, 0.0f, 0.0f), glm::vec3 s = glm::vec3(1.0f)) {
  RigNode node;
  node.name = "node" + std::to_string(parent + 1);
  node.parent = parent;
  node.rest = Transform{t, r, s};
  return node;
}

// ---- Samplers ----------------------------------------------------------------------------------

// Keys at 1, 2 and 4 s, with distinct values per component.
std::vector<float> threeKeyTimes() {
  return {1.0f, 2.0f, 4.0f};
}
std::vector<float> threeKeyValues() {
  return {1, 2, -1, 3, 6, -3, 7, 14, -7};
}

TEST(RigChannel, StepHoldsTheEarlierKey) {
  const Channel c = makeChannel(ChannelPath::kTranslation, Interpolation::kStep, threeKeyTimes(),
                                threeKeyValues());
  expectNear(sample3(c, 0.0), {1, 2, -1});  // before the first key
  expectNear(sample3(c, 1.0), {1, 2, -1});  // at a key
  expectNear(sample3(c, 1.5), {1, 2, -1});  // between keys
  expectNear(sample3(c, 2.0), {3, 6, -3});  // the next key takes over at its time
  expectNear(sample3(c, 3.99), {3, 6, -3});
  expectNear(sample3(c, 4.0), {7, 14, -7});   // the last key
  expectNear(sample3(c, 10.0), {7, 14, -7});  // after it
}

TEST(RigChannel, LinearInterpolatesBetweenKeys) {
  const Channel c = makeChannel(ChannelPath::kTranslation, Interpolation::kLinear, threeKeyTimes(),
                                threeKeyValues());
  expectNear(sample3(c, -3.0), {1, 2, -1});
  expectNear(sample3(c, 1.0), {1, 2, -1});
  expectNear(sample3(c, 1.5), {2, 4, -2});  // halfway from 1 to 3
  expectNear(sample3(c, 2.0), {3, 6, -3});
  expectNear(sample3(c, 3.0), {5, 10, -5});  // halfway through a 2 s interval
  expectNear(sample3(c, 3.5), {6, 12, -6});  // three quarters of it: 3 + 0.75 * 4
  expectNear(sample3(c, 4.0), {7, 14, -7});
  expectNear(sample3(c, 100.0), {7, 14, -7});
}

TEST(RigChannel, SingleKeyHoldsEverywhere) {
  for (Interpolation mode : {Interpolation::kStep, Interpolation::kLinear}) {
    const Channel c = makeChannel(ChannelPath::kTranslation, mode, {0.5f}, {1, 2, 3});
    expectNear(sample3(c, 0.0), {1, 2, 3});
    expectNear(sample3(c, 7.0), {1, 2, 3});
  }
}

TEST(RigChannel, CubicSplineMatchesHermiteByHand) {
  // Keys at 1 s and 3 s (td = 2); per key in-tangent, value, out-tangent. x runs from 1 (leaving
  // at slope 2) to 4 (arriving at slope -1); y from 0 to 1 with flat tangents. The first key's
  // in-tangent and the last key's out-tangent are never used: garbage there must not show.
  const Channel c = makeChannel(ChannelPath::kTranslation, Interpolation::kCubicSpline, {1, 3},
                                {100, 0, 0, 1, 0, 0, 2, 0, 0,  //
                                 -1, 0, 0, 4, 1, 0, -50, 0, 0});
  // s = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875, so
  // x = 0.84375 * 1 + 2 * 0.140625 * 2 + 0.15625 * 4 + 2 * -0.046875 * -1 = 2.125, y = h01.
  expectNear(sample3(c, 1.5), {2.125f, 0.15625f, 0});
  // s = 0.75: h00 = 0.15625, h10 = 0.046875, h01 = 0.84375, h11 = -0.140625, so
  // x = 0.15625 + 2 * 0.046875 * 2 + 0.84375 * 4 + 2 * -0.140625 * -1 = 4.
  expectNear(sample3(c, 2.5), {4.0f, 0.84375f, 0});
  expectNear(sample3(c, 1.0), {1, 0, 0});
  expectNear(sample3(c, 3.0), {4, 1, 0});
  expectNear(sample3(c, 0.0), {1, 0, 0});
  expectNear(sample3(c, 9.0), {4, 1, 0});
}

TEST(RigChannel, CubicSplineReproducesACubic) {
  // A Hermite spline through a cubic's values and derivatives is that cubic, on intervals of any
  // length.
  auto f = [](double t) { return t * t * t - 2 * t * t + 0.5 * t + 1; };
  auto df = [](double t) { return 3 * t * t - 4 * t + 0.5; };
  const std::vector<float> times = {0.0f, 0.5f, 2.0f, 3.0f};
  std::vector<float> values;
  for (float t : times) {
    const float v = float(f(t)), d = float(df(t));
    for (float x : {d, -d, 0.0f, v, -v, 0.0f, d, -d, 0.0f}) values.push_back(x);
  }
  const Channel c =
      makeChannel(ChannelPath::kTranslation, Interpolation::kCubicSpline, times, values);
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.05 * i;
    SCOPED_TRACE(t);
    expectNear(sample3(c, t), {float(f(t)), float(-f(t)), 0.0f}, 1e-5f);
  }
}

TEST(RigChannel, LinearRotationIsSlerp) {
  // A wide angle, where the straight line between the quaternions (nlerp) runs visibly off the
  // arc: a quarter of the time is a quarter of the angle.
  const glm::vec3 axis(1, 2, 2);
  std::vector<float> values = xyzw(glm::quat(1, 0, 0, 0));
  for (float v : xyzw(rotationDegrees(160, axis))) values.push_back(v);
  const Channel c = makeChannel(ChannelPath::kRotation, Interpolation::kLinear, {0, 2}, values);
  expectNear(sampleRotation(c, 0.5), rotationDegrees(40, axis));
  expectNear(sampleRotation(c, 1.0), rotationDegrees(80, axis));
  expectNear(sampleRotation(c, 2.0), rotationDegrees(160, axis));

  std::vector<float> offset = xyzw(rotationDegrees(30, axis));
  for (float v : xyzw(rotationDegrees(150, axis))) offset.push_back(v);
  const Channel d = makeChannel(ChannelPath::kRotation, Interpolation::kLinear, {0, 1}, offset);
  expectNear(sampleRotation(d, 0.25), rotationDegrees(60, axis));
}

TEST(RigChannel, LinearRotationTakesTheShorterArc) {
  // The second key is 90 degrees about z written as -q (dot with the first < 0): the long way
  // round would pass 135 degrees about -z at the midpoint.
  std::vector<float> values = xyzw(glm::quat(1, 0, 0, 0));
  for (float v : xyzw(-rotationDegrees(90, {0, 0, 1}))) values.push_back(v);
  const Channel c = makeChannel(ChannelPath::kRotation, Interpolation::kLinear, {0, 1}, values);
  expectNear(sampleRotation(c, 0.5), rotationDegrees(45, {0, 0, 1}));
  expectNear(sampleRotation(c, 0.25), rotationDegrees(22.5f, {0, 0, 1}));
  expectSameRotation(sampleRotation(c, 1.0), rotationDegrees(90, {0, 0, 1}));
}

TEST(RigChannel, CubicRotationIsNormalized) {
  // Flat tangents: at s = 0.5 the spline is the keys' average, shorter than a unit quaternion;
  // normalized, it is the 45 degree rotation.
  std::vector<float> values(4, 0.0f);  // in-tangent of key 0
  for (float v : xyzw(glm::quat(1, 0, 0, 0))) values.push_back(v);
  values.insert(values.end(), 8, 0.0f);  // out-tangent of key 0, in-tangent of key 1
  for (float v : xyzw(rotationDegrees(90, {0, 0, 1}))) values.push_back(v);
  values.insert(values.end(), 4, 0.0f);
  const Channel c =
      makeChannel(ChannelPath::kRotation, Interpolation::kCubicSpline, {0, 1}, values);
  const glm::quat q = sampleRotation(c, 0.5);
  EXPECT_NEAR(glm::length(q), 1.0f, kTol);
  expectNear(q, rotationDegrees(45, {0, 0, 1}));
}

TEST(RigChannel, MalformedChannelsThrow) {
  float out[4];
  Channel no_keys = makeChannel(ChannelPath::kTranslation, Interpolation::kLinear, {}, {});
  EXPECT_THROW(sampleChannel(no_keys, 0.0, out), std::invalid_argument);
  Channel short_values =
      makeChannel(ChannelPath::kTranslation, Interpolation::kLinear, {0, 1}, {1, 2, 3, 4, 5});
  EXPECT_THROW(sampleChannel(short_values, 0.5, out), std::invalid_argument);
  // A cubic key is three values wide.
  Channel cubic_short =
      makeChannel(ChannelPath::kTranslation, Interpolation::kCubicSpline, {0}, {1, 2, 3});
  EXPECT_THROW(sampleChannel(cubic_short, 0.0, out), std::invalid_argument);
  Channel rotation3 = makeChannel(ChannelPath::kRotation, Interpolation::kLinear, {0}, {1, 2, 3});
  rotation3.width = 3;
  EXPECT_THROW(sampleChannel(rotation3, 0.0, out), std::invalid_argument);
}

// ---- Transforms and the hierarchy --------------------------------------------------------------

TEST(RigTransform, MatrixIsTranslateRotateScale) {
  const Transform t{{1, 2, 3}, rotationDegrees(90, {0, 0, 1}), {2, 3, 4}};
  // R maps x to y and y to -x; S stretches before it, T moves after.
  expectNear(t.matrix(), affine({0, 2, 0}, {-3, 0, 0}, {0, 0, 4}, {1, 2, 3}));
}

// root (1,0,0) turned 90 degrees about z; upper (0,2,0) turned 90 about x; lower (0,0,3) turned
// 90 about y and scaled by 2.
Rig turnedChain() {
  Rig rig;
  rig.nodes.push_back(makeNode(-1, {1, 0, 0}, rotationDegrees(90, {0, 0, 1})));
  rig.nodes.push_back(makeNode(0, {0, 2, 0}, rotationDegrees(90, {1, 0, 0})));
  rig.nodes.push_back(makeNode(1, {0, 0, 3}, rotationDegrees(90, {0, 1, 0}), glm::vec3(2)));
  return rig;
}

TEST(RigHierarchy, ChainGlobalsAreProductsOfLocals) {
  const Rig rig = turnedChain();
  // The locals written out: Rz90 maps x->y, y->-x; Rx90 y->z, z->-y; Ry90 z->x, x->-z.
  const glm::mat4 root = affine({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {1, 0, 0});
  const glm::mat4 upper = affine({1, 0, 0}, {0, 0, 1}, {0, -1, 0}, {0, 2, 0});
  const glm::mat4 lower = affine({0, 0, -2}, {0, 2, 0}, {2, 0, 0}, {0, 0, 3});
  const std::vector<glm::mat4> globals = nodeGlobals(rig, restPose(rig));
  ASSERT_EQ(globals.size(), 3u);
  expectNear(globals[0], root);
  expectNear(globals[1], root * upper);
  expectNear(globals[2], root * upper * lower);
  // Followed point by point: lower's origin is (0,-1,0) in root space, (2,0,0) globally; its x axis
  // tip (0,0,-2)+(0,0,3) -> (0,-1,0)+(0,2,0) -> (-1,0,0)+(1,0,0), the origin.
  expectNear(glm::vec3(globals[2] * glm::vec4(0, 0, 0, 1)), {2, 0, 0});
  expectNear(glm::vec3(globals[2] * glm::vec4(1, 0, 0, 1)), {0, 0, 0});
}

TEST(RigHierarchy, ParentAfterChildThrows) {
  Rig rig;
  rig.nodes.push_back(makeNode(1));
  rig.nodes.push_back(makeNode(-1));
  EXPECT_THROW(nodeGlobals(rig, restPose(rig)), std::invalid_argument);
  rig.nodes[0].parent = 0;  // its own parent
  EXPECT_THROW(nodeGlobals(rig, restPose(rig)), std::invalid_argument);
  rig.nodes[0].parent = -1;
  LocalPose short_pose = restPose(rig);
  short_pose.nodes.pop_back();
  EXPECT_THROW(nodeGlobals(rig, short_pose), std::invalid_argument);
}

// ---- Skinning ----------------------------------------------------------------------------------

void addVertex(Rig& rig, glm::vec3 p, std::vector<VertexInfluence> influences) {
  if (rig.influence_start.empty()) rig.influence_start.push_back(0);
  rig.bind_mesh.positions.push_back(p);
  rig.influences.insert(rig.influences.end(), influences.begin(), influences.end());
  rig.influence_start.push_back(uint32_t(rig.influences.size()));
}

// A straight chain up y: root at the origin, upper at (0,1,0), lower at (0,2,0), all unturned at
// rest. Joints: 0 root, 1 upper, 2 lower (inverse binds undo their rest offsets), 3 root with an
// inverse bind that moves +z, 4 lower with no inverse bind.
Rig straightChain() {
  Rig rig;
  rig.nodes.push_back(makeNode(-1));
  rig.nodes.push_back(makeNode(0, {0, 1, 0}));
  rig.nodes.push_back(makeNode(1, {0, 1, 0}));
  rig.joints = {{0, glm::mat4(1.0f)},
                {1, translation({0, -1, 0})},
                {2, translation({0, -2, 0})},
                {0, translation({0, 0, 1})},
                {2, glm::mat4(1.0f)}};
  return rig;
}

TEST(RigSkinning, InfluencesBlendJointTransforms) {
  Rig rig = straightChain();
  addVertex(rig, {0.5f, 1.5f, 0.2f}, {{1, 0.25f}, {2, 0.75f}});
  addVertex(rig, {1, 2, 0}, {{0, 0.1f}, {1, 0.2f}, {2, 0.3f}, {3, 0.15f}, {4, 0.25f}});
  addVertex(rig, {3, 4, 5}, {});
  LocalPose pose = restPose(rig);
  pose.nodes[1].rotation = rotationDegrees(90, {0, 0, 1});
  pose.nodes[2].rotation = rotationDegrees(90, {0, 0, 1});
  // Upper: p -> Rz90(p - (0,1,0)) + (0,1,0). Lower sits at (0,1,0) + Rz90(0,1,0) = (-1,1,0), turned
  // 180: p -> Rz180(p - (0,2,0)) + (-1,1,0) through joint 2, Rz180 p + (-1,1,0) through joint 4.
  const std::vector<glm::vec3> posed = posedPositions(rig, pose);
  ASSERT_EQ(posed.size(), 3u);
  // Vertex 0: upper takes it to (-0.5,1.5,0.2), lower to (-1.5,1.5,0.2); 0.25 and 0.75 of each.
  expectNear(posed[0], {-1.25f, 1.5f, 0.2f});
  // Vertex 1: (1,2,0), (-1,2,0), (-2,1,0), (1,2,1), (-2,-1,0) weighted 0.1 0.2 0.3 0.15 0.25.
  expectNear(posed[1], {-1.05f, 0.95f, 0.15f});
  // Vertex 2 has no influences: it stays.
  expectNear(posed[2], {3, 4, 5});
}

TEST(RigSkinning, InverseBindOfTheRestPoseKeepsBindPositions) {
  Rig rig = turnedChain();
  const std::vector<glm::mat4> rest = nodeGlobals(rig, restPose(rig));
  for (uint32_t n = 0; n < 3; ++n) rig.joints.push_back({n, glm::inverse(rest[n])});
  for (int v = 0; v < 40; ++v) {
    // One to five influences, cycling over the joints, weights growing and summing to 1.
    const int count = v % 5 + 1;
    std::vector<VertexInfluence> influences;
    const float total = float(count * (count + 1) / 2);
    for (int i = 0; i < count; ++i) influences.push_back({uint32_t((v + i) % 3), (i + 1) / total});
    addVertex(rig, {0.3f * v - 6.0f, std::sin(float(v)) * 3.0f, 0.1f * (v % 7)}, influences);
  }
  const std::vector<glm::vec3> posed = posedPositions(rig, restPose(rig));
  for (size_t v = 0; v < posed.size(); ++v) {
    SCOPED_TRACE(v);
    expectNear(posed[v], rig.bind_mesh.positions[v], 2e-5f);
  }
}

TEST(RigSkinning, ModelFromRootComesLast) {
  Rig rig;
  rig.nodes.push_back(makeNode(-1, {1, 2, 3}));
  rig.joints.push_back({0, glm::mat4(1.0f)});
  addVertex(rig, {1, 0, 0}, {{0, 1.0f}});
  addVertex(rig, {0, 1, 0}, {});
  // Doubled and turned 90 degrees about x (y -> z, z -> -y), as an FBX file's units and axes.
  rig.model_from_root = affine({2, 0, 0}, {0, 0, 2}, {0, -2, 0}, {0, 0, 0});
  const std::vector<glm::vec3> posed = posedPositions(rig, restPose(rig));
  // The node moves (1,0,0) to (2,2,3), then the model transform: applied first it would give
  // (3,2,3).
  expectNear(posed[0], {4, -6, 4});
  // A vertex without influences still gets it.
  expectNear(posed[1], {0, 0, 2});
}

TEST(RigSkinning, MorphsBeforeSkinning) {
  Rig rig;
  rig.nodes.push_back(makeNode(-1));
  rig.joints.push_back({0, glm::mat4(1.0f)});
  addVertex(rig, {1, 0, 0}, {{0, 1.0f}});
  rig.morph_targets.push_back({"stretch", 0, 0, 0.5f, {{1, 0, 0}}});
  LocalPose pose = restPose(rig);
  pose.nodes[0].rotation = rotationDegrees(90, {0, 0, 1});
  // Morphed to (1.5,0,0), then turned; the other order would give (0.5,1,0).
  expectNear(posedPositions(rig, pose)[0], {0, 1.5f, 0});
}

TEST(RigSkinning, SizeMismatchesThrow) {
  const auto expectThrows = [](const Rig& rig, const LocalPose& pose) {
    EXPECT_THROW(posedPositions(rig, pose), std::invalid_argument);
  };
  Rig good = straightChain();
  addVertex(good, {0, 0, 0}, {{1, 1.0f}});
  addVertex(good, {0, 1, 0}, {{2, 0.5f}, {4, 0.5f}});
  good.morph_targets.push_back({"m", 0, 0, 0.0f, {{0, 0, 0}, {0, 0, 0}}});
  EXPECT_NO_THROW(posedPositions(good, restPose(good)));

  Rig r = good;
  r.influence_start.pop_back();  // one entry short of vertex count + 1
  expectThrows(r, restPose(r));
  r = good;
  r.influence_start.back() = 9;  // past the influences
  expectThrows(r, restPose(r));
  r = good;
  r.influence_start[1] = 2;  // decreasing
  r.influence_start[2] = 1;
  expectThrows(r, restPose(r));
  r = good;
  r.influences[0].joint = 5;  // 5 joints: 0 to 4
  expectThrows(r, restPose(r));
  r = good;
  r.joints[3].node = 3;  // 3 nodes
  expectThrows(r, restPose(r));
  r = good;
  r.morph_targets[0].position_deltas.pop_back();
  expectThrows(r, restPose(r));

  LocalPose pose = restPose(good);
  pose.morph_weights.push_back(1.0f);
  expectThrows(good, pose);
  pose = restPose(good);
  pose.keyed_positions = {{0, 0, 0}};  // the mesh has 2 vertices
  expectThrows(good, pose);
  pose = restPose(good);
  pose.nodes.pop_back();
  expectThrows(good, pose);
}

// ---- Clips -------------------------------------------------------------------------------------

TEST(RigPose, ChannelsOverwriteTheirNodeAndPathOnly) {
  Rig rig;
  rig.nodes.push_back(makeNode(-1, {1, 0, 0}));
  rig.nodes.push_back(makeNode(0, {0, 0, 0}, rotationDegrees(30, {1, 0, 0}), glm::vec3(2)));
  rig.nodes.push_back(makeNode(1, {0, 5, 0}));
  Clip clip;
  clip.name = "walk";
  clip.duration_s = 2.0;
  // Keys run past the clip's end: its duration clamps first.
  clip.channels.push_back(makeChannel(ChannelPath::kTranslation, Interpolation::kLinear, {0, 4},
                                      {0, 0, 0, 4, 8, 12}, 0));
  // 90 degrees about z, as x y z w.
  clip.channels.push_back(makeChannel(ChannelPath::kRotation, Interpolation::kStep, {0},
                                      {0, 0, std::sqrt(0.5f), std::sqrt(0.5f)}, 1));
  rig.clips.push_back(clip);

  EXPECT_EQ(rig.findClip("walk"), 0);
  EXPECT_EQ(rig.findClip("run"), -1);

  const LocalPose pose = samplePose(rig, 0, 1.0);
  ASSERT_EQ(pose.nodes.size(), 3u);
  expectNear(pose.nodes[0].translation, {1, 2, 3});
  expectNear(pose.nodes[0].rotation, glm::quat(1, 0, 0, 0));
  expectNear(pose.nodes[0].scale, glm::vec3(1));
  expectNear(pose.nodes[1].translation, {0, 0, 0});
  expectNear(pose.nodes[1].rotation, rotationDegrees(90, {0, 0, 1}));
  expectNear(pose.nodes[1].scale, glm::vec3(2));
  expectNear(pose.nodes[2].translation, {0, 5, 0});
  expectNear(pose.nodes[2].rotation, glm::quat(1, 0, 0, 0));
  EXPECT_TRUE(pose.keyed_positions.empty());

  expectNear(samplePose(rig, 0, 10.0).nodes[0].translation, {2, 4, 6});  // clamped to 2 s
  expectNear(samplePose(rig, 0, -1.0).nodes[0].translation, {0, 0, 0});
  EXPECT_THROW(samplePose(rig, 1, 0.0), std::invalid_argument);
  rig.clips[0].channels[1].node = 3;
  EXPECT_THROW(samplePose(rig, 0, 0.0), std::invalid_argument);
}

TEST(RigPose, WeightsChannelDrivesItsNodesMorphTargets) {
  Rig rig;
  rig.nodes.push_back(makeNode(-1));
  rig.nodes[0].morph_target_count = 2;
  rig.nodes.push_back(makeNode(-1));
  rig.nodes[1].morph_target_count = 1;
  rig.bind_mesh.positions = {{0, 0, 0}, {1, 1, 1}};
  // Listed out of their weights' order: a target finds its weight by node and index alone.
  rig.morph_targets.push_back({"other node", 1, 0, 0.5f, {{0, 0, 4}, {0, 0, 0}}});
  rig.morph_targets.push_back({"b", 0, 1, 0.0f, {{0, 2, 0}, {0, 0, -1}}});
  rig.morph_targets.push_back({"a", 0, 0, 0.0f, {{1, 0, 0}, {0, 0, 0}}});
  Clip clip;
  clip.duration_s = 2.0;
  Channel weights;
  weights.node = 0;
  weights.path = ChannelPath::kWeights;
  weights.width = 2;
  weights.times = {0, 2};
  weights.values = {0, 1, 1, 0};
  clip.channels.push_back(weights);
  rig.clips.push_back(clip);

  const LocalPose pose = samplePose(rig, 0, 0.5);
  ASSERT_EQ(pose.morph_weights.size(), 3u);
  EXPECT_NEAR(pose.morph_weights[0], 0.5f, kTol);  // no channel: its default
  EXPECT_NEAR(pose.morph_weights[1], 0.75f, kTol);
  EXPECT_NEAR(pose.morph_weights[2], 0.25f, kTol);
  const std::vector<glm::vec3> posed = posedPositions(rig, pose);
  // 0.25 (1,0,0) + 0.75 (0,2,0) + 0.5 (0,0,4); and (1,1,1) + 0.75 (0,0,-1).
  expectNear(posed[0], {0.25f, 1.5f, 2.0f});
  expectNear(posed[1], {1, 1, 0.25f});

  // A target reading a weight the channel does not have.
  rig.morph_targets[2].index = 2;
  EXPECT_THROW(samplePose(rig, 0, 0.5), std::invalid_argument);
}

TEST(RigPose, VertexKeysInterpolateLinearly) {
  Rig rig;
  rig.nodes.push_back(makeNode(-1));
  rig.bind_mesh.positions = {{9, 9, 9}, {9, 9, 9}};
  Clip clip;
  clip.duration_s = 3.0;
  clip.vertex_keys.times = {0.5f, 1.0f, 3.0f};
  clip.vertex_keys.positions = {
      {{0, 0, 0}, {1, 0, 0}}, {{2, 0, 0}, {1, 4, 0}}, {{2, 0, 6}, {1, 4, 2}}};
  rig.clips.push_back(clip);

  const auto keyed = [&](double t) { return samplePose(rig, 0, t).keyed_positions; };
  ASSERT_EQ(keyed(0.2).size(), 2u);
  expectNear(keyed(0.2)[0], {0, 0, 0});  // before the first key
  expectNear(keyed(0.2)[1], {1, 0, 0});
  expectNear(keyed(0.75)[0], {1, 0, 0});  // halfway from key 0 to key 1
  expectNear(keyed(0.75)[1], {1, 2, 0});
  expectNear(keyed(2.5)[0], {2, 0, 4.5f});  // three quarters from key 1 to key 2
  expectNear(keyed(2.5)[1], {1, 4, 1.5f});
  expectNear(keyed(5.0)[1], {1, 4, 2});  // after the last
  // The keys replace the bind positions.
  const std::vector<glm::vec3> posed = posedPositions(rig, samplePose(rig, 0, 2.5));
  expectNear(posed[0], {2, 0, 4.5f});

  rig.clips[0].vertex_keys.positions[1].pop_back();
  EXPECT_THROW(samplePose(rig, 0, 1.0), std::invalid_argument);
  rig.clips[0].vertex_keys.positions.pop_back();
  EXPECT_THROW(samplePose(rig, 0, 1.0), std::invalid_argument);
}

// ---- Crossfades --------------------------------------------------------------------------------

TEST(RigBlend, EndsAndMidpoint) {
  LocalPose a;
  a.nodes = {Transform{}};
  a.morph_weights = {0.0f};
  a.keyed_positions = {{0, 0, 0}};
  LocalPose b;
  // 90 degrees about z, written with a negative w so that only the shorter arc gives 45 halfway.
  b.nodes = {Transform{{2, 4, -6}, -rotationDegrees(90, {0, 0, 1}), {3, 1, 1}}};
  b.morph_weights = {1.0f};
  b.keyed_positions = {{4, 2, 0}};

  const LocalPose at_a = blendPoses(a, b, 0.0f);
  expectNear(at_a.nodes[0].translation, {0, 0, 0});
  expectNear(at_a.nodes[0].rotation, glm::quat(1, 0, 0, 0));
  expectNear(at_a.nodes[0].scale, glm::vec3(1));
  EXPECT_NEAR(at_a.morph_weights[0], 0.0f, kTol);
  expectNear(at_a.keyed_positions[0], {0, 0, 0});

  const LocalPose at_b = blendPoses(a, b, 1.0f);
  expectNear(at_b.nodes[0].translation, {2, 4, -6});
  expectSameRotation(at_b.nodes[0].rotation, rotationDegrees(90, {0, 0, 1}));
  expectNear(at_b.nodes[0].scale, {3, 1, 1});
  EXPECT_NEAR(at_b.morph_weights[0], 1.0f, kTol);
  expectNear(at_b.keyed_positions[0], {4, 2, 0});

  const LocalPose half = blendPoses(a, b, 0.5f);
  expectNear(half.nodes[0].translation, {1, 2, -3});
  expectNear(half.nodes[0].rotation, rotationDegrees(45, {0, 0, 1}));
  expectNear(half.nodes[0].scale, {2, 1, 1});
  EXPECT_NEAR(half.morph_weights[0], 0.5f, kTol);
  expectNear(half.keyed_positions[0], {2, 1, 0});
}

TEST(RigBlend, MismatchedPosesThrow) {
  LocalPose a;
  a.nodes = {Transform{}, Transform{}};
  a.morph_weights = {0.0f};
  LocalPose b = a;
  EXPECT_NO_THROW(blendPoses(a, b, 0.5f));
  b.nodes.pop_back();
  EXPECT_THROW(blendPoses(a, b, 0.5f), std::invalid_argument);
  b = a;
  b.morph_weights.clear();
  EXPECT_THROW(blendPoses(a, b, 0.5f), std::invalid_argument);
  b = a;
  b.keyed_positions = {{1, 2, 3}};  // one keyed, one not
  EXPECT_THROW(blendPoses(a, b, 0.5f), std::invalid_argument);
  a.keyed_positions = {{1, 2, 3}, {4, 5, 6}};  // both keyed, different meshes
  EXPECT_THROW(blendPoses(a, b, 0.5f), std::invalid_argument);
}

}  // namespace
}  // namespace boxcast
