// The Vulkan instance, device and queue (one graphics queue), headless or for a window. With
// validation on (option, or BOXCAST_VALIDATION=1) every validation error is printed and counted,
// so tests can fail on any.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace boxcast {

struct ContextOptions {
  bool validation = false;
  std::vector<const char*> instance_extensions;  // e.g. what glfwGetRequiredInstanceExtensions says
  bool swapchain = false;                        // enable VK_KHR_swapchain on the device
};

class VulkanContext {
 public:
  explicit VulkanContext(const ContextOptions& options);
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queue_family_; }
  VkCommandPool commandPool() const { return command_pool_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  std::string deviceName() const { return properties_.deviceName; }
  bool validationEnabled() const { return validation_; }
  // 64-bit storage-buffer atomics in fragment shaders (enabled when the device has them).
  bool int64Atomics() const { return int64_atomics_; }
  // Validation errors reported since the context was made.
  uint32_t validationErrors() const { return validation_errors_.load(); }

  uint32_t findMemoryType(uint32_t type_bits, VkMemoryPropertyFlags flags) const;
  // Records into a one-shot command buffer, submits it and waits for it.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

  bool validation_ = false;
  bool int64_atomics_ = false;
  std::atomic<uint32_t> validation_errors_{0};
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
};

}  // namespace boxcast
