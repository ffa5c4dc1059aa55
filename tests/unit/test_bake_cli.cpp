// `boxcast bake` through the real command line: batch baking with a failing mesh, the up-to-date
// skip and --force, the source hash over MTL and texture bytes, kill -9 in the middle of a bake
// (never a pack that loads half-written; an old pack stays), stale temporaries, textures that
// are missing or corrupt, open meshes, plain progress lines off a terminal, and one clear error
// line for every kind of bad input.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/mesh_writer.h"
#include "core/pack.h"
#include "cli_fixture.h"
#include "demo_scenes/shapes.h"
#include "runtime/gpu_assets.h"

namespace boxcast {
namespace {
namespace fs = std::filesystem;

using test::CliRun;

size_t countLines(const std::string& text, const std::string& containing) {
  size_t count = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) count += line.find(containing) != std::string::npos;
  return count;
}

// A closed, coloured-by-material cube with uvs, its MTL and a 4x4 PNG texture.
const char* kTexturedCube =
    "mtllib cube.mtl\nusemtl skin\n"
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "f 1/1 4/4 3/3 2/2\nf 5/1 6/2 7/3 8/4\nf 1/1 2/2 6/3 5/4\nf 2/1 3/2 7/3 6/4\nf 3/1 4/2 8/3 7/4\nf 4/1 1/2 5/3 8/4\n";

class BakeCli : public test::CliFixture {
 protected:
  void writeTexture(const std::string& name, float red) {
    std::vector<float> rgb(4 * 4 * 3, 0.5f);
    for (size_t p = 0; p < rgb.size(); p += 3) rgb[p] = red;
    auto out = OIIO::ImageOutput::create((dir_ / name).string());
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open((dir_ / name).string(), OIIO::ImageSpec(4, 4, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()));
    out->close();
  }
  void writeTexturedCube(const std::string& texture = "skin.png") {
    write("cube.obj", kTexturedCube);
    write("cube.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd " + texture + "\n");
  }

  // Starts the CLI, kills it with SIGKILL after `ms` milliseconds (or reaps it if it ended).
  void bakeAndKill(const std::vector<std::string>& args, int ms) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      std::vector<char*> argv{const_cast<char*>(BOXCAST_EXE)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      ::execv(BOXCAST_EXE, argv.data());
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }

  bool hasTemporaries(const std::string& stem) const {
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(stem + ".tmp-", 0) == 0 || name.rfind(stem + ".old-", 0) == 0) return true;
    }
    return false;
  }

  // Exit status 2 (the user's input), exactly one line on stderr and it names `what`.
  static void expectOneErrorLine(const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }

};

const char* kSmall = " --resolution 16 --cube-resolution 8";

TEST_F(BakeCli, BatchWithOneFailingMeshBakesTheOthersAndFails) {
  writeObj(makeSphere(1.0f, 16), dir_ / "ball.obj");
  writeObj(makeCube(1.0f), dir_ / "box.obj");
  write("broken.obj", "");
  const CliRun r = boxcast(std::string("bake ball.obj broken.obj box.obj -o packs") + kSmall);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, -1);
  EXPECT_EQ(countLines(r.err, "broken.obj"), 1u) << r.err;
  // The one error line (tiny bakes may add accuracy WARNING lines).
  EXPECT_EQ(countLines(r.err, "boxcast: ") - countLines(r.err, "boxcast: WARNING: "), 1u) << r.err;
  EXPECT_NE(r.err.find("broken.obj: empty file"), std::string::npos) << r.err;
  EXPECT_NO_THROW(readPack(dir_ / "packs" / "ball"));
  EXPECT_NO_THROW(readPack(dir_ / "packs" / "box"));
  EXPECT_FALSE(fs::exists(dir_ / "packs" / "broken"));
  EXPECT_EQ(countLines(r.out, "baked "), 2u) << r.out;
}

