// Pieces of the command line every subcommand shares: the exit status of an error (2 the user's,
// 1 internal, 3 Vulkan).
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "runtime/vk_check.h"
#include "tools/cli_common.h"

namespace boxcast::cli {
namespace {

TEST(ExitStatus, UserErrorsTwoInternalOneVulkanThree) {
  EXPECT_EQ(exitStatusOf(InputError("mesh.obj", "empty file")), 2);
  EXPECT_EQ(exitStatusOf(VulkanError("vkCreateDevice failed")), 3);
  EXPECT_EQ(exitStatusOf(std::runtime_error("Embree: cannot create device")), 1);
  EXPECT_EQ(exitStatusOf(std::bad_alloc()), 1);
  EXPECT_EQ(errorLine(InputError("mesh.obj", "empty file")), "boxcast: mesh.obj: empty file");
  EXPECT_EQ(errorLine(VulkanError("lost")), "boxcast: Vulkan: lost");
  // A batch with both a bad file and a bug reports the bug; nothing failed is 0.
  EXPECT_EQ(worseExitStatus(0, 2), 2);
  EXPECT_EQ(worseExitStatus(2, 1), 1);
  EXPECT_EQ(worseExitStatus(1, 2), 1);
  EXPECT_EQ(worseExitStatus(1, 3), 3);
  EXPECT_EQ(worseExitStatus(3, 2), 3);
  EXPECT_EQ(worseExitStatus(0, 0), 0);
}

}  // namespace
}  // namespace boxcast::cli
