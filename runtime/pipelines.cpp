#include "runtime/pipelines.h"

#include <cstddef>
#include <cstdint>
#include <iterator>

#include <glm/glm.hpp>

#include "bindings.h"
#include "gpu_types.h"
#include "raycast.h"
#include "runtime/vk_check.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "impostor_frag_spv.h"
#include "impostor_nearest_frag_spv.h"
#include "impostor_nodepth_frag_spv.h"
#include "impostor_vert_spv.h"
#include "mesh_frag_spv.h"
#include "mesh_vert_spv.h"

namespace boxcast {
namespace {

// The enum and the shader's method ids are one table.
static_assert(int(SearchMethod::linear_binary) == shader::kSearchLinearBinary);
static_assert(int(SearchMethod::linear_secant) == shader::kSearchLinearSecant);
static_assert(int(SearchMethod::adaptive_binary) == shader::kSearchAdaptiveBinary);
static_assert(int(SearchMethod::adaptive_secant) == shader::kSearchAdaptiveSecant);
static_assert(int(SearchMethod::minmax_skip) == shader::kSearchMinMaxSkip);
static_assert(std::size(kSearchMethods) == size_t(shader::kSearchMethodCount));

template <size_t N>
VkShaderModule createModule(VkDevice device, const uint32_t (&code)[N]) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = sizeof(code);
  info.pCode = code;
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &module));
  return module;
}

VkDescriptorSetLayout createSetLayout(VkDevice device,
                                      std::initializer_list<VkDescriptorSetLayoutBinding> bindings) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = static_cast<uint32_t>(bindings.size());
  info.pBindings = bindings.begin();
  VkDescriptorSetLayout layout;
  VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &layout));
  return layout;
}

// What differs between the mesh and the impostor pipelines.
struct PipelineShape {
  VkShaderModule vert, frag;
  const VkSpecializationInfo* frag_specialization;
  VkCullModeFlags cull;
  const VkPipelineVertexInputStateCreateInfo* vertex_input;
  // The nearest-hit pass writes through its buffer, not the targets; it depth-tests front faces.
  bool depth_test = true, depth_write = true, color_write = true;
};