TEST_F(BakeCli, UnchangedInputIsSkippedUnlessForcedOrChanged) {
  writeObj(makeSphere(1.0f, 16), dir_ / "ball.obj");
  const std::string bake = std::string("bake ball.obj -o ball.pack") + kSmall;
  ASSERT_EQ(boxcast(bake).status, 0);
  const auto written = fs::last_write_time(dir_ / "ball.pack" / "manifest.json");
  CliRun r = boxcast(bake);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("up to date"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(dir_ / "ball.pack" / "manifest.json"), written);

  r = boxcast(bake + " --force");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err.find("up to date"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("baked ball.obj"), std::string::npos) << r.out;

  r = boxcast(bake + " --layers 6");  // a changed setting re-bakes
  EXPECT_EQ(r.err.find("up to date"), std::string::npos) << r.err;
  EXPECT_EQ(readPack(dir_ / "ball.pack").planar.layer_count, 6);

  std::ofstream(dir_ / "ball.obj", std::ios::app) << "# edited\n";  // changed bytes re-bake
  r = boxcast(bake + " --layers 6");
  EXPECT_EQ(r.err.find("up to date"), std::string::npos) << r.err;
}

TEST_F(BakeCli, EditingTheTextureOrMaterialRebakes) {
  writeTexturedCube();
  writeTexture("skin.png", 1.0f);
  const std::string bake = std::string("bake cube.obj -o cube.pack") + kSmall;
  {
    const CliRun first = boxcast(bake);
    ASSERT_EQ(first.status, 0) << first.err;
  }
  ASSERT_NE(boxcast(bake).err.find("up to date"), std::string::npos);
  writeTexture("skin.png", 0.0f);  // same size, other pixels
  CliRun r = boxcast(bake);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("up to date"), std::string::npos) << "texture edit not noticed:\n" << r.err;
  ASSERT_NE(boxcast(bake).err.find("up to date"), std::string::npos);
  write("cube.mtl", "newmtl skin\nKd 1 0 0\nmap_Kd skin.png\n");
  r = boxcast(bake);
  EXPECT_EQ(r.err.find("up to date"), std::string::npos) << "material edit not noticed:\n" << r.err;
}

TEST_F(BakeCli, KillDuringABakeNeverLeavesAPackThatLoads) {
  writeObj(makeSphere(1.0f, 400), dir_ / "big.obj");  // 320k triangles
  bakeAndKill({"bake", "big.obj", "-o", "big.pack", "--resolution", "4096", "--cube-resolution", "2048"}, 200);
  EXPECT_THROW(readPack(dir_ / "big.pack"), InputError);
}

TEST_F(BakeCli, KillDuringABakeKeepsTheOldPackUnchanged) {
  writeObj(makeSphere(1.0f, 96), dir_ / "ball.obj");
  ASSERT_EQ(boxcast("bake ball.obj -o ball.pack --representation planar --resolution 16").status, 0);
  const Pack old_pack = readPack(dir_ / "ball.pack");
  // Killed while loading, while casting rays, and (on a fast machine) while writing images.
  for (const int ms : {200, 800, 1600, 3000}) {
    SCOPED_TRACE(ms);
    bakeAndKill({"bake", "ball.obj", "-o", "ball.pack", "--resolution", "4096", "--cube-resolution", "1024"}, ms);
    const Pack now = readPack(dir_ / "ball.pack");  // must load: the old pack, or a complete new one
    if (now.manifest.settings_hash != old_pack.manifest.settings_hash) {
      EXPECT_EQ(now.planar.resolution, 4096);
      ASSERT_TRUE(now.cube);
      continue;
    }
    EXPECT_EQ(now.manifest.settings, old_pack.manifest.settings);
    EXPECT_EQ(now.planar.depth, old_pack.planar.depth);
    EXPECT_EQ(now.planar.normal, old_pack.planar.normal);
  }
  // Whatever the kills left behind (a half-written ball.pack.tmp-<pid>-*) goes with the next bake.
  ASSERT_EQ(boxcast("bake ball.obj -o ball.pack --resolution 16 --cube-resolution 8").status, 0);
  EXPECT_FALSE(hasTemporaries("ball.pack"));
}

