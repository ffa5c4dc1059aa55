#include "runtime/fill_ceiling.h"

#include "runtime/graphics_pipeline.h"
#include "runtime/pipelines.h"
#include "runtime/vk_check.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "fill_ceiling_frag_spv.h"
#include "fill_ceiling_vert_spv.h"

namespace boxcast {

FillCeiling::FillCeiling(VulkanContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx), width_(width), height_(height) {
  VkDevice device = ctx.device();
  color_ = createImage(ctx, width, height, 1, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                       VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VK_CHECK(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_));
  vert_ = createShaderModule(device, fill_ceiling_vert_spv, sizeof(fill_ceiling_vert_spv));
  frag_ = createShaderModule(device, fill_ceiling_frag_spv, sizeof(fill_ceiling_frag_spv));
  pipeline_ = createGraphicsPipeline(device, layout_, {vert_, frag_, nullptr, VK_CULL_MODE_NONE, false});
  VkQueryPoolCreateInfo query{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  query.queryType = VK_QUERY_TYPE_TIMESTAMP;
  query.queryCount = 2;
  VK_CHECK(vkCreateQueryPool(device, &query, nullptr, &timestamps_));
  VkCommandBufferAllocateInfo cmd_alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cmd_alloc.commandPool = ctx.commandPool();
  cmd_alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cmd_alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(device, &cmd_alloc, &cmd_));
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device, &fence, nullptr, &fence_));
}

FillCeiling::~FillCeiling() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  vkDestroyFence(device, fence_, nullptr);
  vkFreeCommandBuffers(device, ctx_.commandPool(), 1, &cmd_);
  vkDestroyQueryPool(device, timestamps_, nullptr);
  vkDestroyPipeline(device, pipeline_, nullptr);
  vkDestroyShaderModule(device, vert_, nullptr);
  vkDestroyShaderModule(device, frag_, nullptr);
  vkDestroyPipelineLayout(device, layout_, nullptr);
  destroyImage(ctx_, color_);
}

double FillCeiling::render(uint32_t layers) {
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  VkCommandBuffer cmd = cmd_;
  vkCmdResetQueryPool(cmd, timestamps_, 0, 2);
  imageBarrier(cmd, color_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps_, 0);
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = color_.view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {width_, height_}};
  info.layerCount = 1;
  info.colorAttachmentCount = 1;
  info.pColorAttachments = &color;
  vkCmdBeginRendering(cmd, &info);
  const VkViewport viewport{0.0f, 0.0f, float(width_), float(height_), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {width_, height_}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  vkCmdDraw(cmd, 3, layers, 0, 0);
  vkCmdEndRendering(cmd);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps_, 1);
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  VK_CHECK(vkResetFences(ctx_.device(), 1, &fence_));
  VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence_));
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));
  uint64_t ticks[2];
  VK_CHECK(vkGetQueryPoolResults(ctx_.device(), timestamps_, 0, 2, sizeof(ticks), ticks, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return double(ticks[1] - ticks[0]) * ctx_.properties().limits.timestampPeriod * 1e-6;
}

}  // namespace boxcast
