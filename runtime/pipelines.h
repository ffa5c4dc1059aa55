// Descriptor layouts, the pipeline layout and the graphics pipelines. Impostor variants (step
// counts, search method, representation, effects) are specialization constants, and a pipeline is
// built only for a variant a scene asks for.
#pragma once

#include <map>
#include <tuple>
#include <vector>

#include <vulkan/vulkan.h>

#include <glm/glm.hpp>

#include "gpu_types.h"
#include "scene/search_method.h"
#include "runtime/vk_context.h"

namespace boxcast {

inline constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// Where the self-shadowing search starts off the hit, in depth cells of the bake: the smallest
// offset that leaves no acne on the test shapes, with margin (docs/results/effects.md).
inline constexpr float kDefaultShadowOffsetCells = 2.0f;

// What a variant without reflection or refraction carries for the material's F0 and index of
// refraction (the shader's defaults): a pack's material makes no variant of its own unless asked.
inline constexpr float kUnsetNormalReflectance = 0.04f;
inline constexpr float kUnsetIor = 1.5f;

struct ImpostorVariant {
  SearchMethod search = kDefaultSearch;
  int linear_steps = kDefaultLinearSteps;  // the defaults: runtime/search_method.h
  int refine_steps = kDefaultRefineSteps;
  bool write_depth = true;       // false: the baseline without true depth (box-face depth)
  // With write_depth: true depth through the nearest-hit buffer (runtime/nearest_hit.h), where
  // the device has 64-bit atomics (the Renderer turns it off elsewhere); false: gl_FragDepth.
  bool nearest_hit = true;
  bool occlusion_test = false;   // gl_FragDepth only: test box entries against earlier batches
  // Per draw, nearest-hit pass only: front faces, early depth tested against the depth so far
  // (else back faces, untested: boxes the near plane cuts).
  bool front_faces = false;
  bool count_fragments = false;  // debug: count the fragments that march
  bool cube = false;             // per pack: cube-map representation (else planar)
  bool animated = false;         // per pack: frames in an atlas
  bool eight_layers = false;     // per pack: layers 4..7 marched too (planar or cube)
  bool caps = false;             // per pack: searched through its caps (an open mesh's)
  // Effects (shaders/impostor_effects.glsl), from the scene's list; all off builds exactly the
  // pipelines of a scene without effects.
  bool self_shadowing = false;
  float shadow_offset_cells = kDefaultShadowOffsetCells;  // the shadow search's start off the hit
  // With self_shadowing, a soft light (Light::shadow_samples, angular_radius): the directions
  // searched and their spread; 1 and 0 (hard) otherwise.
  int shadow_samples = 1;
  float light_radius = 0.0f;
  bool absorption = false;
  // Per pack, with absorption: Beer-Lambert coefficient per world unit and channel, the material's
  // density * (1 - absorption colour) (packVariant sets it; 0 without absorption).
  glm::vec3 absorption_coefficient{0.0f};
  bool reflection = false;
  // Per pack, with reflection: the material's reflectance at normal incidence (Schlick's F0;
  // packVariant sets it, the shader's default without reflection).
  float normal_reflectance = kUnsetNormalReflectance;
  bool refraction = false;
  float ior = kUnsetIor;  // per pack, with refraction: the material's index of refraction
  // Other objects' shadows from the shadow map (runtime/shadow_pass.h), on impostors and meshes.
  bool shadows = false;
  // What rays leaving the scene see is the scene's environment image (runtime/environment_map.h),
  // not the procedural sky: read by reflection, refraction and absorption.
  bool environment_map = false;
  auto key() const {
    return std::tie(search, linear_steps, refine_steps, write_depth, nearest_hit, occlusion_test,
                    front_faces, count_fragments, cube, animated, eight_layers, caps, self_shadowing,
                    shadow_offset_cells, shadow_samples, light_radius, absorption, absorption_coefficient.x,
                    absorption_coefficient.y, absorption_coefficient.z, reflection, normal_reflectance, refraction, ior,
                    shadows, environment_map);
  }
  bool operator<(const ImpostorVariant& o) const { return key() < o.key(); }
};

// The push constants of an impostor draw or dispatch: the pack's constants, then the small-instance
// pass's span of draw slots (impostor_common.glsl, PackBlock). Every stage that draws sees them.
inline constexpr size_t kPackPushBytes = sizeof(shader::PackConstants) + sizeof(glm::uvec4);
inline constexpr VkShaderStageFlags kPushStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;

// The specialization constants of a variant, for its pipeline's creation (info points into this).
struct ImpostorSpecialization {
  explicit ImpostorSpecialization(const ImpostorVariant& variant);
  ImpostorSpecialization(const ImpostorSpecialization&) = delete;
  ImpostorSpecialization& operator=(const ImpostorSpecialization&) = delete;
  static const VkSpecializationMapEntry kEntries[24];
  // One 32-bit slot per constant: int32 or VkBool32, or a float's bits (the shadow offset, the
  // light's radius, the absorption coefficients, F0, the index of refraction).
  int32_t values[24];
  VkSpecializationInfo info;
};

class Pipelines {
 public:
  explicit Pipelines(const VulkanContext& ctx);
  ~Pipelines();
  Pipelines(const Pipelines&) = delete;
  Pipelines& operator=(const Pipelines&) = delete;

