// The fill-rate ceiling of a device, for `boxcast bench fill`: full-screen triangles with a
// fragment shader that writes one constant (shaders/fill_ceiling.frag), no depth, timed with GPU
// timestamps around the pass. Whatever an impostor shader does, it cannot fill faster than this.
#pragma once

#include <cstdint>

#include "runtime/gpu_frame.h"
#include "runtime/vk_context.h"
#include "runtime/vk_resources.h"

namespace boxcast {

class FillCeiling {
 public:
  FillCeiling(VulkanContext& ctx, uint32_t width, uint32_t height);
  ~FillCeiling();
  FillCeiling(const FillCeiling&) = delete;
  FillCeiling& operator=(const FillCeiling&) = delete;

  // Clears the target and draws `layers` full-screen triangles on top of each other (each pixel
  // shaded `layers` times); waits and returns the pass's GPU time in milliseconds.
  double render(uint32_t layers = 1);
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }

 private:
  VulkanContext& ctx_;
  uint32_t width_, height_;
  GpuImage color_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkShaderModule vert_ = VK_NULL_HANDLE, frag_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  FrameCommands frame_;  // two timestamps: before and after the pass
};

}  // namespace boxcast
