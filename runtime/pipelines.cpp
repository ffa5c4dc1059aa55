#include "runtime/pipelines.h"

#include <bit>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>

#include <glm/glm.hpp>

#include "bindings.h"
#include "gpu_types.h"
#include "raycast.h"
#include "runtime/gpu_mesh.h"
#include "runtime/graphics_pipeline.h"
#include "runtime/vk_check.h"
#include "runtime/vk_descriptors.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "fill_ceiling_vert_spv.h"
#include "impostor_frag_spv.h"
#include "impostor_nearest_frag_spv.h"
#include "impostor_nodepth_frag_spv.h"
#include "impostor_vert_spv.h"
#include "mesh_frag_spv.h"
#include "mesh_vert_spv.h"
#include "impostor_shadow_frag_spv.h"
#include "mesh_shadow_frag_spv.h"
#include "mesh_shadowed_frag_spv.h"
#include "impostor_small_comp_spv.h"
#include "impostor_tiles_comp_spv.h"
#include "nearest_depth_frag_spv.h"

namespace boxcast {
namespace {

// The enum and the shader's method ids are one table.
static_assert(int(SearchMethod::linear_binary) == shader::kSearchLinearBinary);
static_assert(int(SearchMethod::texel_secant) == shader::kSearchTexelSecant);
static_assert(int(kDefaultSearch) == shader::kDefaultSearchMethod && kDefaultLinearSteps == shader::kDefaultSearchLinearSteps &&
              kDefaultRefineSteps == shader::kDefaultSearchRefineSteps);
static_assert(int(SearchMethod::linear_secant) == shader::kSearchLinearSecant);
static_assert(int(SearchMethod::adaptive_binary) == shader::kSearchAdaptiveBinary);
static_assert(int(SearchMethod::adaptive_secant) == shader::kSearchAdaptiveSecant);
static_assert(int(SearchMethod::minmax_skip) == shader::kSearchMinMaxSkip);
static_assert(std::size(kSearchMethods) == size_t(shader::kSearchMethodCount));

}  // namespace

// The specialization constants of every impostor pipeline, one 32-bit slot each (booleans are
// VkBool32), in ImpostorSpecialization::values' order.
const VkSpecializationMapEntry ImpostorSpecialization::kEntries[24] = {
    {BC_SPEC_LINEAR_STEPS, 0 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_REFINE_STEPS, 1 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_OCCLUSION_TEST, 2 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_COUNT_FRAGMENTS, 3 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_CUBE, 4 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_ANIMATED, 5 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_SEARCH, 6 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_FRONT_FACES, 7 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_EIGHT_LAYERS, 8 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_CAPS, 9 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_SELF_SHADOWING, 10 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_SHADOW_OFFSET, 11 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_ABSORPTION, 12 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_ABSORPTION_R, 13 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_ABSORPTION_G, 14 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_ABSORPTION_B, 15 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_REFLECTION, 16 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_NORMAL_REFLECTANCE, 17 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_REFRACTION, 18 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_IOR, 19 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_SHADOW_SAMPLES, 20 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_LIGHT_RADIUS, 21 * sizeof(int32_t), sizeof(float)},
    {BC_SPEC_SHADOWS, 22 * sizeof(int32_t), sizeof(int32_t)},
    {BC_SPEC_ENVIRONMENT_MAP, 23 * sizeof(int32_t), sizeof(int32_t)}};

Pipelines::Pipelines(const VulkanContext& ctx) : ctx_(ctx) {
  VkDevice device = ctx.device();
  const VkShaderStageFlags all = kPushStages;
  // The small-instance pass (impostor_small.comp) reads what the box pass's two stages read.
  const VkShaderStageFlags compute = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorSetLayoutBinding frame_bindings[] = {
      {BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, all, nullptr},
      {BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | compute,
       nullptr},
      {BC_BINDING_OCCLUDER_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | compute,
       nullptr},
      {BC_BINDING_NEAREST_HIT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | compute,
       nullptr},
      {BC_BINDING_DRAW_ORDER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | compute,
       nullptr},
      {BC_BINDING_SHADOW_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | compute,
       nullptr},
      {BC_BINDING_SHADOW_OBJECTS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | compute,
       nullptr},
      {BC_BINDING_ENVIRONMENT, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT | compute,
       nullptr}};
  frame_set_layout_ = createSetLayout(device, frame_bindings);
  const VkDescriptorSetLayoutBinding pack_bindings[] = {
      {BC_BINDING_DEPTH_LAYERS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_NORMALS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CUBE_LAYERS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_ALBEDO, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_DEPTH_LAYERS_HIGH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CUBE_LAYERS_HIGH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CAP_LAYERS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CAP_LAYERS_HIGH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CUBE_CAPS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr},
      {BC_BINDING_CUBE_CAPS_HIGH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
       VK_SHADER_STAGE_FRAGMENT_BIT | compute, nullptr}};
  static_assert(std::size(pack_bindings) == BC_PACK_BINDINGS);
  pack_set_layout_ = createSetLayout(device, pack_bindings);
  const VkDescriptorSetLayoutBinding mesh_material_bindings[] = {
      {BC_BINDING_MESH_ALBEDO, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  mesh_material_set_layout_ = createSetLayout(device, mesh_material_bindings);
  // Set numbers as bindings.h gives them: 0 the frame, 1 a pack, BC_SET_MESH_MATERIAL a mesh part.
  const VkDescriptorSetLayout sets[] = {frame_set_layout_, pack_set_layout_, mesh_material_set_layout_};
  static_assert(BC_SET_MESH_MATERIAL == 2);
  // The pack's constants and, for the small-instance pass, its span of draw slots (impostor_common.glsl).
  const VkPushConstantRange push{all, 0,
                                 static_cast<uint32_t>(std::max(kPackPushBytes, sizeof(shader::MeshConstants)))};
  layout_ = createPipelineLayout(device, sets, &push);

  impostor_vert_ = createShaderModule(device, impostor_vert_spv);
  impostor_frag_ = createShaderModule(device, impostor_frag_spv);
  impostor_nodepth_frag_ = createShaderModule(device, impostor_nodepth_frag_spv);
  // Its SPIR-V declares 64-bit atomics: a device without them must not even see the module.
  if (ctx.int64Atomics()) {
    impostor_nearest_frag_ = createShaderModule(device, impostor_nearest_frag_spv);
    impostor_small_comp_ = createShaderModule(device, impostor_small_comp_spv);
    impostor_tiles_comp_ = createShaderModule(device, impostor_tiles_comp_spv);
  }
  mesh_vert_ = createShaderModule(device, mesh_vert_spv);
  mesh_frag_ = createShaderModule(device, mesh_frag_spv);
  impostor_shadow_frag_ = createShaderModule(device, impostor_shadow_frag_spv);
  mesh_shadow_frag_ = createShaderModule(device, mesh_shadow_frag_spv);

  // Mesh vertices: MeshVertex (runtime/gpu_mesh.h), interleaved.
  static const VkVertexInputBindingDescription binding{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
  static const VkVertexInputAttributeDescription attributes[] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
      {2, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, factor)},
      {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, uv)}};
  mesh_input_ = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  mesh_input_.vertexBindingDescriptionCount = 1;
  mesh_input_.pVertexBindingDescriptions = &binding;
  mesh_input_.vertexAttributeDescriptionCount = uint32_t(std::size(attributes));
  mesh_input_.pVertexAttributeDescriptions = attributes;
  // No culling: meshes need not be closed, and shading is two-sided.
  mesh_ = createGraphicsPipeline(device, layout_,
                                 {mesh_vert_, mesh_frag_, &mesh_input_, VK_CULL_MODE_NONE});

  if (ctx.int64Atomics()) {
    // One full-screen triangle writing every pixel's depth (ALWAYS, so it may also move a pixel's
    // depth back to the meshes'), and no colour.
    full_screen_vert_ = createShaderModule(device, fill_ceiling_vert_spv);
    nearest_depth_frag_ = createShaderModule(device, nearest_depth_frag_spv);
    GraphicsPipelineDesc desc;
    desc.vert = full_screen_vert_;
    desc.frag = nearest_depth_frag_;
    desc.depth_compare = VK_COMPARE_OP_ALWAYS;
    desc.color_write = false;
    nearest_depth_ = createGraphicsPipeline(device, layout_, desc);
  }
}

VkPipeline Pipelines::mesh(bool shadows) {
  if (!shadows) return mesh_;
  if (!mesh_shadowed_) {
    mesh_shadowed_frag_ = createShaderModule(ctx_.device(), mesh_shadowed_frag_spv);
    mesh_shadowed_ = createGraphicsPipeline(ctx_.device(), layout_,
                                            {mesh_vert_, mesh_shadowed_frag_, &mesh_input_, VK_CULL_MODE_NONE});
  }
  return mesh_shadowed_;
}

// The shadow map's targets: depth (1 nearest the light, GREATER as the view's reversed-Z) and ids.
static GraphicsPipelineDesc shadowCasterDesc(VkShaderModule vert, VkShaderModule frag) {
  GraphicsPipelineDesc desc;
  desc.vert = vert;
  desc.frag = frag;
  desc.color_format = VK_FORMAT_R32_UINT;
  return desc;
}

VkPipeline Pipelines::meshShadowCaster() {
  if (!mesh_shadow_caster_) {
    GraphicsPipelineDesc desc = shadowCasterDesc(mesh_vert_, mesh_shadow_frag_);
    desc.vertex_input = &mesh_input_;
    mesh_shadow_caster_ = createGraphicsPipeline(ctx_.device(), layout_, desc);
  }
  return mesh_shadow_caster_;
}

VkPipeline Pipelines::shadowCaster(const ImpostorVariant& variant) {
  // What the caster's search reads: the search, its steps and the pack's representation.
  ImpostorVariant key;
  key.search = variant.search;
  key.linear_steps = variant.linear_steps;
  key.refine_steps = variant.refine_steps;
  key.cube = variant.cube;
  key.animated = variant.animated;
  key.eight_layers = variant.eight_layers;
  key.caps = variant.caps;
  key.nearest_hit = false;
  auto found = shadow_casters_.find(key);
  if (found != shadow_casters_.end()) return found->second;
  const ImpostorSpecialization spec(key);
  // Back faces culled: the rasteriser hands over where the light's ray enters the box, whose depth
  // bounds the surface's (impostor_shadow.frag) and so may reject it early.
  GraphicsPipelineDesc desc = shadowCasterDesc(impostor_vert_, impostor_shadow_frag_);
  desc.cull = VK_CULL_MODE_BACK_BIT;
  desc.frag_specialization = &spec.info;
  VkPipeline pipeline = createGraphicsPipeline(ctx_.device(), layout_, desc);
  shadow_casters_.emplace(key, pipeline);
  return pipeline;
}

VkPipeline Pipelines::impostorSmall(const ImpostorVariant& variant) {
  return impostorCompute(variant, impostor_small_comp_, small_impostors_, "small-instance");
}

VkPipeline Pipelines::impostorTiles(const ImpostorVariant& variant) {
  return impostorCompute(variant, impostor_tiles_comp_, tiled_impostors_, "tiled");
}

VkPipeline Pipelines::impostorCompute(const ImpostorVariant& variant, VkShaderModule module,
                                      std::map<ImpostorVariant, VkPipeline>& built, const char* pass) {
  ImpostorVariant key = variant;
  key.front_faces = false;  // the pass finds each pixel's whole segment itself
  key.occlusion_test = false;
  auto found = built.find(key);
  if (found != built.end()) return found->second;
  if (!module) throw VulkanError(std::string("the ") + pass + " pass needs 64-bit buffer atomics");
  const ImpostorSpecialization spec(key);
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &spec.info;
  info.layout = layout_;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(ctx_.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  built.emplace(key, pipeline);
  return pipeline;
}

VkPipeline Pipelines::impostor(const ImpostorVariant& variant) {
  auto found = impostors_.find(variant);
  if (found != impostors_.end()) return found->second;
  const ImpostorSpecialization spec(variant);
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
  GraphicsPipelineDesc desc;
  desc.vert = impostor_vert_;
  desc.frag = frag;
  desc.cull = front ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_FRONT_BIT;
  desc.depth_test = !nearest || front;
  desc.depth_write = !nearest;
  desc.color_write = !nearest;
  desc.frag_specialization = &spec.info;
  VkPipeline pipeline = createGraphicsPipeline(ctx_.device(), layout_, desc);
  impostors_.emplace(variant, pipeline);
  return pipeline;
}

std::vector<ImpostorVariant> Pipelines::builtVariants() const {
  std::vector<ImpostorVariant> built;
  for (const auto* map : {&impostors_, &small_impostors_, &tiled_impostors_})
    for (const auto& [variant, pipeline] : *map) built.push_back(variant);
  return built;
}

ImpostorSpecialization::ImpostorSpecialization(const ImpostorVariant& variant)
    : values{variant.linear_steps, variant.refine_steps,
             int32_t(variant.occlusion_test && variant.write_depth && !variant.nearest_hit),
             int32_t(variant.count_fragments), int32_t(variant.cube), int32_t(variant.animated),
             int32_t(variant.search), int32_t(variant.nearest_hit && variant.front_faces),
             int32_t(variant.eight_layers), int32_t(variant.caps), int32_t(variant.self_shadowing),
             std::bit_cast<int32_t>(variant.shadow_offset_cells), int32_t(variant.absorption),
             std::bit_cast<int32_t>(variant.absorption_coefficient.x),
             std::bit_cast<int32_t>(variant.absorption_coefficient.y),
             std::bit_cast<int32_t>(variant.absorption_coefficient.z), int32_t(variant.reflection),
             std::bit_cast<int32_t>(variant.normal_reflectance), int32_t(variant.refraction),
             std::bit_cast<int32_t>(variant.ior), variant.shadow_samples, std::bit_cast<int32_t>(variant.light_radius),
             int32_t(variant.shadows), int32_t(variant.environment_map)} {
  info = {uint32_t(std::size(kEntries)), kEntries, sizeof(values), values};
}

Pipelines::~Pipelines() {
  VkDevice device = ctx_.device();
  for (auto& [variant, pipeline] : impostors_) vkDestroyPipeline(device, pipeline, nullptr);
  for (auto* map : {&small_impostors_, &tiled_impostors_})
    for (auto& [variant, pipeline] : *map) vkDestroyPipeline(device, pipeline, nullptr);
  for (auto& [variant, pipeline] : shadow_casters_) vkDestroyPipeline(device, pipeline, nullptr);
  for (VkPipeline p : {mesh_, mesh_shadowed_, mesh_shadow_caster_})
    if (p) vkDestroyPipeline(device, p, nullptr);
  if (nearest_depth_) vkDestroyPipeline(device, nearest_depth_, nullptr);
  for (VkShaderModule m : {impostor_vert_, impostor_frag_, impostor_nodepth_frag_, impostor_nearest_frag_, impostor_small_comp_, impostor_tiles_comp_,
                           mesh_vert_, mesh_frag_, full_screen_vert_, nearest_depth_frag_, impostor_shadow_frag_,
                           mesh_shadow_frag_, mesh_shadowed_frag_})
    if (m) vkDestroyShaderModule(device, m, nullptr);
  vkDestroyPipelineLayout(device, layout_, nullptr);
  vkDestroyDescriptorSetLayout(device, frame_set_layout_, nullptr);
  vkDestroyDescriptorSetLayout(device, pack_set_layout_, nullptr);
  vkDestroyDescriptorSetLayout(device, mesh_material_set_layout_, nullptr);
}

}  // namespace boxcast
