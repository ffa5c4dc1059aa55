// The nearest-hit buffer: exact impostor depth without gl_FragDepth.
//
// A fragment shader that writes gl_FragDepth loses early depth testing, and on lavapipe every
// late-tested fragment was measured about 7x dearer, even one that only discards (bench_overdraw).
// Instead the impostor pass writes no depth: each hit goes into one uint64 per pixel by atomicMax,
// the reversed-Z depth bits above the packed colour, so the nearest hit wins with its colour. A
// fragment first reads that word and skips its march when its box entry is already behind it;
// with instances front to back (runtime/visibility.h) that culls nearly all hidden fragments.
//
// Per frame: seed (the meshes' depth, or zero = infinitely far) -> impostor pass in front-to-back
// batches, each after the first opened by a depth update (a full-screen triangle that writes the
// words' depths into the depth target: shaders/nearest_depth.frag, Pipelines::nearestDepth, drawn
// by the Renderer) -> the tiled pass and the small-instance pass, compute passes that raise the
// words themselves (runtime/tiled_instances.h, runtime/small_instances.h; the latter after each
// tile's farthest hit is taken, recordTileDepth) -> resolve (a compute pass writes impostor colours into
// the colour target and every depth into a buffer that is copied into the depth target).
// Afterwards both targets hold what gl_FragDepth would give. The impostors' front faces are early
// depth tested against the depth target (their depth bounds the hit's), so after each update a
// hidden box is rejected before its shader runs: on lavapipe even a shader that returns at once
// was measured to cost about a third of one that marches.
#pragma once

#include <vulkan/vulkan.h>

#include "runtime/vk_context.h"
#include "runtime/vk_descriptors.h"
#include "runtime/vk_resources.h"

namespace boxcast {

class NearestHitPass {
 public:
  // `color` (STORAGE usage) and `depth` (SAMPLED and TRANSFER_DST usage) are the frame's targets.
  NearestHitPass(const VulkanContext& ctx, const GpuImage& color, const GpuImage& depth);
  ~NearestHitPass();
  NearestHitPass(const NearestHitPass&) = delete;
  NearestHitPass& operator=(const NearestHitPass&) = delete;

  // What the impostor shader binds at BC_BINDING_NEAREST_HIT.
  const GpuBuffer& buffer() const { return nearest_; }

  // Before the impostor pass. Expects the depth target in DEPTH_ATTACHMENT_OPTIMAL after the mesh
  // pass and leaves it there; `meshes` false skips reading it (nothing was drawn).
  void recordSeed(VkCommandBuffer cmd, bool meshes) const;
  // Each 8 x 8 tile's farthest hit so far, after the buffer's words (shaders/nearest_tiles.comp):
  // between the box and tiled passes, whose hits it reads, and the small-instance pass.
  void recordTileDepth(VkCommandBuffer cmd) const;
  // After the impostor pass. Expects colour in COLOR_ATTACHMENT_OPTIMAL and depth in
  // DEPTH_ATTACHMENT_OPTIMAL; leaves both in TRANSFER_SRC_OPTIMAL.
  void recordResolve(VkCommandBuffer cmd) const;

 private:
  // One invocation per `cell` x `cell` pixels.
  void dispatch(VkCommandBuffer cmd, VkPipeline pipeline, uint32_t cell = 1) const;
  // The resolved depth buffer into the depth target, which is left in TRANSFER_DST_OPTIMAL.
  void copyDepthOut(VkCommandBuffer cmd) const;

  const VulkanContext& ctx_;
  const GpuImage& color_;
  const GpuImage& depth_;
  GpuBuffer nearest_;    // uint64 per pixel, then per 8 x 8 tile (recordTileDepth)
  GpuBuffer depth_out_;  // float per pixel, copied into the depth target
  VkSampler sampler_ = VK_NULL_HANDLE;
  PassBindings bindings_;  // the BC_NEAREST_* set, shared by the two compute pipelines
  VkPipeline seed_ = VK_NULL_HANDLE, resolve_ = VK_NULL_HANDLE, tile_depth_ = VK_NULL_HANDLE;
};

}  // namespace boxcast
