// The one builder of graphics pipelines, for the renderer (runtime/pipelines.h) and the benchmark
// passes (runtime/instanced_meshes.h, runtime/fill_ceiling.h): one colour target in kColorFormat,
// optional reversed-Z depth in kDepthFormat, dynamic viewport and scissor, triangle lists.
#pragma once

#include <cstddef>
#include <cstdint>

#include <vulkan/vulkan.h>

namespace boxcast {

struct GraphicsPipelineDesc {
  VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE;
  const VkPipelineVertexInputStateCreateInfo* vertex_input = nullptr;  // null: no vertex buffers
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool depth = true;  // a kDepthFormat attachment, tested GREATER (reversed-Z); else none
  // With depth: whether it tests and writes. The nearest-hit impostor pass writes depth and colour
  // through its buffer instead, and depth-tests only its front faces.
  bool depth_test = true, depth_write = true;
  VkCompareOp depth_compare = VK_COMPARE_OP_GREATER;  // reversed-Z; ALWAYS to overwrite
  bool color_write = true;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;  // kColorFormat; the shadow map's ids are R32_UINT
  const VkSpecializationInfo* frag_specialization = nullptr;  // the impostor variants
};

VkPipeline createGraphicsPipeline(VkDevice device, VkPipelineLayout layout, const GraphicsPipelineDesc& desc);

// A shader module from SPIR-V words compiled in (the generated *_spv.h headers).
VkShaderModule createShaderModule(VkDevice device, const uint32_t* code, size_t bytes);
template <size_t N>
VkShaderModule createShaderModule(VkDevice device, const uint32_t (&code)[N]) {
  return createShaderModule(device, code, sizeof(code));
}

}  // namespace boxcast
