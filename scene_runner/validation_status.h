// With the validation layers on (BOXCAST_VALIDATION=1), any error they reported fails the run:
// images made by a run that misused Vulkan cannot be trusted.
#pragma once

namespace boxcast {

class VulkanContext;

// 0, or 1 after one line on stderr (the same line and status for every command and bench).
int validationStatus(const VulkanContext& ctx);

}  // namespace boxcast
