// The rig import (baker/rig_import.h) against answers worked out without it: simple_skin posed by
// hand from the file's own numbers, a fish written here (tests/fish_gltf.h) posed analytically in
// every glTF container and interpolation, AnimatedMorphCube's weights from its own keys, Quake MD2
// keys against assimp's import of each frame; real assets' clips, bones and rest poses; and
// malformed files, each refused with an InputError naming the file (and the field).
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "baker/asset_import.h"
#include "baker/md2_frames.h"
#include "baker/mesh_loader.h"
#include "baker/rig_import.h"
#include "cli_fixture.h"
#include "core/input_error.h"
#include "core/rig.h"
#include "tests/fish_gltf.h"
#include "tests/test_models.h"

namespace boxcast {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::assimpModel;

float sizeOf(const std::vector<glm::vec3>& points) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return glm::length(hi - lo);
}

float largestGap(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  EXPECT_EQ(a.size(), b.size());
  float gap = 0.0f;
  for (size_t v = 0; v < std::min(a.size(), b.size()); ++v)
    gap = std::max(gap, glm::length(a[v] - b[v]));
  return gap;
}

std::vector<glm::vec3> restPositions(const Rig& rig) {
  return posedPositions(rig, restPose(rig));
}

// `run` throws an InputError whose message starts with `file` and holds every one of `says`.
void expectRefused(const std::function<void()>& run, const fs::path& file,
                   const std::vector<std::string>& says) {
  try {
    run();
    ADD_FAILURE() << file << ": accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
    for (const std::string& s : says)
      EXPECT_NE(message.find(s), std::string::npos) << message << "\n  lacks: " << s;
  }
}

