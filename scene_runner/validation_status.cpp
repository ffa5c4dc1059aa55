#include "scene_runner/validation_status.h"

#include <cstdio>

#include "runtime/vk_context.h"

namespace boxcast {

int validationStatus(const VulkanContext& ctx) {
  if (!ctx.validationEnabled() || ctx.validationErrors() == 0) return 0;
  std::fprintf(stderr, "boxcast: %u Vulkan validation errors (see above)\n", ctx.validationErrors());
  return 1;
}

}  // namespace boxcast
