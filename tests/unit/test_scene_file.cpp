// Scene files: a full scene parses into exactly what it says; every malformed field is refused
// with the file and the field's path named.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "scene/scene.h"

namespace boxcast {
namespace {

const char* kScene = R"({
  "camera": {"eye": [0, 2, 10], "target": [0, 0, 0], "fov": 50, "near": 0.05,
             "path": [{"time": 0, "eye": [0, 2, 10], "target": [0, 0, 0]},
                      {"time": 2, "eye": [10, 2, 0], "target": [0, 1, 0]}]},
  "image": {"width": 320, "height": 200, "background": [0, 0, 0.1, 1]},
  "light": {"direction": [0, 2, 0], "color": [1, 0.9, 0.8], "ambient": 0.2},
  "meshes": [{"source": "procedural:sphere", "position": [0, -3, 0], "scale": [2, 2, 2], "albedo": [0.2, 0.3, 0.8]}],
  "packs": [{"path": "rock.pack"}, {"path": "fish.pack", "albedo": [1, 0.5, 0.2], "representation": "cube"}],
  "instances": [{"list": [{"pack": 1, "position": [1, 2, 3], "rotation": [0, 0, 1, 1], "scale": [1, 2, 1], "phase": 0.5},
                          {"position": [0, 0, 0]}]},
                {"simulation": "asteroid-ring", "count": 500, "seed": 7, "packs": [0, 1]}],
  "effects": ["animation", "shadows"],
  "march": {"method": "adaptive+secant", "linear_steps": 16, "refine_steps": 6}
})";

TEST(SceneFile, FullSceneParsesToWhatItSays) {
  const Scene s = parseScene(kScene, "scene.json");
  EXPECT_EQ(s.camera.eye, glm::vec3(0, 2, 10));
  EXPECT_FLOAT_EQ(s.camera.fov_y_degrees, 50.0f);
  EXPECT_FLOAT_EQ(s.camera.near_plane, 0.05f);
  ASSERT_EQ(s.camera_path.size(), 2u);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.background, glm::vec4(0, 0, 0.1f, 1));
  EXPECT_NEAR(glm::length(s.light.direction_to_light - glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.light.ambient, 0.2f);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].model * glm::vec4(1, 0, 0, 1), glm::vec4(2, -3, 0, 1));
  ASSERT_EQ(s.packs.size(), 2u);
  EXPECT_EQ(s.packs[1].representation, "cube");
  EXPECT_EQ(s.packs[0].albedo, glm::vec3(1.0f));
  ASSERT_EQ(s.instance_sets.size(), 2u);
  ASSERT_EQ(s.instance_sets[0].instances.size(), 2u);
  const shader::InstanceData& a = s.instance_sets[0].instances[0];
  EXPECT_EQ(glm::vec3(a.position_phase), glm::vec3(1, 2, 3));
  EXPECT_FLOAT_EQ(a.position_phase.w, 0.5f);
  EXPECT_NEAR(a.rotation.z, std::sqrt(0.5f), 1e-6f);  // normalised
  EXPECT_EQ(a.scale_pack, glm::vec4(1, 2, 1, 1));      // pack 1
  EXPECT_EQ(s.instance_sets[0].instances[1].scale_pack.w, 0.0f);  // default pack 0
  EXPECT_EQ(s.instance_sets[1].simulation, "asteroid-ring");
  EXPECT_EQ(s.instance_sets[1].count, 500u);
  EXPECT_EQ(s.instance_sets[1].packs, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(s.effects, (std::vector<std::string>{"animation", "shadows"}));
  EXPECT_EQ(s.search, SearchMethod::adaptive_secant);
  EXPECT_EQ(s.linear_steps, 16);
  EXPECT_EQ(s.refine_steps, 6);
  EXPECT_EQ(parseScene(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}})", "s.json").search,
            kDefaultSearch) << "the default search applies when a scene names none";
}