TEST_F(BakeCli, NextBakeRemovesTemporariesOfDeadProcessesOnly) {
  writeObj(makeCube(1.0f), dir_ / "box.obj");
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);  // reaped: no process has this pid now
  const fs::path stale = dir_ / ("box.pack.tmp-" + std::to_string(dead) + "-deadbeef");
  const fs::path stale_old = dir_ / ("box.pack.old-" + std::to_string(dead) + "-deadbeef");
  const fs::path live = dir_ / ("box.pack.tmp-" + std::to_string(::getpid()) + "-cafe");  // a bake in progress
  const fs::path other = dir_ / ("other.pack.tmp-" + std::to_string(dead) + "-deadbeef");  // another target's
  for (const fs::path& p : {stale, stale_old, live, other}) {
    fs::create_directories(p);
    std::ofstream(p / "planar_depth.exr") << "half";
  }
  ASSERT_EQ(boxcast(std::string("bake box.obj -o box.pack") + kSmall).status, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_old));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_NO_THROW(readPack(dir_ / "box.pack"));
}

// The colour of the first surface the middle texel's ray meets (a face of the cube).
glm::vec3 middleAlbedo(const Pack& pack) {
  const PlanarLayers& p = pack.planar;
  const size_t middle = size_t(p.resolution / 2) * p.resolution + p.resolution / 2;
  return p.albedo.at(middle * p.layer_count);
}

// As Blender and assimp do: a texture that is missing is one warning naming it, and the mesh
// bakes with its material's colour. --strict makes it the one error line, and no pack.
TEST_F(BakeCli, MissingTextureWarnsNamingItAndBakesWithTheMaterialColour) {
  write("cube.obj", kTexturedCube);
  write("cube.mtl", "newmtl skin\nKd 0.2 0.8 0.2\nmap_Kd gone.png\n");
  const CliRun r = boxcast(std::string("bake cube.obj -o cube.pack --representation planar") + kSmall);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(countLines(r.err, "gone.png"), 1u) << r.err;
  EXPECT_NE(r.err.find("boxcast: WARNING: gone.png: texture named by cube.mtl is missing"), std::string::npos) << r.err;
  const glm::vec3 albedo = middleAlbedo(readPack(dir_ / "cube.pack"));
  EXPECT_NEAR(albedo.g, 0.8f, 0.05f);  // Kd, not the default grey
  EXPECT_NEAR(albedo.r, 0.2f, 0.05f);

  // --strict: an error, even though an up-to-date pack from the lenient bake is there.
  const CliRun strict = boxcast(std::string("bake cube.obj -o strict.pack --strict") + kSmall);
  expectOneErrorLine(strict, "gone.png");
  EXPECT_EQ(strict.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "strict.pack"));
  EXPECT_FALSE(hasTemporaries("strict.pack"));
  const CliRun again = boxcast(std::string("bake cube.obj -o cube.pack --representation planar --strict") + kSmall);
  expectOneErrorLine(again, "gone.png");
  EXPECT_EQ(again.err.find("up to date"), std::string::npos) << again.err;
}

