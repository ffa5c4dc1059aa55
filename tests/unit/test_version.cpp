// `--version` on the top command and on every subcommand: the version, the source revision the
// binary was built from, and the Vulkan device it would draw on; exit status 0.
#include <regex>

#include "cli_fixture.h"

namespace boxcast::test {
namespace {

class Version : public CliFixture {};

TEST_F(Version, NamesVersionRevisionAndDeviceOnEveryCommand) {
  for (const char* command : {"", "bake", "render", "demo", "inspect", "bench", "bench fill", "bench accuracy",
                              "bench instances"}) {
    SCOPED_TRACE(command);
    const CliRun r = boxcast(std::string(command) + " --version");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("^boxcast [0-9]+\\.[0-9]+\n"))) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\nrevision ([0-9a-f]{12}(-dirty)?|unknown \\(not built from a git checkout\\))\n"))) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\nvulkan device llvmpipe"))) << r.out;
    EXPECT_EQ(r.err, "");
  }
}

}  // namespace
}  // namespace boxcast::test