TEST(SceneFile, CameraPathInterpolatesAndHoldsAtTheEnds) {
  const Scene s = parseScene(kScene, "scene.json");
  EXPECT_EQ(cameraAt(s, -1.0).eye, glm::vec3(0, 2, 10));
  const Camera mid = cameraAt(s, 1.0);
  EXPECT_NEAR(glm::length(mid.eye - glm::vec3(5, 2, 5)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(mid.target - glm::vec3(0, 0.5f, 0)), 0.0f, 1e-5f);
  EXPECT_EQ(cameraAt(s, 100.0).eye, glm::vec3(10, 2, 0));
}

// The error names the file and this field.
void expectRefused(const std::string& json, const std::string& field) {
  try {
    parseScene(json, "bad.json");
    ADD_FAILURE() << "accepted: " << json;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.json: ", 0), 0u) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(SceneFile, EveryMalformedFieldIsNamed) {
  const std::string cam = R"("camera": {"eye": [0, 0, 5], "target": [0, 0, 0]})";
  expectRefused("{", "not valid JSON");
  expectRefused("[]", "expected an object");
  expectRefused("{}", "missing 'camera'");
  expectRefused(R"({"camera": {"eye": [0, 0], "target": [0, 0, 0]}})", "camera.eye");
  expectRefused(R"({"camera": {"eye": [0, 0, "x"], "target": [0, 0, 0]}})", "camera.eye[2]");
  expectRefused(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}})", "camera.target");
  expectRefused(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov": 200}})", "camera.fov");
  expectRefused("{" + cam + R"(, "colour": 1})", "unknown key 'colour'");
  expectRefused("{" + cam + R"(, "image": {"width": 0}})", "image.width");
  expectRefused("{" + cam + R"(, "image": {"width": 1.5}})", "image.width");
  expectRefused("{" + cam + R"(, "effects": ["glow"]})", "effects[0]");
  expectRefused("{" + cam + R"(, "packs": [{"path": ""}]})", "packs[0].path");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a", "representation": "voxels"}]})", "packs[0].representation");
  expectRefused("{" + cam + R"(, "instances": [{"list": [{"position": [0, 0, 0]}]}]})", "no packs");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"list": [{"pack": 3, "position": [0, 0, 0]}]}]})",
                "instances[0].list[0].pack");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"simulation": "rain", "count": 5, "packs": [0]}]})",
                "instances[0].simulation");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"simulation": "asteroid-ring", "count": -5, "packs": [0]}]})",
                "instances[0].count");
  expectRefused("{" + cam + R"(, "march": {"linear_steps": 0}})", "march.linear_steps");
  expectRefused("{" + cam + R"(, "march": {"method": "bisection"}})", "march.method");
  expectRefused("{" + cam + R"(, "march": {"method": 3}})", "march.method");
  expectRefused("{" + cam + R"(, "meshes": [{"source": "procedural:sphere", "scale": [1, 0, 1]}]})", "meshes[0].scale");
  // A scale of the wrong length was read as (1, 1, 1); a negative one (a mirror) is refused too.
  expectRefused("{" + cam + R"(, "meshes": [{"source": "procedural:sphere", "scale": [2, 2]}]})",
                "field 'meshes[0].scale': expected 3 numbers");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"list": [{"position": [0, 0, 0], "scale": [2, 2, 2, 2]}]}]})",
                "field 'instances[0].list[0].scale': expected 3 numbers");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"list": [{"position": [0, 0, 0], "scale": 2}]}]})",
                "instances[0].list[0].scale");
  expectRefused("{" + cam + R"(, "packs": [{"path": "a"}], "instances": [{"list": [{"position": [0, 0, 0], "scale": [-1, 1, 1]}]}]})",
                "instances[0].list[0].scale[0]");
  expectRefused(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "path": [{"time": 2, "eye": [1, 0, 0], "target": [0, 0, 0]}, {"time": 1, "eye": [2, 0, 0], "target": [0, 0, 0]}]}})",
                "camera.path[1].time");
}

// A pack's material and the scene's environment (what the ray tracer reads): what the file says,
// the defaults where it says nothing, and every bad value named by its field.
TEST(SceneFile, MaterialAndEnvironmentParseToWhatTheySay) {
  const Scene s = parseScene(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
    "packs": [{"path": "glass", "material": {"ior": 1.33, "absorption": {"colour": [0.2, 0.5, 1], "density": 3},
                                            "reflectivity": 0.5}},
              {"path": "plain"}],
    "environment": {"image": "sky.exr"}, "effects": ["refraction", "absorption"]})", "s.json");
  ASSERT_EQ(s.packs.size(), 2u);
  const Material& glass = s.packs[0].material;
  EXPECT_FLOAT_EQ(glass.ior, 1.33f);
  EXPECT_EQ(glass.absorption_colour, glm::vec3(0.2f, 0.5f, 1.0f));
  EXPECT_FLOAT_EQ(glass.absorption_density, 3.0f);
  EXPECT_FLOAT_EQ(glass.normalReflectance(), 0.5f);
  const Material& plain = s.packs[1].material;
  EXPECT_FLOAT_EQ(plain.ior, 1.5f);
  EXPECT_FLOAT_EQ(plain.absorption_density, 0.0f);
  EXPECT_FALSE(plain.reflectivity.has_value());
  EXPECT_NEAR(plain.normalReflectance(), 0.04f, 1e-7f);  // ((1.5 - 1) / (1.5 + 1))^2
  EXPECT_EQ(s.environment.image, "sky.exr");
  EXPECT_EQ(parseScene(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}})", "s.json").environment.image, "")
      << "no environment: the procedural sky";
}