VkPipeline createGraphicsPipeline(VkDevice device, VkPipelineLayout layout,
                                  const PipelineShape& shape) {
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = shape.vert;
  stages[0].pName = "main";
  stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = shape.frag;
  stages[1].pName = "main";
  stages[1].pSpecializationInfo = shape.frag_specialization;

  VkPipelineInputAssemblyStateCreateInfo assembly{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = shape.cull;
  // The projection flips y, so counter-clockwise in the world stays counter-clockwise on screen.
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{
      VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = shape.depth_test;
  depth.depthWriteEnable = shape.depth_write;
  depth.depthCompareOp = VK_COMPARE_OP_GREATER;  // reversed-Z
  VkPipelineColorBlendAttachmentState blend_attachment{};
  blend_attachment.colorWriteMask =
      shape.color_write ? VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                  VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT
                            : 0;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1;
  blend.pAttachments = &blend_attachment;
  VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkFormat color_format = kColorFormat;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachmentFormats = &color_format;
  rendering.depthAttachmentFormat = kDepthFormat;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.pNext = &rendering;
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = shape.vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  return pipeline;
}

}  // namespace

Pipelines::Pipelines(const VulkanContext& ctx) : ctx_(ctx) {
  VkDevice device = ctx.device();
  const VkShaderStageFlags all = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  frame_set_layout_ = createSetLayout(
      device, {{BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, all, nullptr},
               {BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                VK_SHADER_STAGE_VERTEX_BIT, nullptr},
               {BC_BINDING_OCCLUDER_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
               {BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
               {BC_BINDING_NEAREST_HIT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  pack_set_layout_ = createSetLayout(
      device, {{BC_BINDING_DEPTH_LAYERS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
               {BC_BINDING_NORMALS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
               {BC_BINDING_CUBE_LAYERS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
               {BC_BINDING_ALBEDO, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  VkDescriptorSetLayout sets[] = {frame_set_layout_, pack_set_layout_};
  VkPushConstantRange push{all, 0,
                           static_cast<uint32_t>(std::max(sizeof(shader::PackConstants),
                                                          sizeof(shader::MeshConstants)))};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 2;
  layout_info.pSetLayouts = sets;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  VK_CHECK(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_));

  impostor_vert_ = createModule(device, impostor_vert_spv);
  impostor_frag_ = createModule(device, impostor_frag_spv);
  impostor_nodepth_frag_ = createModule(device, impostor_nodepth_frag_spv);
  // Its SPIR-V declares 64-bit atomics: a device without them must not even see the module.
  if (ctx.int64Atomics()) impostor_nearest_frag_ = createModule(device, impostor_nearest_frag_spv);
  mesh_vert_ = createModule(device, mesh_vert_spv);
  mesh_frag_ = createModule(device, mesh_frag_spv);

  // Mesh vertices: position and corner normal, interleaved.
  VkVertexInputBindingDescription binding{0, 2 * sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attributes[] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, sizeof(glm::vec3)}};
  VkPipelineVertexInputStateCreateInfo mesh_input{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  mesh_input.vertexBindingDescriptionCount = 1;
  mesh_input.pVertexBindingDescriptions = &binding;
  mesh_input.vertexAttributeDescriptionCount = 2;
  mesh_input.pVertexAttributeDescriptions = attributes;
  // No culling: meshes need not be closed, and shading is two-sided.
  mesh_ = createGraphicsPipeline(device, layout_,
                                 {mesh_vert_, mesh_frag_, nullptr, VK_CULL_MODE_NONE, &mesh_input});
}

VkPipeline Pipelines::impostor(const ImpostorVariant& variant) {
  auto found = impostors_.find(variant);
  if (found != impostors_.end()) return found->second;
  // Booleans are 32-bit VkBool32 in specialization data.
  const int32_t values[] = {variant.linear_steps, variant.refine_steps,
                            int32_t(variant.occlusion_test && variant.write_depth &&
                                    !variant.nearest_hit),
                            int32_t(variant.count_fragments), int32_t(variant.cube),
                            int32_t(variant.animated), int32_t(variant.search),
                            int32_t(variant.nearest_hit && variant.front_faces)};
  const VkSpecializationMapEntry entries[] = {
      {BC_SPEC_LINEAR_STEPS, 0 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_REFINE_STEPS, 1 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_OCCLUSION_TEST, 2 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_COUNT_FRAGMENTS, 3 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_CUBE, 4 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_ANIMATED, 5 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_SEARCH, 6 * sizeof(int32_t), sizeof(int32_t)},
      {BC_SPEC_FRONT_FACES, 7 * sizeof(int32_t), sizeof(int32_t)}};
  VkSpecializationInfo specialization{uint32_t(std::size(entries)), entries, sizeof(values), values};
  VkPipelineVertexInputStateCreateInfo no_input{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  const bool nearest = variant.write_depth && variant.nearest_hit;
  if (nearest && !impostor_nearest_frag_)
    throw VulkanError("the nearest-hit impostor pass needs 64-bit buffer atomics");
  VkShaderModule frag = nearest               ? impostor_nearest_frag_
                        : variant.write_depth ? impostor_frag_
                                              : impostor_nodepth_frag_;
  // Front faces culled: the rasteriser hands the shader each covered pixel's back-face point.
  // The nearest-hit pass writes depth and colour through its buffer; its front-face draws keep the
  // depth test (box entry depth vs the depth so far), its back-face draws test nothing.
  const bool front = nearest && variant.front_faces;
  VkPipeline pipeline = createGraphicsPipeline(
      ctx_.device(), layout_,
      {impostor_vert_, frag, &specialization, front ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_FRONT_BIT,
       &no_input, !nearest || front, !nearest, !nearest});
  impostors_.emplace(variant, pipeline);
  return pipeline;
}

Pipelines::~Pipelines() {
  VkDevice device = ctx_.device();
  for (auto& [variant, pipeline] : impostors_) vkDestroyPipeline(device, pipeline, nullptr);
  vkDestroyPipeline(device, mesh_, nullptr);
  for (VkShaderModule m : {impostor_vert_, impostor_frag_, impostor_nodepth_frag_,
                           impostor_nearest_frag_, mesh_vert_, mesh_frag_})
    if (m) vkDestroyShaderModule(device, m, nullptr);
  vkDestroyPipelineLayout(device, layout_, nullptr);
  vkDestroyDescriptorSetLayout(device, frame_set_layout_, nullptr);
  vkDestroyDescriptorSetLayout(device, pack_set_layout_, nullptr);
}

}  // namespace boxcast
