// Bad input through the real command line: one error line on stderr naming the file (or flag)
// and the problem, a non-zero exit status, and no pack left behind.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int status = -1;
  std::string err;
};

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boxcast_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  CommandResult boxcast(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string("cd '") + dir_.string() + "' && '" + BOXCAST_EXE + "' " +
                            args + " > /dev/null 2> '" + err.string() + "'";
    CommandResult r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
  }

  // Exactly one line, naming `what`, non-zero exit.
  void expectOneLineError(const CommandResult& r, const std::string& what) {
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, -1) << "crashed";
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

  fs::path dir_;
};

TEST_F(CliErrors, MissingMeshFile) {
  const CommandResult r = boxcast("bake missing.obj -o out.pack");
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

TEST_F(CliErrors, UnknownFlag) {
  expectOneLineError(boxcast("bake a.obj -o out.pack --no-such-flag"), "--no-such-flag");
}

TEST_F(CliErrors, RenderMissingPack) {
  expectOneLineError(boxcast("render --pack nowhere.pack --out x.png"), "nowhere.pack");
}

TEST_F(CliErrors, RenderBadEye) {
  fs::create_directories(dir_ / "p");
  expectOneLineError(boxcast("render --pack p --eye 1,2 --out x.png"), "--eye");
}

}  // namespace
