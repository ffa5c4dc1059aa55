// VK_CHECK stays on in release: a failed Vulkan call is a bug or a broken device, never user
// input, so it throws with the call, the VkResult's name, file and line.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace boxcast {

const char* vkResultName(VkResult result);

class VulkanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throwVulkanError(const char* call, VkResult result, const char* file, int line);

}  // namespace boxcast

#define VK_CHECK(call)                                                         \
  do {                                                                         \
    VkResult vk_check_result_ = (call);                                        \
    if (vk_check_result_ != VK_SUCCESS)                                        \
      ::boxcast::throwVulkanError(#call, vk_check_result_, __FILE__, __LINE__); \
  } while (0)
