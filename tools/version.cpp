// `--version`: what was built (the project version and the source revision) and where it would
// draw (the Vulkan device a headless context picks), so a bug report carries all three.
#include "version.h"

#include "revision.h"
#include "runtime/vk_context.h"

namespace boxcast::cli {

std::string versionText() {
  std::string device;
  try {
    device = VulkanContext(ContextOptions{}).deviceName();
  } catch (const std::exception& e) {
    device = std::string("none (") + e.what() + ")";
  }
  return std::string("boxcast ") + BOXCAST_VERSION + "\nrevision " + BOXCAST_REVISION + "\nvulkan device " + device;
}

void addVersionFlag(CLI::App& app) {
  app.set_version_flag("--version", versionText, "print the version, the source revision and the Vulkan device, and exit");
  for (CLI::App* sub : app.get_subcommands({})) addVersionFlag(*sub);
}

}  // namespace boxcast::cli
