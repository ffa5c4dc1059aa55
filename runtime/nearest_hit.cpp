#include "runtime/nearest_hit.h"

#include "bindings.h"
#include "runtime/graphics_pipeline.h"
#include "runtime/vk_check.h"
#include "runtime/vk_descriptors.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "nearest_resolve_comp_spv.h"
#include "nearest_seed_comp_spv.h"
#include "nearest_tiles_comp_spv.h"

namespace boxcast {
namespace {

constexpr uint32_t kGroup = 8;  // local_size of the compute shaders
constexpr uint32_t kTile = 8;   // nearest_tiles.comp's tiles

template <size_t N>
VkPipeline createComputePipeline(VkDevice device, VkPipelineLayout layout,
                                 const uint32_t (&code)[N]) {
  VkShaderModule module = createShaderModule(device, code);
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.layout = layout;
  VkPipeline pipeline;
  VkResult result = vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  vkDestroyShaderModule(device, module, nullptr);
  VK_CHECK(result);
  return pipeline;
}

constexpr VkPipelineStageFlags2 kDepthTests =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
constexpr VkAccessFlags2 kDepthAccess =
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
constexpr VkAccessFlags2 kStorage =
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;

// After a compute pass over the buffer (the seed, a depth update): the depth target, in `layout`
// after `stage` and `access`, goes back to the impostor pass's depth tests, and the buffer the
// compute pass wrote or read (`buffer_access`) to its fragments.
void returnToImpostorPass(VkCommandBuffer cmd, const GpuImage& depth, VkImageLayout layout,
                          VkPipelineStageFlags2 stage, VkAccessFlags2 access,
                          VkAccessFlags2 buffer_access) {
  imageBarrier(cmd, depth, layout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, stage, access,
               kDepthTests, kDepthAccess);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, buffer_access,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, kStorage);
}

}  // namespace

NearestHitPass::NearestHitPass(const VulkanContext& ctx, const GpuImage& color,
                               const GpuImage& depth)
    : ctx_(ctx), color_(color), depth_(depth) {
  VkDevice device = ctx.device();
  const VkDeviceSize pixels = VkDeviceSize(color.width) * color.height;
  const VkDeviceSize tiles = VkDeviceSize((color.width + kTile - 1) / kTile) * ((color.height + kTile - 1) / kTile);
  nearest_ = createBuffer(ctx, (pixels + tiles) * sizeof(uint64_t),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  depth_out_ = createBuffer(ctx, pixels * sizeof(float),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);

  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW =
      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VK_CHECK(vkCreateSampler(device, &sampler, nullptr, &sampler_));

  const VkShaderStageFlags compute = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorSetLayoutBinding bindings[] = {
      {BC_NEAREST_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, compute, nullptr},
      {BC_NEAREST_SCENE_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, compute, nullptr},
      {BC_NEAREST_COLOR, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, compute, nullptr},
      {BC_NEAREST_DEPTH_OUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, compute, nullptr}};
  bindings_ = createPassBindings(device, bindings, {compute, 0, 2 * sizeof(uint32_t)});
  const DescriptorWrite writes[] = {
      bufferDescriptor(BC_NEAREST_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nearest_.buffer),
      imageDescriptor(BC_NEAREST_SCENE_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler_,
                      depth.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      imageDescriptor(BC_NEAREST_COLOR, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_NULL_HANDLE,
                      color.view, VK_IMAGE_LAYOUT_GENERAL),
      bufferDescriptor(BC_NEAREST_DEPTH_OUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, depth_out_.buffer)};
  writeDescriptorSet(device, bindings_.set, writes);

  seed_ = createComputePipeline(device, bindings_.layout, nearest_seed_comp_spv);
  resolve_ = createComputePipeline(device, bindings_.layout, nearest_resolve_comp_spv);
  tile_depth_ = createComputePipeline(device, bindings_.layout, nearest_tiles_comp_spv);
}

NearestHitPass::~NearestHitPass() {
  VkDevice device = ctx_.device();
  vkDestroyPipeline(device, seed_, nullptr);
  vkDestroyPipeline(device, resolve_, nullptr);
  vkDestroyPipeline(device, tile_depth_, nullptr);
  destroyPassBindings(device, bindings_);
  vkDestroySampler(device, sampler_, nullptr);
  destroyBuffer(ctx_, nearest_);
  destroyBuffer(ctx_, depth_out_);
}

void NearestHitPass::dispatch(VkCommandBuffer cmd, VkPipeline pipeline, uint32_t cell) const {
  const uint32_t size[2] = {color_.width, color_.height};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, bindings_.layout, 0, 1,
                          &bindings_.set, 0, nullptr);
  vkCmdPushConstants(cmd, bindings_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(size), size);
  const uint32_t span = kGroup * cell;
  vkCmdDispatch(cmd, (size[0] + span - 1) / span, (size[1] + span - 1) / span, 1);
}

void NearestHitPass::recordTileDepth(VkCommandBuffer cmd) const {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
  dispatch(cmd, tile_depth_, kTile);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
}

void NearestHitPass::recordSeed(VkCommandBuffer cmd, bool meshes) const {
  // The previous frame's resolve read the buffer (its fence was waited on, but say so anyway).
  const VkPipelineStageFlags2 users =
      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  if (!meshes) {
    memoryBarrier(cmd, users, kStorage, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cmd, nearest_.buffer, 0, VK_WHOLE_SIZE, 0);  // depth 0: infinitely far
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, users, kStorage);
    return;
  }
  memoryBarrier(cmd, users, kStorage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
  imageBarrier(cmd, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, kDepthTests,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  dispatch(cmd, seed_);
  returnToImpostorPass(cmd, depth_, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE,
                       VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

void NearestHitPass::copyDepthOut(VkCommandBuffer cmd) const {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  imageBarrier(cmd, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kDepthTests, kDepthAccess,
               VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  region.imageExtent = {depth_.width, depth_.height, 1};
  vkCmdCopyBufferToImage(cmd, depth_out_.buffer, depth_.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         1, &region);
}

void NearestHitPass::recordResolve(VkCommandBuffer cmd) const {
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  imageBarrier(cmd, color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
               VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  dispatch(cmd, resolve_);
  copyDepthOut(cmd);
  imageBarrier(cmd, depth_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
               VK_ACCESS_2_TRANSFER_READ_BIT);
  imageBarrier(cmd, color_, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace boxcast
