// Buffers and images: plain structs and free functions with explicit parameters (after niagara).
#pragma once

#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "runtime/vk_context.h"

namespace boxcast {

struct GpuBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // host-visible buffers stay mapped for their lifetime
};

// Host-visible, coherent and mapped: uploads are memcpy. (On lavapipe all memory is host memory;
// on a discrete GPU the per-frame instance buffer wants exactly this too.)
GpuBuffer createBuffer(const VulkanContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage);
void destroyBuffer(const VulkanContext& ctx, GpuBuffer& buffer);

struct GpuImage {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  uint32_t width = 0, height = 0, layers = 1;
  uint32_t levels = 1;  // mip levels (a planar pack's skip pyramid; 1 elsewhere)
};

// The view covers every layer and mip level.
GpuImage createImage(const VulkanContext& ctx, uint32_t width, uint32_t height, uint32_t layers,
                     VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                     VkImageViewType view_type, uint32_t levels = 1);
void destroyImage(const VulkanContext& ctx, GpuImage& image);

// Copies tightly packed texels (all layers, layer after layer) into `image` and leaves it in
// SHADER_READ_ONLY_OPTIMAL.
void uploadImage(const VulkanContext& ctx, GpuImage& image, const void* texels, size_t bytes);
// The same with the copy regions given (offsets into `texels`): one per mip level, say.
void uploadImage(const VulkanContext& ctx, GpuImage& image, const void* texels, size_t bytes,
                 std::span<const VkBufferImageCopy> regions);
// Copies layer 0, level 0 of `image`, which must be in TRANSFER_SRC_OPTIMAL, into `out` (tightly
// packed, `bytes` long). Waits for the queue: for tests and offline output, not per frame.
void readImage(const VulkanContext& ctx, const GpuImage& image, void* out, size_t bytes);

// One image layout transition of every layer and level (synchronization2).
void imageBarrier(VkCommandBuffer cmd, const GpuImage& image, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                  VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
// A global memory dependency, for buffers (synchronization2).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

uint32_t bytesPerTexel(VkFormat format);

}  // namespace boxcast