// The floats of a glTF accessor as the test reads it: tightly packed floats, from a buffer given.
std::vector<float> accessorFloats(const json& gltf,
                                  const std::vector<std::vector<uint8_t>>& buffers, int index) {
  const json& a = gltf["accessors"][size_t(index)];
  const json& view = gltf["bufferViews"][a["bufferView"].get<size_t>()];
  static const std::map<std::string, size_t> widths = {
      {"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  const size_t n = a["count"].get<size_t>() * widths.at(a["type"].get<std::string>());
  const size_t stride = view.value("byteStride", size_t(0));
  const size_t width = widths.at(a["type"].get<std::string>());
  const uint8_t* base = buffers[view["buffer"].get<size_t>()].data() +
                        view.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
  std::vector<float> out(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t element = k / width, component = k % width;
    std::memcpy(&out[k], base + element * (stride ? stride : 4 * width) + 4 * component, 4);
  }
  return out;
}

std::vector<uint8_t> fromBase64(const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(alphabet, c);
    if (!at || c == '\0') break;
    bits = bits << 6 | uint32_t(at - alphabet);
    if ((count += 6) >= 8) out.push_back(uint8_t(bits >> (count -= 8)));
  }
  return out;
}

json readJson(const fs::path& path) {
  return json::parse(std::ifstream(path));
}

// ---------------------------------------------------------------------------------------------
// glTF: simple_skin, by hand.

TEST(RigImportGltf, SimpleSkinPosedByHandFromTheFilesOwnNumbersBetweenKeys) {
  const fs::path path = assimpModel("glTF2/simple_skin/simple_skin.gltf");
  const json gltf = readJson(path);
  std::vector<std::vector<uint8_t>> buffers;
  for (const json& b : gltf["buffers"]) {
    const std::string uri = b["uri"];
    buffers.push_back(fromBase64(uri.substr(uri.find(',') + 1)));
  }
  const std::vector<float> positions = accessorFloats(gltf, buffers, 1),
                           weights = accessorFloats(gltf, buffers, 3);
  const std::vector<float> inverse_binds = accessorFloats(gltf, buffers, 4);
  const std::vector<float> times = accessorFloats(gltf, buffers, 5),
                           rotations = accessorFloats(gltf, buffers, 6);
  const json& joint_1 = gltf["nodes"][1];
  const glm::vec3 joint_1_at(joint_1["translation"][0], joint_1["translation"][1],
                             joint_1["translation"][2]);

  const Rig rig = importRig(path, false);
  // assimp names a glTF node without a name "nodes[i]"; the rig keeps assimp's hierarchy.
  ASSERT_EQ(rig.nodes.size(), 3u);
  EXPECT_EQ(rig.nodes[0].name, "nodes[0]");
  EXPECT_EQ(rig.nodes[1].name, "nodes[1]");
  EXPECT_EQ(rig.nodes[2].name, "nodes[2]");
  EXPECT_EQ(rig.nodes[2].parent, 1);
  ASSERT_EQ(rig.clips.size(), 1u);
  EXPECT_EQ(rig.clips[0].name, "clip0");  // the file's animation has no name
  EXPECT_DOUBLE_EQ(rig.clips[0].duration_s, times.back());
  ASSERT_EQ(rig.clips[0].channels.size(), 1u);
  EXPECT_EQ(rig.clips[0].channels[0].node, 2u);
  EXPECT_EQ(rig.clips[0].channels[0].interpolation, Interpolation::kLinear);
  ASSERT_EQ(rig.bind_mesh.positions.size(), positions.size() / 3);

  // Between keys 1 (0.5 s) and 2 (1 s), both turns about z. The slerp is glTF's formula on the
  // keys as the file writes them (rounded to three digits, so not quite unit length), normalized.
  const double t = 0.8;
  ASSERT_EQ(times[1], 0.5f);
  ASSERT_EQ(times[2], 1.0f);
  const double s = (t - times[1]) / (times[2] - times[1]);
  double q[4], dot = 0.0;
  for (int i = 0; i < 4; ++i) dot += double(rotations[4 + i]) * rotations[8 + i];
  const double theta = std::acos(dot), w1 = std::sin((1 - s) * theta) / std::sin(theta),
               w2 = std::sin(s * theta) / std::sin(theta);
  for (int i = 0; i < 4; ++i) q[i] = w1 * rotations[4 + i] + w2 * rotations[8 + i];
  const glm::quat turn =
      glm::normalize(glm::quat(float(q[3]), float(q[0]), float(q[1]), float(q[2])));
  // Joint 0 is node 1, at rest; joint 1 is node 2, its child, turned. Their inverse binds from the
  // file.
  const glm::mat4 global_1 = glm::translate(glm::mat4(1.0f), joint_1_at);
  const glm::mat4 global_2 = global_1 * glm::mat4_cast(turn);
  glm::mat4 inverse_bind[2];
  for (int j = 0; j < 2; ++j)
    for (int e = 0; e < 16; ++e)
      inverse_bind[j][e / 4][e % 4] = inverse_binds[16 * size_t(j) + size_t(e)];

  const std::vector<glm::vec3> posed = posedPositions(rig, samplePose(rig, 0, t));
  const std::vector<glm::vec3> rest = restPositions(rig);
  for (size_t v = 0; v < posed.size(); ++v) {
    const glm::vec4 p(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1.0f);
    const float w1 = weights[4 * v],
                w2 = weights[4 * v + 1];  // JOINTS_0 is (0, 1, 0, 0) everywhere
    const glm::vec3 expected =
        glm::vec3(w1 * (global_1 * inverse_bind[0] * p) + w2 * (global_2 * inverse_bind[1] * p));
    EXPECT_NEAR(glm::length(posed[v] - expected), 0.0f, 1e-5f) << "vertex " << v;
    // At rest both joints sit at joint_1_at, which the inverse binds do not undo: the skinned
    // rest pose is the bind mesh moved by their sum, as glTF viewers draw it (the static import
    // places the unskinned mesh by its node and differs by that much).
    const glm::vec3 moved = glm::vec3(global_1 * inverse_bind[0] * glm::vec4(0, 0, 0, 1));
    EXPECT_NEAR(glm::length(rest[v] - (glm::vec3(p) + moved)), 0.0f, 1e-6f) << "vertex " << v;
  }
  EXPECT_GT(largestGap(posed, rest), 0.1f);
}

// ---------------------------------------------------------------------------------------------
// glTF: the fish, analytically, in each container.

// Rewrites the fish's JOINTS_0 and WEIGHTS_0 through `spoil`, as new accessors.
void spoilSkin(test::GltfFile& file,
               const std::function<void(std::vector<uint16_t>&, std::vector<float>&)>& spoil) {
  std::vector<uint16_t> joints;
  std::vector<float> weights;
  test::fishSkin(test::swimmingFish(3), joints, weights);
  spoil(joints, weights);
  json& attributes = file.json["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_0"] = file.addAccessor(joints, 5123, "VEC4", joints.size() / 4);
  attributes["WEIGHTS_0"] = file.addFloats(weights, "VEC4", 4);
}

class RigImportFish : public test::CliFixture,
                      public ::testing::WithParamInterface<test::GltfContainer> {
 protected:
  fs::path writeFish(const test::GltfFile& file, const std::string& name = "fish") {
    const fs::path path =
        dir_ / (name + (GetParam() == test::GltfContainer::glb ? ".glb" : ".gltf"));
    test::writeGltf(file, path, GetParam());
    return path;
  }
};

TEST_P(RigImportFish, PosesMatchTheAnalyticAnswerBetweenKeysInEveryInterpolation) {
  const test::Fish fish = test::swimmingFish(5);
  const fs::path path = writeFish(test::fishGltf(fish));
  const Rig rig = importRig(path, true);

  // The contract: the rest pose is the static import, vertex for vertex, and the fish as written.
  const std::vector<glm::vec3> rest = restPositions(rig);
  EXPECT_LT(largestGap(rest, importAsset(path, true).positions), 1e-6f);
  EXPECT_LT(largestGap(rest, fish.positions()), 1e-6f);
  EXPECT_EQ(rig.bind_mesh.triangles, importAsset(path, true).triangles);

  ASSERT_EQ(rig.joints.size(), 5u);
  ASSERT_EQ(rig.influence_start.size(), rig.bind_mesh.positions.size() + 1);
  for (size_t v = 0; v + 1 < rig.influence_start.size(); ++v) {
    const uint32_t count = rig.influence_start[v + 1] - rig.influence_start[v];
    EXPECT_GE(count, 2u);
    EXPECT_LE(count, 4u);
    float sum = 0.0f;
    for (uint32_t i = rig.influence_start[v]; i < rig.influence_start[v + 1]; ++i)
      sum += rig.influences[i].weight;
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }

  ASSERT_EQ(rig.clips.size(), 2u);
  const int swim = rig.findClip("swim"), dart = rig.findClip("dart");
  ASSERT_EQ(swim, 0);
  ASSERT_EQ(dart, 1);
  EXPECT_DOUBLE_EQ(rig.clips[0].duration_s, 1.0);
  EXPECT_NEAR(rig.clips[1].duration_s, 1.0, 1e-6);  // keyed 0.5 s .. 1.5 s, started at 0
  const Channel& hop = rig.clips[0].channels.back();
  EXPECT_EQ(hop.interpolation, Interpolation::kStep);
  EXPECT_EQ(hop.path, ChannelPath::kTranslation);
  EXPECT_EQ(rig.nodes[hop.node].name, "joint0");
  EXPECT_EQ(rig.clips[1].channels[0].interpolation, Interpolation::kCubicSpline);
  EXPECT_FLOAT_EQ(rig.clips[1].channels[0].times.front(), 0.0f);

  for (int clip = 0; clip < 2; ++clip)
    for (double t : {0.0, 0.1, 0.37, 0.49, 0.51, 0.62, 0.9, 1.0}) {
      const std::vector<glm::vec3> posed = posedPositions(rig, samplePose(rig, size_t(clip), t));
      EXPECT_LT(largestGap(posed, test::fishPosedPositions(fish, clip, t)), 2e-6f)
          << rig.clips[size_t(clip)].name << " at " << t << " s";
      if (t > 0.0)
        EXPECT_GT(largestGap(posed, rest), 0.01f) << rig.clips[size_t(clip)].name << " at " << t;
    }
  // The step: joint 0 is up by 0.05 from 0.5 s on, not on its way there.
  const float before = posedPositions(rig, samplePose(rig, 0, 0.499))[0].y;
  const float after = posedPositions(rig, samplePose(rig, 0, 0.501))[0].y;
  EXPECT_NEAR(after - before, 0.05f, 0.005f);
}

TEST_P(RigImportFish, ClipsWithoutNamesAndWithTheSameNameAreToldApart) {
  test::Fish fish = test::swimmingFish(3);
  fish.clips.push_back(fish.clips[0]);
  test::GltfFile file = test::fishGltf(fish);
  file.json["animations"][1].erase("name");
  std::vector<std::string> warnings;
  setMeshWarningHandler([&](const std::string& line) { warnings.push_back(line); });
  const fs::path path = writeFish(file);
  const Rig rig = importRig(path, false);
  setMeshWarningHandler(nullptr);
  ASSERT_EQ(rig.clips.size(), 3u);
  EXPECT_EQ(rig.clips[0].name, "swim");
  EXPECT_EQ(rig.clips[1].name, "clip1");
  EXPECT_EQ(rig.clips[2].name, "swim_2");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(path.string()), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("'swim_2'"), std::string::npos) << warnings[0];
}