// Material libraries written on Windows: backslashes (`mtllib mats\cube.mtl`, `map_Kd .\skin.png`)
// and a path that only held on the exporter's machine, which falls back to the file beside the MTL.
TEST_F(BakeCli, WindowsPathsInMaterialLibrariesResolve) {
  fs::create_directories(dir_ / "mats");
  writeTexture("mats/skin.png", 1.0f);  // red 1, green and blue 0.5
  const std::string cube = std::string(kTexturedCube).substr(std::string(kTexturedCube).find('\n') + 1);
  for (const std::string& map_kd : {std::string(".\\skin.png"), std::string("C:\\Users\\artist\\Desktop\\skin.png")}) {
    SCOPED_TRACE(map_kd);
    write("cube.obj", "mtllib mats\\cube.mtl\n" + cube);
    write("mats/cube.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd " + map_kd + "\n");
    fs::remove_all(dir_ / "cube.pack");
    const CliRun r = boxcast(std::string("bake cube.obj -o cube.pack --representation planar") + kSmall);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("texture"), std::string::npos) << r.err;
    const glm::vec3 albedo = middleAlbedo(readPack(dir_ / "cube.pack"));
    EXPECT_GT(albedo.r, 0.9f);  // the texture's colour, not Kd's white
    EXPECT_NEAR(albedo.g, 0.5f, 0.05f);
  }
}

TEST_F(BakeCli, CorruptTextureIsOneErrorNamingIt) {
  writeTexturedCube();
  // A PNG signature and header chunk start, then garbage: the reader must fail, not crash.
  write("skin.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x04\0\0\0\x04\x08\x02", 26) + "garbage bytes");
  const CliRun r = boxcast(std::string("bake cube.obj -o cube.pack") + kSmall);
  expectOneErrorLine(r, "skin.png");
  EXPECT_FALSE(fs::exists(dir_ / "cube.pack"));
}

