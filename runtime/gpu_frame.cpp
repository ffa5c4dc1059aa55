#include "runtime/gpu_frame.h"

#include <vector>

#include "runtime/vk_check.h"

namespace boxcast {

FrameCommands createFrameCommands(const VulkanContext& ctx, uint32_t timestamp_count) {
  if (timestamp_count > kMaxFrameTimestamps)
    throw VulkanError("createFrameCommands: more timestamps than kMaxFrameTimestamps");
  VkDevice device = ctx.device();
  FrameCommands frame;
  frame.timestamp_count = timestamp_count;
  VkQueryPoolCreateInfo query{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  query.queryType = VK_QUERY_TYPE_TIMESTAMP;
  query.queryCount = timestamp_count;
  VK_CHECK(vkCreateQueryPool(device, &query, nullptr, &frame.timestamps));
  VkCommandBufferAllocateInfo cmd_alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cmd_alloc.commandPool = ctx.commandPool();
  cmd_alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cmd_alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(device, &cmd_alloc, &frame.cmd));
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device, &fence, nullptr, &frame.fence));
  return frame;
}

void destroyFrameCommands(const VulkanContext& ctx, FrameCommands& frame) {
  VkDevice device = ctx.device();
  vkDestroyFence(device, frame.fence, nullptr);
  vkFreeCommandBuffers(device, ctx.commandPool(), 1, &frame.cmd);
  vkDestroyQueryPool(device, frame.timestamps, nullptr);
  frame = FrameCommands{};
}

VkCommandBuffer beginFrame(const FrameCommands& frame) {
  VK_CHECK(vkResetCommandBuffer(frame.cmd, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(frame.cmd, &begin));
  vkCmdResetQueryPool(frame.cmd, frame.timestamps, 0, frame.timestamp_count);
  return frame.cmd;
}

void writeTimestamp(const FrameCommands& frame, uint32_t index) {
  vkCmdWriteTimestamp2(frame.cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, frame.timestamps, index);
}

FrameTimestamps submitFrameAndWait(const VulkanContext& ctx, const FrameCommands& frame,
                                   std::span<const VkSemaphore> wait,
                                   std::span<const VkSemaphore> signal) {
  VK_CHECK(vkEndCommandBuffer(frame.cmd));
  std::vector<VkPipelineStageFlags> wait_stages(wait.size(), VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = static_cast<uint32_t>(wait.size());
  submit.pWaitSemaphores = wait.data();
  submit.pWaitDstStageMask = wait_stages.data();
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &frame.cmd;
  submit.signalSemaphoreCount = static_cast<uint32_t>(signal.size());
  submit.pSignalSemaphores = signal.data();
  VK_CHECK(vkResetFences(ctx.device(), 1, &frame.fence));
  VK_CHECK(vkQueueSubmit(ctx.queue(), 1, &submit, frame.fence));
  VK_CHECK(vkWaitForFences(ctx.device(), 1, &frame.fence, VK_TRUE, UINT64_MAX));

  FrameTimestamps times;
  VK_CHECK(vkGetQueryPoolResults(ctx.device(), frame.timestamps, 0, frame.timestamp_count,
                                 frame.timestamp_count * sizeof(uint64_t), times.ticks.data(),
                                 sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  times.ms_per_tick = ctx.properties().limits.timestampPeriod * 1e-6;
  return times;
}

void prepareTargets(VkCommandBuffer cmd, const GpuImage& color, const GpuImage* depth) {
  imageBarrier(cmd, color, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  if (!depth) return;
  imageBarrier(
      cmd, *depth, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

void beginTargetRendering(VkCommandBuffer cmd, const GpuImage& color, const GpuImage* depth,
                          bool clear, glm::vec4 clear_color) {
  const VkAttachmentLoadOp load = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  VkRenderingAttachmentInfo color_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color_attachment.imageView = color.view;
  color_attachment.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color_attachment.loadOp = load;
  color_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color_attachment.clearValue.color = {
      {clear_color.r, clear_color.g, clear_color.b, clear_color.a}};
  VkRenderingAttachmentInfo depth_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  if (depth) {
    depth_attachment.imageView = depth->view;
    depth_attachment.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth_attachment.loadOp = load;
    depth_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth_attachment.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: 0 is infinitely far
  }
  const uint32_t width = color.width, height = color.height;
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {width, height}};
  info.layerCount = 1;
  info.colorAttachmentCount = 1;
  info.pColorAttachments = &color_attachment;
  info.pDepthAttachment = depth ? &depth_attachment : nullptr;
  vkCmdBeginRendering(cmd, &info);
  const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {width, height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void finishTargets(VkCommandBuffer cmd, const GpuImage& color, const GpuImage& depth) {
  imageBarrier(
      cmd, color, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  imageBarrier(cmd, depth, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
               VK_ACCESS_2_TRANSFER_READ_BIT);
}

void resetCounters(VkCommandBuffer cmd, const GpuBuffer& counters) {
  vkCmdFillBuffer(cmd, counters.buffer, 0, VK_WHOLE_SIZE, 0);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

}  // namespace boxcast