  VkDescriptorSetLayout frameSetLayout() const { return frame_set_layout_; }
  VkDescriptorSetLayout packSetLayout() const { return pack_set_layout_; }
  VkDescriptorSetLayout meshMaterialSetLayout() const { return mesh_material_set_layout_; }
  VkPipelineLayout layout() const { return layout_; }
  // Polygon meshes; with `shadows`, receiving the other objects' shadows (built on first use).
  VkPipeline mesh(bool shadows = false);
  VkPipeline impostor(const ImpostorVariant& variant);  // built on first use
  // The small-instance pass of a variant (shaders/impostor_small.comp), built on first use; needs
  // 64-bit atomics. Front faces and the occlusion test do not apply to it.
  VkPipeline impostorSmall(const ImpostorVariant& variant);
  // The tiled pass of a variant (shaders/impostor_tiles.comp), likewise.
  VkPipeline impostorTiles(const ImpostorVariant& variant);
  // Every impostor variant built so far, box pass and compute passes (tests: a scene that asks
  // for no effect builds the pipelines it built before effects existed).
  std::vector<ImpostorVariant> builtVariants() const;
  // The shadow map's casters (runtime/shadow_pass.h): an impostor variant's (its search and
  // representation; the effects do not apply) and the meshes', built on first use.
  VkPipeline shadowCaster(const ImpostorVariant& variant);
  VkPipeline meshShadowCaster();
  // The nearest-hit pass's depth update (shaders/nearest_depth.frag); null without 64-bit atomics.
  VkPipeline nearestDepth() const { return nearest_depth_; }

 private:
  const VulkanContext& ctx_;
  VkDescriptorSetLayout frame_set_layout_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout pack_set_layout_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout mesh_material_set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkShaderModule impostor_vert_ = VK_NULL_HANDLE, impostor_frag_ = VK_NULL_HANDLE;
  VkShaderModule impostor_nodepth_frag_ = VK_NULL_HANDLE;
  VkShaderModule impostor_nearest_frag_ = VK_NULL_HANDLE;  // only where 64-bit atomics exist
  VkShaderModule impostor_small_comp_ = VK_NULL_HANDLE;    // likewise
  VkShaderModule impostor_tiles_comp_ = VK_NULL_HANDLE;    // likewise
  VkShaderModule mesh_vert_ = VK_NULL_HANDLE, mesh_frag_ = VK_NULL_HANDLE;
  VkShaderModule impostor_shadow_frag_ = VK_NULL_HANDLE, mesh_shadow_frag_ = VK_NULL_HANDLE;
  VkShaderModule mesh_shadowed_frag_ = VK_NULL_HANDLE;  // made with its pipeline
  VkPipeline mesh_shadowed_ = VK_NULL_HANDLE, mesh_shadow_caster_ = VK_NULL_HANDLE;
  VkPipelineVertexInputStateCreateInfo mesh_input_{};  // what mesh_input_ points to is static
  VkShaderModule full_screen_vert_ = VK_NULL_HANDLE, nearest_depth_frag_ = VK_NULL_HANDLE;
  VkPipeline mesh_ = VK_NULL_HANDLE, nearest_depth_ = VK_NULL_HANDLE;
  std::map<ImpostorVariant, VkPipeline> impostors_, small_impostors_, tiled_impostors_, shadow_casters_;
  // A compute pass's pipeline of `variant` from `module`, kept in `built`.
  VkPipeline impostorCompute(const ImpostorVariant& variant, VkShaderModule module,
                             std::map<ImpostorVariant, VkPipeline>& built, const char* pass);
};

}  // namespace boxcast
