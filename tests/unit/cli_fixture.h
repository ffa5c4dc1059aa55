// A scratch folder per test and a way to run the real `boxcast` binary in it (BOXCAST_EXE), for
// the tests that check what users see: exit status, stdout, stderr. Every run has the Vulkan
// validation layers on, and a validation error in one fails the test (whatever it exits with).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace boxcast::test {

struct CliRun {
  int status = -1;  // exit status; -1 if it did not exit (a crash)
  std::string out, err;
};

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("boxcast_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  static std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  // Runs `boxcast ARGS` in the scratch folder, with the validation layers on and `env`
  // (NAME=VALUE ...) in its environment.
  CliRun boxcast(const std::string& args, const std::string& env = "") {
    const std::string cmd = "cd '" + dir_.string() + "' && BOXCAST_VALIDATION=1 " + env + " '" + BOXCAST_EXE +
                            "' " + args + " > stdout.txt 2> stderr.txt";
    CliRun r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    std::filesystem::remove(dir_ / "stdout.txt");
    std::filesystem::remove(dir_ / "stderr.txt");
    if (env.find("BOXCAST_VALIDATION_SELF_TEST") == std::string::npos) {
      EXPECT_EQ(r.err.find("vulkan validation error"), std::string::npos) << "boxcast " << args << ":\n" << r.err;
    }
    return r;
  }

  std::filesystem::path dir_;
};

}  // namespace boxcast::test
