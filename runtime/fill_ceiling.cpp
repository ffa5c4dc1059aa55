#include "runtime/fill_ceiling.h"

#include "runtime/graphics_pipeline.h"
#include "runtime/pipelines.h"
#include "runtime/vk_descriptors.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "fill_ceiling_frag_spv.h"
#include "fill_ceiling_vert_spv.h"

namespace boxcast {

FillCeiling::FillCeiling(VulkanContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx), width_(width), height_(height) {
  VkDevice device = ctx.device();
  color_ = createImage(ctx, width, height, 1, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                       VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  layout_ = createPipelineLayout(device, {}, nullptr);
  vert_ = createShaderModule(device, fill_ceiling_vert_spv);
  frag_ = createShaderModule(device, fill_ceiling_frag_spv);
  GraphicsPipelineDesc desc;
  desc.vert = vert_;
  desc.frag = frag_;
  desc.depth = false;
  pipeline_ = createGraphicsPipeline(device, layout_, desc);
  frame_ = createFrameCommands(ctx, 2);
}

FillCeiling::~FillCeiling() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  destroyFrameCommands(ctx_, frame_);
  vkDestroyPipeline(device, pipeline_, nullptr);
  vkDestroyShaderModule(device, vert_, nullptr);
  vkDestroyShaderModule(device, frag_, nullptr);
  vkDestroyPipelineLayout(device, layout_, nullptr);
  destroyImage(ctx_, color_);
}

double FillCeiling::render(uint32_t layers) {
  VkCommandBuffer cmd = beginFrame(frame_);
  prepareTargets(cmd, color_, nullptr);
  writeTimestamp(frame_, 0);
  beginTargetRendering(cmd, color_, nullptr, true);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  vkCmdDraw(cmd, 3, layers, 0, 0);
  vkCmdEndRendering(cmd);
  writeTimestamp(frame_, 1);
  return submitFrameAndWait(ctx_, frame_).ms(0, 1);
}

}  // namespace boxcast