// A soft light: its disc and samples as the file says (degrees in, radians kept); hard by default;
// a setting nothing would read (samples without a size, a size with one sample) is refused.
TEST(SceneFile, ASoftLightTakesBothItsSizeAndItsSamples) {
  const std::string cam = R"("camera": {"eye": [0, 0, 5], "target": [0, 0, 0]})";
  const Scene soft = parseScene("{" + cam + R"(, "light": {"angular_radius": 6, "samples": 16}})", "s.json");
  EXPECT_NEAR(soft.light.angular_radius, 6.0f * 3.14159265f / 180.0f, 1e-6f);
  EXPECT_EQ(soft.light.shadow_samples, 16);
  const Scene hard = parseScene("{" + cam + "}", "s.json");
  EXPECT_EQ(hard.light.angular_radius, 0.0f);
  EXPECT_EQ(hard.light.shadow_samples, 1);
  expectRefused("{" + cam + R"(, "light": {"samples": 16}})", "field 'light.samples': a soft light takes both");
  expectRefused("{" + cam + R"(, "light": {"angular_radius": 3}})", "field 'light.angular_radius': a soft light takes both");
  expectRefused("{" + cam + R"(, "light": {"angular_radius": 3, "samples": 0}})", "light.samples");
  expectRefused("{" + cam + R"(, "light": {"angular_radius": 3, "samples": 2.5}})", "light.samples");
  expectRefused("{" + cam + R"(, "light": {"angular_radius": 45, "samples": 8}})", "light.angular_radius");
}

TEST(SceneFile, BadMaterialEnvironmentAndEffectsAreNamed) {
  const std::string cam = R"("camera": {"eye": [0, 0, 5], "target": [0, 0, 0]})";
  const std::string pack = "{" + cam + R"(, "packs": [{"path": "a", "material": )";
  expectRefused(pack + R"({"glow": 1}}]})", "field 'packs[0].material': unknown key 'glow'");
  expectRefused(pack + R"({"ior": 1}}]})", "field 'packs[0].material.ior': expected an index of refraction above 1");
  expectRefused(pack + R"({"ior": 0.5}}]})", "field 'packs[0].material.ior'");
  expectRefused(pack + R"({"ior": "glass"}}]})", "field 'packs[0].material.ior'");
  expectRefused(pack + R"({"reflectivity": 1.5}}]})", "field 'packs[0].material.reflectivity'");
  expectRefused(pack + R"({"absorption": {"colour": [0, 2, 0]}}}]})", "field 'packs[0].material.absorption.colour[1]'");
  expectRefused(pack + R"({"absorption": {"colour": [0, 1]}}}]})", "field 'packs[0].material.absorption.colour'");
  expectRefused(pack + R"({"absorption": {"density": -1}}}]})", "field 'packs[0].material.absorption.density'");
  expectRefused(pack + R"({"absorption": {"thickness": 1}}}]})", "field 'packs[0].material.absorption': unknown key");
  expectRefused(pack + R"(3}]})", "field 'packs[0].material': expected an object");
  expectRefused("{" + cam + R"(, "environment": {"cube": "x"}})", "field 'environment': unknown key 'cube'");
  expectRefused("{" + cam + R"(, "environment": {"image": ""}})", "field 'environment.image'");
  expectRefused("{" + cam + R"(, "environment": {"image": 4}})", "field 'environment.image'");
  expectRefused("{" + cam + R"(, "environment": {"faces": ["a", "b"]}})", "field 'environment.faces': expected six images");
  expectRefused("{" + cam + R"(, "environment": {"faces": ["a", "b", "c", "d", "", "f"]}})", "field 'environment.faces[4]'");
  expectRefused("{" + cam + R"(, "environment": {"image": "e", "faces": ["a", "b", "c", "d", "e", "f"]}})",
                "field 'environment.faces': an environment is one image or six faces, not both");
  expectRefused("{" + cam + R"(, "effects": ["shadows", "glow"]})", "field 'effects[1]': unknown effect 'glow'");
}

