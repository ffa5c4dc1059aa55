// A plain graphics pipeline for the benchmark passes (runtime/instanced_meshes.h,
// runtime/fill_ceiling.h): one colour target in kColorFormat, optional reversed-Z depth, dynamic
// viewport and scissor, triangle lists. The renderer's own pipelines live in runtime/pipelines.h.
#pragma once

#include <vulkan/vulkan.h>

namespace boxcast {

struct GraphicsPipelineDesc {
  VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE;
  const VkPipelineVertexInputStateCreateInfo* vertex_input = nullptr;  // null: no vertex buffers
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool depth = true;  // kDepthFormat attachment, test GREATER (reversed-Z) and write
};

VkPipeline createGraphicsPipeline(VkDevice device, VkPipelineLayout layout, const GraphicsPipelineDesc& desc);

// A shader module from SPIR-V words compiled in (the generated *_spv.h headers).
VkShaderModule createShaderModule(VkDevice device, const uint32_t* code, size_t bytes);

}  // namespace boxcast