// Each malformed document is refused naming the file and the field.
TEST_P(RigImportFish, MalformedSamplersAndChannelsAreInputErrorsNamingTheField) {
  const test::Fish fish = test::swimmingFish(3);
  struct Case {
    const char* what;
    std::function<void(test::GltfFile&)> spoil;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {"input accessor out of range",
       [](test::GltfFile& f) { f.json["animations"][0]["samplers"][1]["input"] = 999; },
       {"animations[0].samplers[1].input", "accessor 999 of"}},
      {"times decreasing",
       [](test::GltfFile& f) {
         f.json["animations"][0]["samplers"][0]["input"] =
             f.addFloats({0.0f, 0.5f, 0.25f, 0.75f, 1.0f}, "SCALAR", 1);
       },
       {"animations[0].samplers[0].input", "times not increasing"}},
      {"input past its bufferView",
       [](test::GltfFile& f) {
         const int input = f.json["animations"][0]["samplers"][0]["input"];
         f.json["accessors"][size_t(input)]["count"] = 50;
       },
       {"animations[0].samplers[0].input", "run past its bufferView"}},
      {"bufferView past its buffer",
       [](test::GltfFile& f) {
         const int output = f.json["animations"][0]["samplers"][0]["output"];
         const size_t view = f.json["accessors"][size_t(output)]["bufferView"];
         f.json["bufferViews"][view]["byteLength"] = 1 << 20;
       },
       {"animations[0].samplers[0].output", "run past buffer 0"}},
      {"too few output values",
       [](test::GltfFile& f) {
         f.json["animations"][1]["samplers"][0]["output"] =
             f.addFloats(std::vector<float>(9, 0.0f), "VEC3", 3);
       },
       {"animations[1].samplers[0].output", "cubic spline"}},
      {"output of the wrong type",
       [](test::GltfFile& f) {
         f.json["animations"][0]["samplers"][0]["output"] =
             f.addFloats(std::vector<float>(15, 0.0f), "VEC3", 3);
       },
       {"animations[0].samplers[0].output", "type \"VEC3\", expected VEC4"}},
      {"unknown interpolation",
       [](test::GltfFile& f) {
         f.json["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH";
       },
       {"animations[0].samplers[0].interpolation", "SMOOTH"}},
      {"unknown path",
       [](test::GltfFile& f) {
         f.json["animations"][0]["channels"][1]["target"]["path"] = "colour";
       },
       {"animations[0].channels[1].target.path",
        "'colour' is not translation, rotation, scale or weights"}},
      {"weights of a node without morph targets",
       [](test::GltfFile& f) {
         json& swim = f.json["animations"][0];
         const int weights = f.addFloats({0.0f, 0.2f, 0.4f, 0.2f, 0.0f}, "SCALAR", 1);
         swim["samplers"].push_back({{"input", swim["samplers"][0]["input"]}, {"output", weights}});
         swim["channels"].push_back({{"sampler", swim["samplers"].size() - 1},
                                     {"target", {{"node", 1}, {"path", "weights"}}}});
       },
       {"animations[0].channels[4].target", "no morph targets"}},
      {"a target animated twice",
       [](test::GltfFile& f) { f.json["animations"][0]["channels"][1]["target"]["node"] = 1; },
       {"animations[0].channels[1].target", "an earlier channel"}},
      {"a node outside the scene",
       [](test::GltfFile& f) {
         f.json["nodes"].push_back({{"name", "stray"}});
         f.json["animations"][0]["channels"][0]["target"]["node"] = f.json["nodes"].size() - 1;
       },
       {"animations[0].channels[0].target.node", "not in the scene"}},
      {"a bone naming a node outside the scene",
       [](test::GltfFile& f) {
         f.json["nodes"].push_back({{"name", "stray"}});
         f.json["skins"][0]["joints"][2] = f.json["nodes"].size() - 1;
       },
       {"bone 'stray' names node 'stray', which the scene lacks"}},
      {"a negative skin weight",
       [](test::GltfFile& f) {
         spoilSkin(f, [](std::vector<uint16_t>&, std::vector<float>& w) { w[1] = -0.25f; });
       },
       {"meshes[0].primitives[0].attributes.WEIGHTS_0", "vertex 0 has weight -0.25", "negative"}},
      {"a vertex's skin weights summing to 0",
       [](test::GltfFile& f) {
         spoilSkin(f, [](std::vector<uint16_t>&, std::vector<float>& w) {
           std::fill(w.begin() + 20, w.begin() + 24, 0.0f);
         });
       },
       {"meshes[0].primitives[0].attributes.WEIGHTS_0", "vertex 5's weights sum to 0"}},
      {"a joint past the skin",
       [](test::GltfFile& f) {
         spoilSkin(f, [](std::vector<uint16_t>& j, std::vector<float>&) { j[0] = 7; });
       },
       {"meshes[0].primitives[0].attributes.JOINTS_0", "vertex 0 weighs joint 7 of the skin's 3"}},
      {"weights as normalized bytes",
       [](test::GltfFile& f) {
         const std::vector<uint8_t> bytes(4 * 16, 64);
         const int weights = f.addAccessor(bytes, 5121, "VEC4", 16);
         f.json["accessors"][size_t(weights)]["normalized"] = true;
         f.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights;
       },
       {"meshes[0].primitives[0].attributes.WEIGHTS_0", "misreads"}},
      {"fewer weights than joints",
       [](test::GltfFile& f) {
         f.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] =
             f.addFloats(std::vector<float>(4 * 15, 0.25f), "VEC4", 4);
       },
       {"meshes[0].primitives[0].attributes", "16 JOINTS_0 and 15 WEIGHTS_0"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    test::GltfFile file = test::fishGltf(fish);
    c.spoil(file);
    const fs::path path = writeFish(file, "spoilt");
    expectRefused([&] { importRig(path, false); }, path, c.says);
  }
}

TEST_P(RigImportFish, ASecondSetOfWeightsWarnsAndStrictRefusesIt) {
  test::GltfFile file = test::fishGltf(test::swimmingFish(3));
  json& attributes = file.json["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_1"] = attributes["JOINTS_0"];
  attributes["WEIGHTS_1"] = file.addFloats(std::vector<float>(4 * 16, 0.0f), "VEC4", 4);
  const fs::path path = writeFish(file);
  std::vector<std::string> warnings;
  setMeshWarningHandler([&](const std::string& line) { warnings.push_back(line); });
  const Rig rig = importRig(path, false);
  setMeshWarningHandler(nullptr);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(path.string() + ": meshes[0].primitives[0].attributes: a second set"),
            std::string::npos)
      << warnings[0];
  expectRefused([&] { importRig(path, true); }, path,
                {"meshes[0].primitives[0].attributes", "JOINTS_1"});
}

TEST_P(RigImportFish, NodeTransformsBecomeTranslationRotationScaleOrAreRefusedWhenSheared) {
  test::GltfFile file = test::fishGltf(test::swimmingFish(3));
  // A node hidden by a scale of 0, one flattened along y and turned, one mirrored.
  const glm::quat turn = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  file.json["nodes"].push_back(
      {{"name", "hidden"}, {"scale", {0, 0, 0}}, {"translation", {1, 2, 3}}});
  file.json["nodes"].push_back(
      {{"name", "flat"}, {"scale", {2, 0, 1}}, {"rotation", {turn.x, turn.y, turn.z, turn.w}}});
  file.json["nodes"].push_back({{"name", "mirrored"}, {"scale", {-1, 1, 1}}});
  file.json["nodes"][1]["children"] = {2, 4, 5, 6};
  const fs::path path = writeFish(file);
  const Rig rig = importRig(path, true);
  const std::vector<glm::mat4> globals = nodeGlobals(rig, restPose(rig));
  auto node = [&](const std::string& name) {
    for (size_t n = 0; n < rig.nodes.size(); ++n)
      if (rig.nodes[n].name == name) return n;
    ADD_FAILURE() << name;
    return size_t(0);
  };
  const glm::mat4 expected[3] = {
      glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
          glm::scale(glm::mat4(1.0f), glm::vec3(0.0f)),
      glm::mat4_cast(turn) * glm::scale(glm::mat4(1.0f), glm::vec3(2, 0, 1)),
      glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1))};
  const char* names[3] = {"hidden", "flat", "mirrored"};
  for (int k = 0; k < 3; ++k) {
    const glm::mat4 local = rig.nodes[node(names[k])].rest.matrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(local[c][r], expected[k][c][r], 1e-6f) << names[k];
  }
  EXPECT_EQ(globals.size(), rig.nodes.size());

  // A sheared matrix has no translation, rotation and scale.
  file.json["nodes"][6].erase("scale");
  file.json["nodes"][6]["matrix"] = {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const fs::path sheared = writeFish(file, "sheared");
  expectRefused([&] { importRig(sheared, false); }, sheared, {"node 'mirrored'", "sheared"});
}