TEST(SceneFile, EffectFlagListsAreCheckedByName) {
  EXPECT_EQ(parseEffectList("shadows,refraction", "--effects"), (std::vector<std::string>{"shadows", "refraction"}));
  EXPECT_TRUE(parseEffectList("", "--effects").empty());
  for (const char* bad : {"glow", "shadows,", ",shadows", "shadows,shadows", "Shadows"}) {
    SCOPED_TRACE(bad);
    try {
      parseEffectList(bad, "--effects");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--effects: ", 0), 0u) << e.what();
    }
  }
}

TEST(SceneFile, LoadSceneResolvesPathsAgainstTheScenesFolderAndNamesAMissingFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("boxcast_scene_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.json") << kScene;
  const Scene s = loadScene(dir / "s.json");
  EXPECT_EQ(s.packs[0].path, (dir / "rock.pack").string());
  EXPECT_EQ(s.meshes[0].source, "procedural:sphere");  // procedural names stay as they are
  std::ofstream(dir / "env.json") << R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
                                          "environment": {"image": "no_such_sky.exr"}})";
  try {
    loadScene(dir / "env.json");
    ADD_FAILURE() << "a missing environment image was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'environment.image': no such file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir / "no_such_sky.exr").string()), std::string::npos) << e.what();
  }
  // Six faces resolve against the folder too, and a missing one is named by its index.
  for (const char* face : {"px.exr", "nx.exr", "py.exr", "ny.exr", "pz.exr"}) std::ofstream(dir / face) << "x";
  std::ofstream(dir / "faces.json") << R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
      "environment": {"faces": ["px.exr", "nx.exr", "py.exr", "ny.exr", "pz.exr", "nz.exr"]}})";
  try {
    loadScene(dir / "faces.json");
    ADD_FAILURE() << "a missing cube face was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'environment.faces[5]': no such file '" + (dir / "nz.exr").string()),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "nz.exr") << "x";
  const Scene faces = loadScene(dir / "faces.json");
  ASSERT_EQ(faces.environment.faces.size(), 6u);
  EXPECT_EQ(faces.environment.faces[0], (dir / "px.exr").string());
  EXPECT_FALSE(faces.environment.procedural());
  std::filesystem::remove_all(dir);
  EXPECT_THROW(loadScene("/nonexistent/scene.json"), InputError);
  try {
    loadScene("/nonexistent/scene.json");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace boxcast

namespace boxcast {
namespace {

const char* kFlockScene = R"({
  "camera": {"eye": [0, 2, 40], "target": [0, 0, 0]},
  "packs": [{"path": "fish.pack"}, {"path": "bird.pack"}],
  "instances": [{"simulation": "flock", "count": 2500, "seed": 9, "packs": [0, 1],
                 "radii": {"neighbour": 3, "separation": 1},
                 "weights": {"separation": 5, "alignment": 1.5, "cohesion": 0.5, "walls": 30, "obstacles": 50, "predator": 20},
                 "speed": {"min": 1, "max": 4}, "max_acceleration": 9, "time_step": 0.01, "wall_margin": 3, "settle": 2,
                 "domain": {"min": [-20, -5, -20], "max": [20, 5, 20]},
                 "obstacles": [{"centre": [0, 0, 0], "radius": 2}, {"centre": [5, 1, 5], "radius": 1.5}],
                 "predator": {"released": true, "speed": 6, "radius": 7},
                 "scale": {"min": 0.5, "max": 1.5}}]
})";

TEST(SceneFile, FlockParametersParseToWhatTheySay) {
  const Scene s = parseScene(kFlockScene, "flock.json");
  ASSERT_EQ(s.instance_sets.size(), 1u);
  const SceneInstanceSet& set = s.instance_sets[0];
  EXPECT_EQ(set.simulation, "flock");
  EXPECT_EQ(set.count, 2500u);
  EXPECT_EQ(set.seed, 9u);
  EXPECT_EQ(set.packs, (std::vector<uint32_t>{0, 1}));
  const FlockSettings& f = set.flock;
  EXPECT_FLOAT_EQ(f.neighbour_radius, 3.0f);
  EXPECT_FLOAT_EQ(f.separation_radius, 1.0f);
  EXPECT_FLOAT_EQ(f.separation_weight, 5.0f);
  EXPECT_FLOAT_EQ(f.alignment_weight, 1.5f);
  EXPECT_FLOAT_EQ(f.cohesion_weight, 0.5f);
  EXPECT_FLOAT_EQ(f.wall_weight, 30.0f);
  EXPECT_FLOAT_EQ(f.obstacle_weight, 50.0f);
  EXPECT_FLOAT_EQ(f.predator_weight, 20.0f);
  EXPECT_FLOAT_EQ(f.min_speed, 1.0f);
  EXPECT_FLOAT_EQ(f.max_speed, 4.0f);
  EXPECT_FLOAT_EQ(f.max_acceleration, 9.0f);
  EXPECT_DOUBLE_EQ(f.time_step, 0.01);
  EXPECT_FLOAT_EQ(f.wall_margin, 3.0f);
  EXPECT_DOUBLE_EQ(f.settle_s, 2.0);
  EXPECT_EQ(f.domain_min, glm::vec3(-20, -5, -20));
  EXPECT_EQ(f.domain_max, glm::vec3(20, 5, 20));
  ASSERT_EQ(f.obstacles.size(), 2u);
  EXPECT_EQ(f.obstacles[1].centre, glm::vec3(5, 1, 5));
  EXPECT_FLOAT_EQ(f.obstacles[1].radius, 1.5f);
  EXPECT_TRUE(f.predator);
  EXPECT_FLOAT_EQ(f.predator_speed, 6.0f);
  EXPECT_FLOAT_EQ(f.predator_radius, 7.0f);
  EXPECT_FLOAT_EQ(f.min_scale, 0.5f);
  EXPECT_FLOAT_EQ(f.max_scale, 1.5f);
}

TEST(SceneFile, EveryBadFlockValueIsNamed) {
  const std::string head = R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "packs": [{"path": "a"}], "instances": [{"simulation": "flock", "count": 10, "packs": [0], )";
  auto refused = [&](const std::string& fields, const std::string& field) {
    SCOPED_TRACE(fields);
    try {
      parseScene(head + fields + "}]}", "flock.json");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("flock.json"), std::string::npos) << what;
      EXPECT_NE(what.find(field), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
    }
  };
  refused(R"("radii": {"neighbour": 0})", "instances[0].radii.neighbour");
  refused(R"("radii": {"neighbour": 1, "separation": 2})", "instances[0].radii.separation");
  refused(R"("radii": {"sight": 1})", "unknown key 'sight'");
  refused(R"("weights": {"cohesion": -1})", "instances[0].weights.cohesion");
  refused(R"("weights": {"alignment": "lots"})", "instances[0].weights.alignment");
  refused(R"("speed": {"min": 5, "max": 2})", "instances[0].speed.min");
  refused(R"("speed": {"max": 0})", "instances[0].speed.max");
  refused(R"("time_step": 0)", "instances[0].time_step");
  refused(R"("settle": -1)", "instances[0].settle");
  refused(R"("domain": {"min": [0, 0, 0], "max": [10, 0, 10]})", "instances[0].domain.max");
  refused(R"("domain": {"min": [0, 0, 0]})", "missing 'max'");
  refused(R"("domain": {"min": [-1e6, -1e6, -1e6], "max": [1e6, 1e6, 1e6]})", "grid cells");
  refused(R"("obstacles": [{"centre": [0, 0, 0], "radius": 0}])", "instances[0].obstacles[0].radius");
  refused(R"("obstacles": [{"centre": [0, 0], "radius": 1}])", "instances[0].obstacles[0].centre");
  refused(R"("predator": {"released": 1})", "instances[0].predator.released");
  refused(R"("scale": {"min": 2, "max": 1})", "instances[0].scale.min");
  refused(R"("seed": -1)", "instances[0].seed");
  refused(R"("flap": 1)", "unknown key 'flap'");
  // The ring takes none of the flock's keys.
  try {
    parseScene(R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "packs": [{"path": "a"}], "instances": [{"simulation": "asteroid-ring", "count": 10, "packs": [0], "radii": {}}]})",
               "ring.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'radii'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace boxcast
