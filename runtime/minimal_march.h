// The march-only reference of `boxcast bench fill` (issue 11: the impostor shader held within a
// factor of what its march needs): one object's planar depth layers ray-cast by a fragment shader
// that does the linear + binary search and nothing else (shaders/minimal_march.frag), over a
// full-screen triangle, timed with GPU timestamps around the pass like the impostor pass. The
// object sits at the origin, unrotated and unscaled, as bench fill draws it.
#pragma once

#include <cstdint>

#include "scene/camera.h"
#include "runtime/gpu_assets.h"
#include "runtime/gpu_frame.h"
#include "runtime/vk_context.h"
#include "runtime/vk_descriptors.h"
#include "runtime/vk_resources.h"

namespace boxcast {

class MinimalMarch {
 public:
  // `pack` stays owned by its renderer and must outlive this; it must be drawn as planar layers.
  MinimalMarch(VulkanContext& ctx, uint32_t width, uint32_t height, const GpuPack& pack, int linear_steps,
               int refine_steps);
  ~MinimalMarch();
  MinimalMarch(const MinimalMarch&) = delete;
  MinimalMarch& operator=(const MinimalMarch&) = delete;

  // Clears, marches every pixel, waits; returns the pass's GPU time in milliseconds.
  double render(const Camera& camera);
  // Pixels the last render found a hit at (read back from the colour target's alpha).
  uint64_t coveredPixels();

 private:
  VulkanContext& ctx_;
  uint32_t width_, height_;
  const GpuPack& pack_;
  GpuImage color_;
  VkSampler sampler_ = VK_NULL_HANDLE;
  PassBindings bindings_;
  VkShaderModule vert_ = VK_NULL_HANDLE, frag_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  FrameCommands frame_;  // two timestamps: before and after the pass
};

}  // namespace boxcast
