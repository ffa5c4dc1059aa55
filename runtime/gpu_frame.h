// What every offscreen pass here does each frame (the renderer and the benchmark passes in
// runtime/instanced_meshes.h and runtime/fill_ceiling.h): one command buffer recorded anew, a fence
// to wait on it, timestamp queries around the passes (every pass is timed), and the transitions
// of a colour target and a reversed-Z depth target around dynamic rendering.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "runtime/vk_context.h"
#include "runtime/vk_resources.h"

namespace boxcast {

inline constexpr uint32_t kMaxFrameTimestamps = 6;

struct FrameCommands {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkQueryPool timestamps = VK_NULL_HANDLE;
  uint32_t timestamp_count = 0;  // at most kMaxFrameTimestamps
};

// GPU timestamps read back after a frame.
struct FrameTimestamps {
  std::array<uint64_t, kMaxFrameTimestamps> ticks{};
  double ms_per_tick = 0.0;
  // Milliseconds between timestamps `from` and `to`.
  double ms(uint32_t from, uint32_t to) const {
    return double(ticks[to] - ticks[from]) * ms_per_tick;
  }
};

FrameCommands createFrameCommands(const VulkanContext& ctx, uint32_t timestamp_count);
// Expects the device idle.
void destroyFrameCommands(const VulkanContext& ctx, FrameCommands& frame);

// Resets and begins the command buffer (one submission) and resets the timestamp queries.
VkCommandBuffer beginFrame(const FrameCommands& frame);
// Timestamp `index`, written once all commands recorded before it have finished.
void writeTimestamp(const FrameCommands& frame, uint32_t index);
// Ends and submits the command buffer, waits for it and reads the timestamps. The submission waits
// on `wait` (a window's acquired swapchain image) before its transfers and signals `signal`.
FrameTimestamps submitFrameAndWait(const VulkanContext& ctx, const FrameCommands& frame,
                                   std::span<const VkSemaphore> wait = {},
                                   std::span<const VkSemaphore> signal = {});

// At a frame's start: the colour target and `depth` (if not null) to attachment layouts. Whatever
// the last frame left in them is dropped; the first pass clears them.
void prepareTargets(VkCommandBuffer cmd, const GpuImage& color, const GpuImage* depth);
// Dynamic rendering into the whole colour target and `depth` (if not null), viewport and scissor
// set to match: cleared (colour to `clear_color`, depth to 0, infinitely far under reversed-Z) or,
// for a later pass of the frame, loaded.
void beginTargetRendering(VkCommandBuffer cmd, const GpuImage& color, const GpuImage* depth,
                          bool clear, glm::vec4 clear_color = glm::vec4(0.0f));
// After the last pass: both targets to TRANSFER_SRC_OPTIMAL, for readback or a blit.
void finishTargets(VkCommandBuffer cmd, const GpuImage& color, const GpuImage& depth);

// Zeroes the debug counters (count_fragments variants) before the fragment shaders that add to
// them.
void resetCounters(VkCommandBuffer cmd, const GpuBuffer& counters);

}  // namespace boxcast
