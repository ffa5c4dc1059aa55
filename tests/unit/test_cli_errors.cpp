// Bad input through the real command line: one error line on stderr naming the file (or flag)
// and the problem, exit status 2 (what the user gave wrong), and no pack left behind. Flags that
// the run would ignore are refused the same way.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using boxcast::test::CliRun;

class CliErrors : public boxcast::test::CliFixture {
 protected:
  // Exactly one line, naming `what`, exit status 2.
  void expectOneLineError(const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }

  // No pack, finished or temporary, anywhere in the folder.
  void expectNoPack() {
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(name.find("out"), std::string::npos) << "left behind: " << name;
    }
  }

};

TEST_F(CliErrors, MissingMeshFile) {
  const CliRun r = boxcast("bake missing.obj -o out.pack");
  expectOneLineError(r, "missing.obj");
  expectNoPack();
}

TEST_F(CliErrors, EmptyMeshFile) {
  write("empty.obj", "");
  expectOneLineError(boxcast("bake empty.obj -o out.pack"), "empty.obj");
  expectNoPack();
}

TEST_F(CliErrors, MalformedMeshFile) {
  write("garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1 2\n");
  expectOneLineError(boxcast("bake garbage.ply -o out.pack"), "garbage.ply");
  expectNoPack();
}

TEST_F(CliErrors, MeshWithoutTriangles) {
  write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
  expectOneLineError(boxcast("bake points.obj -o out.pack"), "points.obj");
  expectNoPack();
}

TEST_F(CliErrors, BinaryJunkWithMeshExtension) {
  write("junk.stl", std::string("\x01\x02\x03\xff\xfe", 5));
  expectOneLineError(boxcast("bake junk.stl -o out.pack"), "junk.stl");
  expectNoPack();
}

TEST_F(CliErrors, UnknownMeshExtension) {
  write("mesh.xyz", "v 0 0 0\n");
  expectOneLineError(boxcast("bake mesh.xyz -o out.pack"), "mesh.xyz");
  expectNoPack();
}

TEST_F(CliErrors, BadAxisFlag) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  expectOneLineError(boxcast("bake tri.obj -o out.pack --axis w"), "--axis");
  expectNoPack();
}

TEST_F(CliErrors, BadCubeLayersFlag) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const CliRun r = boxcast("bake tri.obj -o out.pack --cube-layers 6");
  expectOneLineError(r, "--cube-layers: expected 4 or 8");
  EXPECT_EQ(r.status, 2);
  expectNoPack();
}

TEST_F(CliErrors, UnknownFlag) {
  expectOneLineError(boxcast("bake a.obj -o out.pack --no-such-flag"), "--no-such-flag");
}

TEST_F(CliErrors, RenderMissingPack) {
  expectOneLineError(boxcast("render --pack nowhere.pack --out x.png"), "nowhere.pack");
}

TEST_F(CliErrors, RenderUnknownSearchMethod) {
  fs::create_directories(dir_ / "p");
  expectOneLineError(boxcast("render --pack p --search bisection --out x.png"), "--search");
}

TEST_F(CliErrors, RenderBadEye) {
  fs::create_directories(dir_ / "p");
  expectOneLineError(boxcast("render --pack p --eye 1,2 --out x.png"), "--eye");
}

// The same exit status in every command, by whose fault it is: 2 for the user's input, 1 for an
// internal failure (here a full disk: the pack's images cannot be written), 3 for Vulkan (here no
// driver). bake turned every failure into 2.
TEST_F(CliErrors, ExitStatusSaysWhoseFaultItIs) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  write("empty.obj", "");
  EXPECT_EQ(boxcast("bake empty.obj -o out.pack").status, 2);
  // 1 KiB per file at most, and writing past it fails instead of killing the process (SIGXFSZ).
  const std::string full_disk = "cd '" + dir_.string() + "' && bash -c \"trap '' XFSZ; ulimit -f 1; exec '" +
                                BOXCAST_EXE + "' bake tri.obj -o out.pack --resolution 16 --cube-resolution 8\"" +
                                " > stdout.txt 2> stderr.txt";
  const int raw = std::system(full_disk.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = slurp(dir_ / "stderr.txt");
  fs::remove(dir_ / "stdout.txt");
  fs::remove(dir_ / "stderr.txt");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find("write failed"), std::string::npos) << r.err;
  expectNoPack();

  ASSERT_EQ(boxcast("bake tri.obj -o p.pack --resolution 16 --cube-resolution 8").status, 0);
  // Without a driver the loader itself reports to the validation messenger: leave the layers off.
  // (Under ASan, what the loader keeps after a failed vkCreateInstance is not ours to free.)
  const CliRun no_driver =
      boxcast("render --pack p.pack --out x.png",
              "BOXCAST_VALIDATION=0 VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json "
              "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\"");
  EXPECT_EQ(no_driver.status, 3) << no_driver.err;
  EXPECT_EQ(no_driver.err.rfind("boxcast: Vulkan: ", 0), 0u) << no_driver.err;
  EXPECT_EQ(no_driver.err.find('\n'), no_driver.err.size() - 1) << no_driver.err;
}