TEST_P(RigImportFish, ASkinWithoutInverseBindsIsRefusedWhereAssimpWouldCrash) {
  test::GltfFile file = test::fishGltf(test::swimmingFish(3));
  file.json["skins"][0].erase("inverseBindMatrices");
  const fs::path path = writeFish(file);
  expectRefused([&] { importRig(path, false); }, path, {"skins[0]", "no inverseBindMatrices"});
  expectRefused([&] { importAsset(path, false); }, path, {"skins[0]", "no inverseBindMatrices"});
}

TEST_P(RigImportFish, EveryTruncatedFileIsAnInputError) {
  const fs::path whole = writeFish(test::fishGltf(test::swimmingFish(3)));
  std::ifstream in(whole, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  const fs::path cut = dir_ / ("cut" + whole.extension().string());
  if (GetParam() == test::GltfContainer::gltf_with_bin)
    fs::copy_file(dir_ / "fish.bin", dir_ / "cut.bin");
  for (size_t size = 0; size < bytes.size(); size += size < 256 ? 1 : 7) {
    std::ofstream(cut, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), std::streamsize(size));
    try {
      importRig(cut, false);
      ADD_FAILURE() << "a prefix of " << size << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(cut.string() + ": ", 0), 0u) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RigImport, RigImportFish,
                         ::testing::Values(test::GltfContainer::gltf_with_bin,
                                           test::GltfContainer::gltf_embedded,
                                           test::GltfContainer::glb),
                         [](const ::testing::TestParamInfo<test::GltfContainer>& param) {
                           switch (param.param) {
                             case test::GltfContainer::gltf_with_bin:
                               return std::string("gltf_with_bin");
                             case test::GltfContainer::gltf_embedded:
                               return std::string("gltf_embedded");
                             default:
                               return std::string("glb");
                           }
                         });

// ---------------------------------------------------------------------------------------------
// glTF: morph targets.

TEST(RigImportGltf, AnimatedMorphCubeWeightsBetweenKeysAreTheFilesKeysLerped) {
  const fs::path path =
      assimpModel("glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  const json gltf = readJson(path);
  std::ifstream bin_file(path.parent_path() / gltf["buffers"][0]["uri"].get<std::string>(),
                         std::ios::binary);
  const std::vector<std::vector<uint8_t>> buffers = {std::vector<uint8_t>(
      (std::istreambuf_iterator<char>(bin_file)), std::istreambuf_iterator<char>())};
  const json& sampler = gltf["animations"][0]["samplers"][0];
  const std::vector<float> times = accessorFloats(gltf, buffers, sampler["input"]);
  const std::vector<float> weights = accessorFloats(gltf, buffers, sampler["output"]);
  ASSERT_EQ(weights.size(), 2 * times.size());

  const Rig rig = importRig(path, true);
  ASSERT_EQ(rig.morph_targets.size(), 2u);
  EXPECT_EQ(rig.nodes[rig.morph_targets[0].node].morph_target_count, 2u);
  EXPECT_EQ(rig.morph_targets[1].index, 1u);
  EXPECT_FLOAT_EQ(rig.morph_targets[0].default_weight, 0.0f);  // the mesh's "weights"
  ASSERT_EQ(rig.clips.size(), 1u);
  EXPECT_EQ(rig.clips[0].name, "Square");
  EXPECT_NEAR(rig.clips[0].duration_s, times.back() - times.front(), 1e-6);
  EXPECT_LT(largestGap(restPositions(rig), importAsset(path, true).positions),
            1e-5f * sizeOf(restPositions(rig)));

  // Several places between keys, where both targets move.
  for (size_t k : {20u, 45u, 70u, 100u}) {
    const double t = times[k] + 0.3 * (times[k + 1] - times[k]);
    const LocalPose pose = samplePose(rig, 0, t - times.front());
    for (size_t m = 0; m < 2; ++m) {
      const float expected =
          weights[2 * k + m] + 0.3f * (weights[2 * (k + 1) + m] - weights[2 * k + m]);
      EXPECT_NEAR(pose.morph_weights[m], expected, 1e-5f) << "key " << k << " target " << m;
    }
  }
  // Morphed, the cube's vertices move by the weighted deltas, then the node's turn and scale.
  const LocalPose pose = samplePose(rig, 0, times[60] - times.front());
  EXPECT_GT(pose.morph_weights[0] + pose.morph_weights[1], 0.1f);
  EXPECT_GT(largestGap(posedPositions(rig, pose), restPositions(rig)), 0.1f);
}

// ---------------------------------------------------------------------------------------------
// Real assets through assimp's clips.

struct AssetClips {
  const char* path;
  size_t joints;
  std::vector<std::pair<std::string, double>> clips;  // names and durations (s)
};

class RigImportAssets : public ::testing::TestWithParam<AssetClips> {};

TEST_P(RigImportAssets, ListTheirClipsAndBonesAndAPosedFrameDiffersFromRest) {
  const AssetClips& c = GetParam();
  const Rig rig = importRig(assimpModel(c.path), false);
  EXPECT_EQ(rig.joints.size(), c.joints);
  ASSERT_EQ(rig.clips.size(), c.clips.size());
  const std::vector<glm::vec3> rest = restPositions(rig);
  for (size_t k = 0; k < c.clips.size(); ++k) {
    EXPECT_EQ(rig.clips[k].name, c.clips[k].first);
    EXPECT_NEAR(rig.clips[k].duration_s, c.clips[k].second, 1e-4);
    EXPECT_GT(
        largestGap(posedPositions(rig, samplePose(rig, k, 0.37 * rig.clips[k].duration_s)), rest),
        0.01f * sizeOf(rest));
  }
}

INSTANTIATE_TEST_SUITE_P(
    RigImport, RigImportAssets,
    ::testing::Values(AssetClips{"X/BCN_Epileptic.X", 54, {{"Epileptisch", 3.3}}},
                      AssetClips{"FBX/animation_with_skeleton.fbx",
                                 14,
                                 {{"Armature|ArmatureAction", 20.0 / 24.0}}},
                      AssetClips{"Collada/box_nested_animation.dae", 1, {{"Armature", 1.625}}},
                      AssetClips{"3DS/RotatingCube.3DS", 1, {{"3DSMasterAnim", 181 / 25.0}}},
                      AssetClips{"MD2/sydney.md2",
                                 1,
                                 {{"stand", 3.9},
                                  {"run", 0.5},
                                  {"attack", 0.7},
                                  {"pain", 1.1},
                                  {"jump", 0.5},
                                  {"flip", 1.1},
                                  {"salute", 1.0},
                                  {"taunt", 1.6},
                                  {"wave", 1.0},
                                  {"point", 1.1},
                                  {"crstnd", 1.8},
                                  {"crwalk", 0.5},
                                  {"crattak", 0.8},
                                  {"crpain", 0.3},
                                  {"crdeth", 0.4},
                                  {"death", 1.9}}}),
    [](const ::testing::TestParamInfo<AssetClips>& param) {
      std::string name = fs::path(param.param.path).stem().string();
      std::replace_if(
          name.begin(), name.end(), [](char ch) { return !std::isalnum((unsigned char)ch); }, '_');
      return name;
    });

// Where the file's skeleton at rest is its bind pose (or nothing is skinned), the rest pose is the
// static import vertex for vertex.
class RigImportRestPose : public ::testing::TestWithParam<const char*> {};

TEST_P(RigImportRestPose, IsTheStaticImport) {
  const fs::path path = assimpModel(GetParam());
  const Rig rig = importRig(path, false);
  const TriangleMesh mesh = importAsset(path, false);
  EXPECT_EQ(rig.bind_mesh.triangles, mesh.triangles);
  EXPECT_EQ(rig.bind_mesh.corner_uvs, mesh.corner_uvs);
  EXPECT_EQ(rig.bind_mesh.corner_colors, mesh.corner_colors);
  EXPECT_EQ(rig.bind_mesh.materials.size(), mesh.materials.size());
  const std::vector<glm::vec3> rest = restPositions(rig);
  EXPECT_LT(largestGap(rest, mesh.positions), 1e-5f * sizeOf(rest));
}

INSTANTIATE_TEST_SUITE_P(
    RigImport, RigImportRestPose,
    ::testing::Values("glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
                      "glTF2/BoxTextured-glTF/BoxTextured.gltf", "MD2/sydney.md2", "MD2/faerie.md2",
                      "3DS/RotatingCube.3DS", "3DS/CameraRollAnimWithChildObject.3ds",
                      "FBX/huesitos.fbx", "Collada/anims_with_full_rotations_between_keys.DAE",
                      "Collada/duck.dae"),
    [](const ::testing::TestParamInfo<const char*>& param) {
      std::string name = fs::path(param.param).stem().string();
      std::replace_if(
          name.begin(), name.end(), [](char ch) { return !std::isalnum((unsigned char)ch); }, '_');
      return name + "_" + std::to_string(param.index);
    });

// Where it is not, the rig poses the mesh as its format skins it and the static import places the
// unskinned mesh by its node: each difference pinned to its cause.
TEST(RigImportRestPoseDiffers, DirectXSkinsInModelSpaceWhereTheStaticImportTurnsTheMeshByItsFrame) {
  // DirectX's skinning ignores the mesh's frame: every bone's rest transform times its offset is
  // the identity, so the rest pose is the bind mesh as the file holds it, upright (y up), where
  // the static import lays it down by its frames' quarter turn.
  const fs::path path = assimpModel("X/BCN_Epileptic.X");
  const Rig rig = importRig(path, false);
  const std::vector<glm::vec3> rest = restPositions(rig);
  EXPECT_LT(largestGap(rest, rig.bind_mesh.positions), 1e-5f * sizeOf(rest));
  TriangleMesh posed, flat = importAsset(path, false);
  posed.positions = rest;
  const glm::vec3 upright = posed.bounds().size(), lying = flat.bounds().size();
  EXPECT_GT(upright.y, 2.0f * upright.z);
  EXPECT_GT(lying.z, 2.0f * lying.y);
}

TEST(RigImportRestPoseDiffers, FbxNodesHoldTheLastFrameAndTheClipStartsFromTheBindPose) {
  const fs::path path = assimpModel("FBX/animation_with_skeleton.fbx");
  const Rig rig = importRig(path, false);
  const std::vector<glm::vec3> rest = restPositions(rig), bind = importAsset(path, false).positions;
  const float size = sizeOf(bind);
  EXPECT_GT(largestGap(rest, bind), 0.01f * size);
  EXPECT_LT(largestGap(posedPositions(rig, samplePose(rig, 0, 0.0)), bind), 1e-5f * size);
  EXPECT_LT(largestGap(posedPositions(rig, samplePose(rig, 0, rig.clips[0].duration_s)), rest),
            1e-5f * size);
}

TEST(RigImportRestPoseDiffers, ColladaSkinsThroughItsBindShapeMatrixNotTheControllersNode) {
  // box_nested_animation's skin puts the box at its bind shape matrix's (-1, 1, 1) (z up), the node
  // that instances it sits at (1, -1, 0): after the file's z-up turn, every vertex is
  // (-2, 1, -2) from the static import's.
  const fs::path path = assimpModel("Collada/box_nested_animation.dae");
  const Rig rig = importRig(path, false);
  const std::vector<glm::vec3> rest = restPositions(rig),
                               placed = importAsset(path, false).positions;
  ASSERT_EQ(rest.size(), placed.size());
  for (size_t v = 0; v < rest.size(); ++v)
    EXPECT_LT(glm::length(rest[v] - placed[v] - glm::vec3(-2, 1, -2)), 1e-5f);
}

TEST(RigImportAssetsRefused, WhatAssimpCannotReadOrABoneWithoutANode) {
  // assimp 5.2.5 cannot read a colour with a leading space (Collada's <color>  0.0 ...): neither
  // import can.
  const fs::path clips = assimpModel("Collada/library_animation_clips.dae");
  expectRefused([&] { importRig(clips, false); }, clips, {"Cannot parse string"});
  expectRefused([&] { importAsset(clips, false); }, clips, {"Cannot parse string"});
  // anim_test.x weighs vertices to "joint3", a frame the file does not have.
  const fs::path bones = assimpModel("X/anim_test.x");
  expectRefused([&] { importRig(bones, false); }, bones,
                {"bone 'joint3' names node 'joint3', which the scene lacks"});
}

// A DirectX X box whose +x half (in assimp's axes) is weighed to a bone the clip lifts by 2, its
// other half to nothing.
constexpr const char* kHalfSkinnedBox = R"(xof 0303txt 0032

AnimTicksPerSecond {
 10;
}

Frame Root {
 FrameTransformMatrix {
  1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;
 }
 Frame Bone {
  FrameTransformMatrix {
   1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,1.0,0.0,0.0,1.0;;
  }
 }
 Mesh Box {
  8;
  -1.0;-1.0;-1.0;,
  -1.0;1.0;-1.0;,
  -1.0;1.0;1.0;,
  -1.0;-1.0;1.0;,
  1.0;-1.0;-1.0;,
  1.0;1.0;-1.0;,
  1.0;1.0;1.0;,
  1.0;-1.0;1.0;;
  12;
  3;0,2,1;,
  3;0,3,2;,
  3;4,5,6;,
  3;4,6,7;,
  3;0,1,5;,
  3;0,5,4;,
  3;3,6,2;,
  3;3,7,6;,
  3;1,2,6;,
  3;1,6,5;,
  3;0,4,7;,
  3;0,7,3;;
  XSkinMeshHeader {
   1;
   1;
   1;
  }
  SkinWeights {
   "Bone";
   4;
   4,
   5,
   6,
   7;
   1.0,
   1.0,
   1.0,
   1.0;
   1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,-1.0,0.0,0.0,1.0;;
  }
 }
}

AnimationSet Lift {
 Animation {
  { Bone }
  AnimationKey {
   2;
   2;
   0;3;1.0,0.0,0.0;;,
   10;3;1.0,2.0,0.0;;;
  }
 }
}
)";

class RigImportPartialSkin : public test::CliFixture {};

TEST_F(RigImportPartialSkin, VerticesNoBoneWeighsFollowTheirMeshsNode) {
  const fs::path path = write("half.x", kHalfSkinnedBox);
  const Rig rig = importRig(path, true);
  const std::vector<glm::vec3> rest = restPositions(rig);
  EXPECT_LT(largestGap(rest, importAsset(path, true).positions), 1e-6f);
  ASSERT_EQ(rig.clips.size(), 1u);
  EXPECT_EQ(rig.clips[0].name, "Lift");
  EXPECT_DOUBLE_EQ(rig.clips[0].duration_s, 1.0);  // 10 ticks at the file's 10 a second
  const std::vector<glm::vec3> lifted = posedPositions(rig, samplePose(rig, 0, 0.5));
  size_t moved = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    const glm::vec3 expected =
        rest[v] + (rest[v].x > 0.0f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(0.0f));
    EXPECT_LT(glm::length(lifted[v] - expected), 1e-6f) << "vertex " << v;
    moved += rest[v].x > 0.0f;
  }
  EXPECT_EQ(moved, rest.size() / 2);
}

