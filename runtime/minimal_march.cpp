#include "runtime/minimal_march.h"

#include <vector>

#include "runtime/graphics_pipeline.h"
#include "runtime/vk_check.h"
#include "runtime/pipelines.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "fill_ceiling_vert_spv.h"
#include "minimal_march_frag_spv.h"

namespace boxcast {
namespace {

struct MarchPush {
  glm::mat4 inverse_view_proj;
  glm::vec4 eye, box_min, box_size;
  glm::ivec4 info;  // axis, width, height
};

}  // namespace

MinimalMarch::MinimalMarch(VulkanContext& ctx, uint32_t width, uint32_t height, const GpuPack& pack,
                           int linear_steps, int refine_steps)
    : ctx_(ctx), width_(width), height_(height), pack_(pack) {
  VkDevice device = ctx.device();
  color_ = createImage(ctx, width, height, 1, kColorFormat,
                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                       VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  // The impostor pass's sampling: bilinear, clamped, level 0.
  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sampler.maxLod = 0.0f;
  VK_CHECK(vkCreateSampler(device, &sampler, nullptr, &sampler_));
  const VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                             VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  const VkPushConstantRange push{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(MarchPush)};
  bindings_ = createPassBindings(device, std::span(&binding, 1), push);
  const DescriptorWrite write = imageDescriptor(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler_,
                                                pack.depth_layers.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  writeDescriptorSet(device, bindings_.set, std::span(&write, 1));
  vert_ = createShaderModule(device, fill_ceiling_vert_spv);
  frag_ = createShaderModule(device, minimal_march_frag_spv);
  const int32_t steps[] = {linear_steps, refine_steps};
  const VkSpecializationMapEntry entries[] = {{0, 0, sizeof(int32_t)}, {1, sizeof(int32_t), sizeof(int32_t)}};
  const VkSpecializationInfo specialization{2, entries, sizeof(steps), steps};
  GraphicsPipelineDesc desc;
  desc.vert = vert_;
  desc.frag = frag_;
  desc.depth = false;
  desc.frag_specialization = &specialization;
  pipeline_ = createGraphicsPipeline(device, bindings_.layout, desc);
  frame_ = createFrameCommands(ctx, 2);
}

MinimalMarch::~MinimalMarch() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  destroyFrameCommands(ctx_, frame_);
  vkDestroyPipeline(device, pipeline_, nullptr);
  vkDestroyShaderModule(device, vert_, nullptr);
  vkDestroyShaderModule(device, frag_, nullptr);
  destroyPassBindings(device, bindings_);
  vkDestroySampler(device, sampler_, nullptr);
  destroyImage(ctx_, color_);
}

double MinimalMarch::render(const Camera& camera) {
  const glm::mat4 view_proj = camera.projection(float(width_) / float(height_)) * camera.view();
  const MarchPush push{glm::inverse(view_proj), glm::vec4(camera.eye, 1.0f), pack_.constants.box_min,
                       pack_.constants.box_size, glm::ivec4(pack_.constants.layer_info.x, int(width_), int(height_), 0)};
  VkCommandBuffer cmd = beginFrame(frame_);
  prepareTargets(cmd, color_, nullptr);
  writeTimestamp(frame_, 0);
  beginTargetRendering(cmd, color_, nullptr, true);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bindings_.layout, 0, 1, &bindings_.set, 0, nullptr);
  vkCmdPushConstants(cmd, bindings_.layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  writeTimestamp(frame_, 1);
  imageBarrier(cmd, color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  return submitFrameAndWait(ctx_, frame_).ms(0, 1);
}

uint64_t MinimalMarch::coveredPixels() {
  std::vector<uint8_t> rgba(size_t(width_) * height_ * 4);
  readImage(ctx_, color_, rgba.data(), rgba.size());
  uint64_t covered = 0;
  for (size_t i = 3; i < rgba.size(); i += 4) covered += rgba[i] > 0;
  return covered;
}

}  // namespace boxcast
