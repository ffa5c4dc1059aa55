// The `shadows` effect's first pass: a shadow map drawn along the (directional) light before the
// view is drawn (Williams, "Casting curved shadows on curved surfaces", 1978). Meshes go in as
// polygons; impostors go in as their boxes, ray-cast along the light at their true depth
// (shaders/impostor_shadow.frag). Each texel keeps the depth nearest the light and the id of the
// object there, so a receiver takes shadow from other objects only (shaders/shadow_map.glsl).
//
// The map's orthographic view is fitted each frame: across the light, to the bounding spheres of
// what the camera sees (the receivers), so its texels go where they show; along the light, from
// behind the receivers to the nearest caster. Casters are culled against it and sorted nearest the
// light first (runtime/visibility.h), which lets the depth test reject what lies behind.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "gpu_types.h"
#include "runtime/gpu_assets.h"
#include "runtime/pipelines.h"
#include "runtime/visibility.h"
#include "runtime/vk_context.h"
#include "runtime/vk_resources.h"

namespace boxcast {

// The map's side in texels.
inline constexpr uint32_t kShadowMapSize = 2048;
// The lookup's bias, in map texels (world units per texel across the light): the receiver's point
// moves this far off its surface (normal offset, scaled by the sine of the light's angle) and its
// depth this far toward the light. Small, as no surface shadows itself through the map
// (shadow_map.glsl); the tests measure acne and peter-panning with these
// (tests/gpu/test_shadows.cpp, docs/results/effects.md).
inline constexpr float kShadowNormalOffsetTexels = 1.0f;
inline constexpr float kShadowDepthBiasTexels = 0.5f;

struct WorldSphere {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

// The map's texels need be no finer than this many per pixel footprint at the nearest receiver: a
// map finer than that costs its fill and shows nothing more. With 2 the ring's asteroids shadowed
// each other visibly coarser (the ring test's IoU 0.86 -> 0.79); 4 keeps what 2048 texels gave.
inline constexpr float kShadowTexelsPerPixel = 4.0f;

// The light's orthographic view: world to view (z toward the light) and to the map's clip space
// (y flipped as the camera's projection flips it, so windings keep their sense; z in [0, 1], 1
// nearest the light). The receivers' square covers the map's first `used` texels on each axis (its
// top left corner): [-1, -1 + 2 used / size] in x and y; cull_proj maps the same square to [-1, 1]
// (the casters' frustum). `empty`: no receiver, nothing to map.
struct ShadowView {
  glm::mat4 view{1.0f}, view_proj{1.0f}, cull_proj{1.0f};
  float texel_world = 0.0f;   // world units per texel across the light
  float depth_range = 0.0f;   // world units along the light that z's [0, 1] spans
  uint32_t used = 0;          // texels of the map's side the receivers' square takes
  bool empty = true;
};

// Fits the view to `receivers` across the light (a square) and, along it, from the receivers'
// farthest point to the nearest point of any of `casters`. Its texels are as fine as the map's
// size allows, but no finer than kShadowTexelsPerPixel per pixel footprint at the receiver nearest
// `eye` (pixel_angle: Camera's pixelAngle; 0 leaves the map's size the only bound).
ShadowView fitShadowView(const glm::vec3& to_light, std::span<const WorldSphere> receivers,
                         std::span<const WorldSphere> casters, uint32_t map_size, const glm::vec3& eye = glm::vec3(0.0f),
                         float pixel_angle = 0.0f);

// What shadow_map.glsl reads of the frame uniforms: the map's transform, size and bias.
void setShadowUniforms(const ShadowView& view, uint32_t map_size, shader::FrameUniforms& uniforms);

// The map's images and the light's frame: its uniforms, draw order and descriptor set (set 0, the
// renderer's layout). Without the effect (map_size 0) it holds only 1-texel stand-ins, which the
// view's descriptor set binds in the map's place.
class ShadowPass {
 public:
  ShadowPass(VulkanContext& ctx, uint32_t map_size, VkDescriptorPool pool, VkDescriptorSetLayout frame_layout);
  ~ShadowPass();
  ShadowPass(const ShadowPass&) = delete;
  ShadowPass& operator=(const ShadowPass&) = delete;

  bool enabled() const { return map_size_ > 0; }
  // Whether the last plan drew a map (one object alone, or nothing in view, takes no shadow).
  bool mapped() const { return enabled() && !empty_; }
  // The map's images, or the stand-ins without the effect.
  const GpuImage& depth() const { return enabled() ? depth_ : stand_in_depth_; }
  const GpuImage& objects() const { return enabled() ? objects_ : stand_in_objects_; }

  // Per frame, before recording: fits the view (receivers and casters as spheres), culls and sorts
  // the casters among `instances` (pack_radius as cullAndSortDrawOrder takes it), writes the light's
  // frame uniforms (the view's `uniforms` with the light's view in place of the camera's) and the map's
  // part of `uniforms`. True when the light's draw order buffer was made anew (its set needs writing).
  bool plan(std::span<const shader::InstanceData> instances, std::span<const float> pack_radius,
            std::span<const WorldSphere> receivers, std::span<const WorldSphere> mesh_casters,
            shader::FrameUniforms& uniforms);
  // The light's set: the frame's instances and debug counters, the environment and the occluder
  // image the impostor shaders declare, and the light's own uniforms and draw order.
  void writeLightSet(VkBuffer instances, VkBuffer counters, VkSampler nearest, VkSampler linear,
                     VkImageView environment);

  struct MeshCaster {
    const GpuMesh* mesh;
    shader::MeshConstants constants;
  };
  // Draws the map and leaves it ready for the view's shaders to read (fragment and compute).
  void record(VkCommandBuffer cmd, Pipelines& pipelines, std::span<const GpuPack> packs,
              const ImpostorVariant& variant, std::span<const MeshCaster> meshes, VkBuffer box_indices,
              uint32_t box_index_count);
  // How many impostors the last plan sent into the map.
  size_t casterCount() const { return order_.order.size(); }

 private:
  VulkanContext& ctx_;
  uint32_t map_size_;
  GpuImage depth_, objects_;                     // the map (with the effect only)
  GpuImage stand_in_depth_, stand_in_objects_;   // 1 texel: what a set binds where the map is not read
  GpuBuffer uniforms_, order_buffer_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  DrawOrder order_;
  VisibilityScratch scratch_;
  bool empty_ = true;
};

}  // namespace boxcast
