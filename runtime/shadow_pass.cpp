#include "runtime/shadow_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "bindings.h"
#include "raycast.h"
#include "runtime/gpu_frame.h"
#include "runtime/small_instances.h"
#include "runtime/vk_descriptors.h"

namespace boxcast {
namespace {

constexpr VkFormat kShadowObjectFormat = VK_FORMAT_R32_UINT;

// The world axis least aligned with the light, as the view's up: any other works as well.
glm::vec3 upAcross(const glm::vec3& to_light) {
  const glm::vec3 a = glm::abs(to_light);
  return a.y < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace

ShadowView fitShadowView(const glm::vec3& to_light, std::span<const WorldSphere> receivers,
                         std::span<const WorldSphere> casters, uint32_t map_size, const glm::vec3& eye,
                         float pixel_angle) {
  ShadowView v;
  if (receivers.empty() || map_size == 0) return v;
  const glm::vec3 l = glm::normalize(to_light);
  v.view = glm::lookAt(glm::vec3(0.0f), -l, upAcross(l));  // view z = distance toward the light
  glm::vec2 lo(INFINITY), hi(-INFINITY);
  float far = INFINITY, near = -INFINITY;  // along the light: smallest and largest view z
  float nearest_receiver = INFINITY;       // from the eye
  for (const WorldSphere& s : receivers) {
    const glm::vec3 c = glm::vec3(v.view * glm::vec4(s.centre, 1.0f));
    lo = glm::min(lo, glm::vec2(c) - s.radius);
    hi = glm::max(hi, glm::vec2(c) + s.radius);
    far = std::min(far, c.z - s.radius);
    near = std::max(near, c.z + s.radius);
    nearest_receiver = std::min(nearest_receiver, glm::length(s.centre - eye) - s.radius);
  }
  for (const WorldSphere& s : casters) {
    const glm::vec3 c = glm::vec3(v.view * glm::vec4(s.centre, 1.0f));
    // Only a caster across the receivers' square can shadow them.
    if (c.x + s.radius < lo.x || c.x - s.radius > hi.x || c.y + s.radius < lo.y || c.y - s.radius > hi.y) continue;
    near = std::max(near, c.z + s.radius);
  }
  // A square, so texels are square and one bias serves both axes; a margin of two texels keeps the
  // filter's taps on the map at the receivers' edge.
  const glm::vec2 centre = 0.5f * (lo + hi);
  float half = 0.5f * std::max(hi.x - lo.x, hi.y - lo.y) * (1.0f + 4.0f / float(map_size));
  const float depth_range = std::max(near - far, 1e-6f * std::max(half, 1e-6f));
  if (!(half > 0.0f) || !std::isfinite(half) || !std::isfinite(depth_range)) return v;
  // The texel: the map's finest, or the screen's need where that is coarser (an eye inside a
  // receiver's sphere sets no bound).
  float texel = 2.0f * half / float(map_size);
  if (pixel_angle > 0.0f && nearest_receiver > 0.0f && std::isfinite(nearest_receiver))
    texel = std::max(texel, pixel_angle * nearest_receiver / kShadowTexelsPerPixel);
  v.used = std::clamp(uint32_t(std::ceil(2.0f * half / texel)), 1u, map_size);
  half = 0.5f * texel * float(v.used);
  // x, y: the square to [-1, 1]; z = (view z - far) / range, 1 nearest the light.
  glm::mat4 proj(0.0f);
  proj[0][0] = 1.0f / half;
  proj[1][1] = -1.0f / half;  // y flipped, as Camera::projection flips it
  proj[3][0] = -centre.x / half;
  proj[3][1] = centre.y / half;
  proj[2][2] = 1.0f / depth_range;
  proj[3][2] = -far / depth_range;
  proj[3][3] = 1.0f;
  v.cull_proj = proj * v.view;
  // Then [-1, 1] to the map's first `used` texels: -1 + (x + 1) * used / size.
  const float part = float(v.used) / float(map_size);
  glm::mat4 corner(1.0f);
  corner[0][0] = corner[1][1] = part;
  corner[3][0] = corner[3][1] = part - 1.0f;
  v.view_proj = corner * v.cull_proj;
  v.texel_world = texel;
  v.depth_range = depth_range;
  v.empty = false;
  return v;
}

void setShadowUniforms(const ShadowView& view, uint32_t map_size, shader::FrameUniforms& u) {
  u.light_view_proj = view.view_proj;
  if (view.empty) {
    u.shadow_map = glm::vec4(0.0f);  // shadow_map.glsl: no map, all lit
    return;
  }
  u.shadow_map = glm::vec4(float(map_size), kShadowDepthBiasTexels * view.texel_world / view.depth_range,
                           kShadowNormalOffsetTexels * view.texel_world, 0.0f);
}

ShadowPass::ShadowPass(VulkanContext& ctx, uint32_t map_size, VkDescriptorPool pool,
                       VkDescriptorSetLayout frame_layout)
    : ctx_(ctx), map_size_(map_size) {
  auto image = [&](uint32_t side, VkFormat format, VkImageUsageFlags attachment, VkImageAspectFlags aspect) {
    return createImage(ctx, side, side, 1, format, VK_IMAGE_USAGE_SAMPLED_BIT | attachment, aspect,
                       VK_IMAGE_VIEW_TYPE_2D);
  };
  stand_in_depth_ = image(1, kDepthFormat, 0, VK_IMAGE_ASPECT_DEPTH_BIT);
  stand_in_objects_ = image(1, kShadowObjectFormat, 0, VK_IMAGE_ASPECT_COLOR_BIT);
  std::vector<const GpuImage*> images = {&stand_in_depth_, &stand_in_objects_};
  if (enabled()) {
    depth_ = image(map_size, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    objects_ = image(map_size, kShadowObjectFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    images.insert(images.end(), {&depth_, &objects_});
  }
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    for (const GpuImage* i : images)
      imageBarrier(cmd, *i, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                   VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                   VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  if (!enabled()) return;
  uniforms_ = createBuffer(ctx, sizeof(shader::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  order_buffer_ = createBuffer(ctx, 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  set_ = allocateDescriptorSet(ctx.device(), pool, frame_layout);
}

ShadowPass::~ShadowPass() {
  for (GpuImage* i : {&depth_, &objects_, &stand_in_depth_, &stand_in_objects_})
    if (i->image) destroyImage(ctx_, *i);
  destroyBuffer(ctx_, uniforms_);
  destroyBuffer(ctx_, order_buffer_);
}

bool ShadowPass::plan(std::span<const shader::InstanceData> instances, std::span<const float> pack_radius,
                      std::span<const WorldSphere> receivers, std::span<const WorldSphere> mesh_casters,
                      shader::FrameUniforms& uniforms) {
  if (!enabled()) return false;
  std::vector<WorldSphere> casters(mesh_casters.begin(), mesh_casters.end());
  casters.reserve(casters.size() + instances.size());
  for (const shader::InstanceData& inst : instances) {
    const size_t p = size_t(inst.scale_pack.w);
    if (p >= pack_radius.size()) continue;  // the view's cull refuses the frame
    casters.push_back({glm::vec3(inst.position_phase), instanceBoundingRadius(inst, pack_radius[p])});
  }
  // A receiver takes shadows from other objects only: one object alone has none to take.
  const ShadowView view = casters.size() < 2 ? ShadowView{}
                                             : fitShadowView(glm::vec3(uniforms.light_dir), receivers, casters, map_size_,
                                                             glm::vec3(uniforms.eye_world), uniforms.viewport.w);
  setShadowUniforms(view, map_size_, uniforms);
  empty_ = view.empty;
  order_.order.clear();
  order_.pack_offsets.assign(pack_radius.size() + 1, 0);
  if (!empty_ && !instances.empty())
    cullAndSortDrawOrder(instances, pack_radius, view.view, view.cull_proj, order_, scratch_);
  shader::FrameUniforms light = uniforms;
  light.view = view.view;
  light.view_proj = view.view_proj;
  // The casters' search: a map texel is its pixel, whatever the distance (impostor_shadow.frag),
  // and its resolved cell a whole texel, not the view's quarter pixel (kPixelCellFraction): the
  // filter spans three texels anyway, and the demo ring's map pass took half the time for the same
  // shadows (docs/results/effects.md).
  light.viewport = glm::vec4(float(map_size_), float(map_size_), 0.0f, view.texel_world / shader::kPixelCellFraction);
  std::memcpy(uniforms_.mapped, &light, sizeof(light));
  const VkDeviceSize needed = std::max<size_t>(order_.order.size(), 1) * sizeof(uint32_t);
  bool grown = false;
  if (order_buffer_.size < needed) {
    VkDeviceSize size = order_buffer_.size;
    while (size < needed) size *= 2;
    vkDeviceWaitIdle(ctx_.device());  // the last frame's pass may still read it
    destroyBuffer(ctx_, order_buffer_);
    order_buffer_ = createBuffer(ctx_, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    grown = true;
  }
  if (!order_.order.empty()) std::memcpy(order_buffer_.mapped, order_.order.data(), order_.order.size() * sizeof(uint32_t));
  return grown;
}

void ShadowPass::writeLightSet(VkBuffer instances, VkBuffer counters, VkSampler nearest, VkSampler linear,
                               VkImageView environment) {
  if (!enabled()) return;
  // The map is the target here: the shaders' lookups of it get the stand-ins' place, unread.
  const DescriptorWrite writes[] = {
      bufferDescriptor(BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, uniforms_.buffer,
                       sizeof(shader::FrameUniforms)),
      bufferDescriptor(BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, instances),
      imageDescriptor(BC_BINDING_OCCLUDER_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nearest,
                      stand_in_depth_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      bufferDescriptor(BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, counters),
      bufferDescriptor(BC_BINDING_NEAREST_HIT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, counters),
      bufferDescriptor(BC_BINDING_DRAW_ORDER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, order_buffer_.buffer),
      imageDescriptor(BC_BINDING_SHADOW_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nearest,
                      stand_in_depth_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      imageDescriptor(BC_BINDING_SHADOW_OBJECTS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nearest,
                      stand_in_objects_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      imageDescriptor(BC_BINDING_ENVIRONMENT, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, linear, environment,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)};
  writeDescriptorSet(ctx_.device(), set_, writes);
}

void ShadowPass::record(VkCommandBuffer cmd, Pipelines& pipelines, std::span<const GpuPack> packs,
                        const ImpostorVariant& variant, std::span<const MeshCaster> meshes, VkBuffer box_indices,
                        uint32_t box_index_count) {
  if (!enabled()) return;
  prepareTargets(cmd, objects_, &depth_);
  beginTargetRendering(cmd, objects_, &depth_, true);  // depth 0 and id 0: nothing
  if (!empty_) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines.layout(), 0, 1, &set_, 0, nullptr);
    if (!meshes.empty()) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines.meshShadowCaster());
      for (const MeshCaster& m : meshes) {
        vkCmdPushConstants(cmd, pipelines.layout(), kPushStages, 0, sizeof(m.constants), &m.constants);
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &m.mesh->vertices.buffer, &offset);
        vkCmdDraw(cmd, m.mesh->vertex_count, 1, 0, 0);
      }
    }
    const size_t pack_count = std::min(order_.pack_offsets.size() - 1, packs.size());
    for (size_t p = 0; p < pack_count; ++p) {
      const uint32_t first = order_.pack_offsets[p], count = order_.pack_offsets[p + 1] - first;
      if (count == 0) continue;
      const GpuPack& pack = packs[p];
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines.shadowCaster(packVariant(variant, pack)));
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines.layout(), 1, 1, &pack.descriptors, 0,
                              nullptr);
      vkCmdPushConstants(cmd, pipelines.layout(), kPushStages, 0, sizeof(pack.constants), &pack.constants);
      vkCmdBindIndexBuffer(cmd, box_indices, 0, VK_INDEX_TYPE_UINT16);
      vkCmdDrawIndexed(cmd, box_index_count, count, 0, 0, first);
    }
  }
  vkCmdEndRendering(cmd);
  const VkPipelineStageFlags2 readers = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  imageBarrier(cmd, objects_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, readers,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  imageBarrier(cmd, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, readers, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace boxcast