TEST_F(BakeCli, OpenMeshWarnsAndStillBakes) {
  // A cube without its top face: four boundary edges.
  write("open.obj",
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
        "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const CliRun r = boxcast(std::string("bake open.obj -o open.pack") + kSmall);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(countLines(r.err, "open mesh"), 1u) << r.err;
  EXPECT_NE(r.err.find("open.obj: open mesh (4 boundary edges)"), std::string::npos) << r.err;
  EXPECT_NO_THROW(readPack(dir_ / "open.pack"));
}

TEST_F(BakeCli, ProgressIsPlainLinesWhenNotATerminal) {
  writeObj(makeSphere(1.0f, 16), dir_ / "a.obj");
  writeObj(makeCube(1.0f), dir_ / "b.obj");
  const CliRun r = boxcast(std::string("bake a.obj b.obj -o packs") + kSmall);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "bar redraws off a terminal";
  EXPECT_EQ(r.err.find("\033["), std::string::npos) << "escape codes off a terminal";
  EXPECT_EQ(r.err.find("[###"), std::string::npos);
  EXPECT_EQ(countLines(r.err, "baked a.obj -> "), 1u) << r.err;
  EXPECT_EQ(countLines(r.err, "baked b.obj -> "), 1u) << r.err;
}

// Point 9 of the issue: each kind of bad input is one error line naming the file, a non-zero
// exit and no output at all (no pack, no temporary).
TEST_F(BakeCli, EveryKindOfBadInputIsOneErrorLineAndNoOutput) {
  struct Case {
    const char* file;
    std::string text;
    const char* says;
  };
  const std::string tetra_faces = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  std::string stl_header(80, ' ');
  stl_header += std::string("\x10\0\0\0", 4);  // claims 16 triangles, holds none
  const std::vector<Case> cases = {
      {"empty.obj", "", "empty file"},
      {"nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces, "NaN"},
      {"inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces, "NaN or Inf"},
      {"flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", "zero volume"},
      {"same.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n", "zero extent"},
      {"cloud.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n",
       "no triangles"},
      {"short.ply",
       "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
       "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "claims 8 vertices"},
      {"short.off", "OFF\n4 9 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "claims 4 vertices and 9 faces"},
      {"short.stl", stl_header, "claims 16 triangles"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces + "f 1 2 9\n", "beyond the vertex count"},
      {"nomtl.obj", std::string("mtllib nowhere.mtl\n") + kTexturedCube, "nowhere.mtl"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    write(c.file, c.text);
    fs::remove_all(dir_ / "out.pack");  // so that one case's mistake does not fail the next
    const CliRun r = boxcast(std::string("bake ") + c.file + " -o out.pack" + kSmall);
    expectOneErrorLine(r, c.says);
    if (std::string(c.says).find(".mtl") == std::string::npos) {  // else the line names the MTL
      EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out.pack"));
    EXPECT_FALSE(hasTemporaries("out.pack"));
  }
}

// Points 1, 2, 5 and 6 through the command line: both representations of a torus with 8 planar
// layers, the JSON report, and inspect with --dump writing every layer as a PNG.
TEST_F(BakeCli, ReportAndInspectDumpOfATorusWithEightLayers) {
  writeObj(makeTorus(1.0f, 0.3f, 48, 24), dir_ / "torus.obj");
  const CliRun baked = boxcast("bake torus.obj -o torus.pack --layers 8 --resolution 32 --cube-resolution 16 "
                               "--report report.json");
  ASSERT_EQ(baked.status, 0) << baked.err;
  EXPECT_NE(baked.err.find("worst-view IoU"), std::string::npos) << baked.err;  // the printed report
  std::ifstream report_file(dir_ / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  for (const char* rep : {"planar", "cube"}) {
    SCOPED_TRACE(rep);
    const nlohmann::json& r = report.at("representations").at(rep);
    EXPECT_GE(r.at("lost_surface_fraction").get<double>(), 0.0);
    EXPECT_LT(r.at("lost_surface_fraction").get<double>(), 0.01);
    EXPECT_GE(r.at("max_depth_complexity").get<int>(), 2);  // a torus: in and out at least once
    EXPECT_GT(r.at("view_count").get<int>(), 0);
    EXPECT_GT(r.at("silhouette_iou").get<double>(), 0.9);
    EXPECT_LT(r.at("median_depth_error").get<double>(), 0.01);
  }
  const Pack pack = readPack(dir_ / "torus.pack");
  EXPECT_EQ(pack.planar.layer_count, 8);
  ASSERT_TRUE(pack.cube);
  EXPECT_EQ(pack.cube->layer_count, 4);
  ASSERT_EQ(boxcast("bake torus.obj -o cube8.pack --representation cube --cube-layers 8 --cube-resolution 16").status, 0);
  const Pack cube8 = readPack(dir_ / "cube8.pack");
  ASSERT_TRUE(cube8.cube);
  EXPECT_EQ(cube8.cube->layer_count, 8);
  // Two depth arrays of 6 x 16^2, 8 layers of normals and albedo, the stand-ins for the planar depth
  // and its layers 4..7.
  EXPECT_EQ(packGpuBytes(cube8, true), 6u * 16u * 16u * (2u * 8u + 2u * 4u * 8u) + 2u * 8u);

  const CliRun inspect = boxcast("inspect torus.pack --dump layers");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("  accuracy     planar: IoU "), std::string::npos) << inspect.out;
  const CliRun json = boxcast("inspect torus.pack --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out), nlohmann::json::parse(slurp(dir_ / "torus.pack" / "manifest.json")));
  for (const char* kind : {"depth", "normal", "albedo"}) {
    for (int l = 0; l < 8; ++l) {
      const fs::path png = dir_ / "layers" / ("planar_" + std::string(kind) + "_" + std::to_string(l) + ".png");
      auto in = OIIO::ImageInput::open(png.string());
      ASSERT_TRUE(in) << png;
      EXPECT_EQ(in->spec().width, 32);
      EXPECT_EQ(in->spec().height, 32);
    }
    auto cube = OIIO::ImageInput::open((dir_ / "layers" / ("cube_" + std::string(kind) + "_3.png")).string());
    ASSERT_TRUE(cube) << kind;
    EXPECT_EQ(cube->spec().height, 6 * 16);  // six faces stacked
  }
  // What the pack takes: the folder's files, and the GPU images as counted by hand. Planar: two
  // RGBA16F depth images (8 layers) of 32^2 with the pyramid 16^2 .. 1^2 (1365 texels), normals
  // and albedo RGBA8 for 8 layers, and the stand-ins for the cube map (6 texels) and its layers
  // 4..7 (1); cube: 6 faces of 16^2, depth and 4 layers of each, and the stand-ins for the planar
  // depth, its layers 4..7 and the cube map's layers 4..7 (a texel each).
  EXPECT_EQ(packGpuBytes(pack, false), 2u * 1365u * 8u + 32u * 32u * 2u * 4u * 8u + 7u * 8u);
  EXPECT_EQ(packGpuBytes(pack, true), 6u * 16u * 16u * (8u + 2u * 4u * 4u) + 3u * 8u);
  EXPECT_NE(inspect.out.find("  bytes: " + std::to_string(packDiskBytes(dir_ / "torus.pack")) + " on disk, " +
                             std::to_string(packGpuBytes(pack, false)) + " on the GPU drawn as planar layers, " +
                             std::to_string(packGpuBytes(pack, true)) + " on the GPU drawn as a cube map"),
            std::string::npos)
      << inspect.out;
  EXPECT_NE(inspect.out.find("  surface      closed"), std::string::npos) << inspect.out;
}

// Points 1 and 3: one representation only; a built-in deformation and a mesh sequence become
// animation atlases with one box for all frames.
TEST_F(BakeCli, RepresentationsDeformationsAndSequences) {
  writeObj(makeSphere(1.0f, 16), dir_ / "ball.obj");
  ASSERT_EQ(boxcast(std::string("bake ball.obj -o planar.pack --representation planar") + kSmall).status, 0);
  EXPECT_FALSE(readPack(dir_ / "planar.pack").cube);
  ASSERT_EQ(boxcast(std::string("bake ball.obj -o cube.pack --representation cube") + kSmall).status, 0);
  const Pack cube = readPack(dir_ / "cube.pack");
  EXPECT_EQ(cube.planar.resolution, 0);
  EXPECT_TRUE(cube.cube);

  ASSERT_EQ(boxcast(std::string("bake ball.obj -o swim.pack --deform swim --frame-count 4 --fps 12") + kSmall).status, 0);
  const Pack swim = readPack(dir_ / "swim.pack");
  ASSERT_TRUE(swim.manifest.animation);
  EXPECT_EQ(swim.manifest.animation->frame_count, 4);
  ASSERT_EQ(swim.manifest.animation->clips.size(), 1u);
  EXPECT_EQ(swim.manifest.animation->clips[0].frames_per_second, 12.0);
  EXPECT_EQ(swim.manifest.animation->source, "deform swim");
  EXPECT_EQ(swim.manifest.animation->planar_tiles.tile_resolution, 16);
  EXPECT_GT(swim.manifest.animation->planar_tiles.gutter, 0);
  ASSERT_TRUE(swim.cube);

  // Three frames that grow: the box must bound the largest.
  for (int f = 0; f < 3; ++f) writeObj(makeSphere(1.0f + 0.5f * static_cast<float>(f), 16), dir_ / ("seq_" + std::to_string(f) + ".obj"));
  const CliRun seq = boxcast(std::string("bake --sequence seq_%d.obj -o seq.pack") + kSmall);
  ASSERT_EQ(seq.status, 0) << seq.err;
  const Pack frames = readPack(dir_ / "seq.pack");
  ASSERT_TRUE(frames.manifest.animation);
  EXPECT_EQ(frames.manifest.animation->frame_count, 3);
  EXPECT_EQ(frames.manifest.animation->source, "sequence seq_%d.obj");
  EXPECT_LT(frames.manifest.box.min.x, -2.0f);
  EXPECT_GT(frames.manifest.box.max.y, 2.0f);
}

}  // namespace
}  // namespace boxcast