TEST(RigImportAssets, AFileWithoutAnimationHasNoClipsAndFollowsItsNodes) {
  const Rig rig = importRig(assimpModel("Collada/duck.dae"), false);
  EXPECT_TRUE(rig.clips.empty());
  EXPECT_FALSE(rig.nodes.empty());
  EXPECT_EQ(rig.influence_start.size(), rig.bind_mesh.positions.size() + 1);
  for (const Joint& joint : rig.joints) EXPECT_EQ(joint.inverse_bind, glm::mat4(1.0f));
}

// ---------------------------------------------------------------------------------------------
// Quake MD2.

TEST(RigImportMd2, KeysAreAssimpsImportOfEachFrame) {
  for (const char* model : {"MD2/sydney.md2", "MD2/faerie.md2"}) {
    SCOPED_TRACE(model);
    const fs::path path = assimpModel(model);
    const Rig rig = importRig(path, false);
    const std::vector<Md2Animation> runs = md2Animations(readMd2(path).frame_names);
    ASSERT_EQ(rig.clips.size(), runs.size());
    ASSERT_EQ(runs.size(), 16u);
    uint32_t frames = 0;
    for (size_t c = 0; c < runs.size(); ++c) {
      EXPECT_EQ(rig.clips[c].name, runs[c].name);
      EXPECT_EQ(rig.clips[c].vertex_keys.times.size(), runs[c].frame_count);
      EXPECT_NEAR(rig.clips[c].duration_s, (runs[c].frame_count - 1) / kMd2FramesPerSecond, 1e-6);
      EXPECT_EQ(runs[c].first_frame, frames);
      frames += runs[c].frame_count;
    }
    EXPECT_EQ(frames, 198u);
    EXPECT_EQ(runs[1].name, "run");
    EXPECT_EQ(runs[1].frame_count, 6u);
    EXPECT_EQ(runs.back().name, "death");
    // Keys against assimp's own import of that frame, vertex for vertex.
    for (auto [clip, key] : {std::pair<size_t, size_t>{0, 0}, {1, 3}, {7, 16}, {15, 19}}) {
      Assimp::Importer importer;
      importer.SetPropertyInteger(AI_CONFIG_IMPORT_MD2_KEYFRAME, int(runs[clip].first_frame + key));
      const aiScene* scene =
          importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_SortByPType);
      ASSERT_TRUE(scene && scene->mNumMeshes == 1);
      const aiMesh& mesh = *scene->mMeshes[0];
      const std::vector<glm::vec3>& keyed = rig.clips[clip].vertex_keys.positions[key];
      ASSERT_EQ(keyed.size(), mesh.mNumVertices);
      for (unsigned v = 0; v < mesh.mNumVertices; ++v)
        ASSERT_EQ(keyed[v],
                  glm::vec3(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z))
            << "vertex " << v;
    }
    // At a key's time, the pose is that key placed by the model's root node.
    const std::vector<glm::vec3> at_key = posedPositions(rig, samplePose(rig, 1, 0.3));
    const glm::mat4 root = rig.nodes[0].rest.matrix();
    for (size_t v = 0; v < at_key.size(); v += 97)
      EXPECT_LT(
          glm::length(at_key[v] -
                      glm::vec3(root * glm::vec4(rig.clips[1].vertex_keys.positions[3][v], 1.0f))),
          1e-4f);
  }
}