// Each of these was silently ignored: now each is refused before any work, naming the flag.
// The flock's own values: one line naming the flag or the scene file's field, exit 2, before any
// bake or render.
TEST_F(CliErrors, BadFlockValuesAreNamed) {
  write("flock.json", R"({"camera": {"eye": [0, 0, 50], "target": [0, 0, 0]}, "packs": [{"path": "p"}],
    "instances": [{"simulation": "flock", "count": 100, "packs": [0], "radii": {"neighbour": 1, "separation": 3}}]})");
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      {"demo flock --boids 0", "boxcast: --boids"},
      {"demo flock --boids 5000000", "boxcast: --boids"},
      {"demo flock --predator-at -1", "boxcast: --predator-at"},
      {"demo shoal", "boxcast: demo: unknown scene 'shoal'"},
      {"render flock.json --out x.png", "flock.json: field 'instances[0].radii.separation'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    expectOneLineError(boxcast(c.args), c.names);
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
}

TEST_F(CliErrors, FlagsTheRunWouldIgnoreAreRefused) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  write("scene.json", R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}})");
  fs::create_directories(dir_ / "p");
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      // bake: an animation is a sequence or a deformation; its flags mean nothing for a still mesh
      {"bake tri.obj -o out.pack --sequence tri_%d.obj --deform swim", "boxcast: --sequence"},
      {"bake tri.obj -o out.pack --frame-count 4", "boxcast: --frame-count"},
      {"bake tri.obj -o out.pack --fps 12", "boxcast: --fps"},
      {"bake tri.obj -o out.pack --deform swim --fps 12.5", "--fps = 12.5"},  // CLI11 words it so
      // render SCENE: the scene gives the camera, the packs and the meshes
      {"render scene.json --out x.png --mode splat", "boxcast: --mode"},
      {"render scene.json --out x.png --representation cube", "boxcast: --representation"},
      {"render scene.json --out x.png --eye 1,2,3", "boxcast: --eye"},
      {"render scene.json --out x.png --target 0,0,0", "boxcast: --target"},
      {"render scene.json --out x.png --fov 30", "boxcast: --fov"},
      {"render scene.json --out x.png --mesh tri.obj", "boxcast: --mesh"},
      {"render --pack p --out x.png --mesh tri.obj", "boxcast: --mesh"},  // the impostor ignores it
      // a window writes no images or statistics; a screenshot needs a window
      {"render --pack p --window --out x.png", "boxcast: --out"},
      {"render --pack p --window --depth-out d.exr", "boxcast: --depth-out"},
      {"render --pack p --window --stats", "boxcast: --stats:"},
      {"render --pack p --window --stats-json s.json", "boxcast: --stats-json"},
      {"render --pack p --out x.png --screenshot s.png", "boxcast: --screenshot"},
      {"render --pack p --out x.png --occlusion-batches 4 --no-depth-output", "boxcast: --occlusion-batches"},
      {"demo --window --out x.png", "boxcast: --out"},
      {"demo --screenshot s.png", "boxcast: --screenshot"},
      // the flock's count is --boids, the ring's --instances; the predator key is the window's
      {"demo flock --instances 5", "boxcast: --instances"},
      {"demo --boids 5", "boxcast: --boids"},
      {"demo --predator-at 1", "boxcast: --predator-at"},
      {"demo flock --window --predator-at 1", "boxcast: --predator-at"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = boxcast(c.args);
    expectOneLineError(r, c.names);
    expectNoPack();
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
}

}  // namespace