// The clips are the bake's to take or leave (bake --clips, --still): the static import of an
// animated file says nothing of them.
TEST(RigImportMd2, TheStaticImportIsTheFirstFrame) {
  const fs::path path = assimpModel("MD2/sydney.md2");
  std::vector<std::string> warnings;
  setMeshWarningHandler([&](const std::string& line) { warnings.push_back(line); });
  const TriangleMesh mesh = loadMesh(path, true);
  setMeshWarningHandler(nullptr);
  EXPECT_EQ(mesh.triangles.size(), 679u);
  for (const std::string& w : warnings) EXPECT_EQ(w.find("clip"), std::string::npos) << w;
}

class RigImportMd2Hostile : public test::CliFixture {
 protected:
  std::vector<uint8_t> sydney() {
    std::ifstream in(assimpModel("MD2/sydney.md2"), std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  }
  fs::path save(const std::vector<uint8_t>& bytes) {
    const fs::path path = dir_ / "hostile.md2";
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
  }
  static void put(std::vector<uint8_t>& bytes, size_t at, uint32_t value) {
    std::memcpy(bytes.data() + at, &value, 4);
  }
};

TEST_F(RigImportMd2Hostile, EveryTruncationAndBadCountIsAnInputErrorNamingTheFile) {
  const std::vector<uint8_t> good = sydney();
  // Truncated anywhere in the header, the triangles or the frames.
  for (size_t size : {size_t(0), size_t(3), size_t(40), size_t(67), size_t(68), size_t(1000),
                      good.size() / 2, good.size() - 1}) {
    SCOPED_TRACE(size);
    const fs::path path =
        save(std::vector<uint8_t>(good.begin(), good.begin() + std::ptrdiff_t(size)));
    expectRefused([&] { readMd2(path); }, path, {});
    expectRefused([&] { importRig(path, false); }, path, {});
  }
  struct Field {
    size_t at;
    uint32_t value;
    const char* says;
  };
  for (const Field& f :
       {Field{0, 0x32504449 + 1, "IDP2"}, Field{4, 7, "version 7"}, Field{16, 8, "framesize 8"},
        Field{24, 0, "num_vertices is 0"}, Field{32, 0x10000000, "num_tris"},
        Field{40, 0x7fffffff, "num_frames"}, Field{40, 0, "num_frames is 0"},
        Field{56, 0xfffffff0, "ofs_frames"}, Field{52, 0xfffffff0, "ofs_tris"}}) {
    SCOPED_TRACE(f.says);
    std::vector<uint8_t> bytes = good;
    put(bytes, f.at, f.value);
    const fs::path path = save(bytes);
    expectRefused([&] { readMd2(path); }, path, {f.says});
    expectRefused([&] { importRig(path, false); }, path, {});
  }
  // A triangle naming a vertex past the count (assimp clamps it, with an error nobody sees).
  std::vector<uint8_t> bytes = good;
  uint32_t triangles_at;
  std::memcpy(&triangles_at, good.data() + 52, 4);
  bytes[triangles_at] = 0xff;
  bytes[triangles_at + 1] = 0x7f;
  const fs::path path = save(bytes);
  expectRefused([&] { importRig(path, false); }, path, {"MD2 triangle 0 names vertex 32767"});
}

}  // namespace
}  // namespace boxcast
