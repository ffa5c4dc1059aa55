#include "runtime/renderer.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstring>

#include "bindings.h"
#include "core/input_error.h"
#include "core/thread_pool.h"
#include "runtime/vk_check.h"
#include "runtime/small_instances.h"
#include "runtime/tiled_instances.h"
#include "runtime/vk_descriptors.h"
#include "transform.h"

namespace boxcast {
namespace {

constexpr uint32_t kMaxPacks = 256;
// The frame's GPU timestamps, in the order they are written; each pass's time lies between two.
enum TimestampSlot : uint32_t {
  kFrameStart,
  kAfterShadowMap,
  kAfterMeshes,
  kAfterBoxes,       // the impostors' boxes (with the nearest-hit seed)
  kAfterTiledPass,
  kAfterResolve,     // the small-instance pass and the nearest-hit resolve
  kTimestampCount
};
static_assert(kTimestampCount <= kMaxFrameTimestamps);
// Front-to-back batches the nearest-hit pass picks by itself (setOcclusionBatches may ask for
// others): 16 for up to 24k instances (bench_overdraw's dense and sparse blocks, the 10k ring),
// then one per 1536 instances up to 64, which the 100k and 250k rings measured best (1024x768, in
// ms: 250k 2983 / 1870 / 1581 / 1653 / 1679 for 16 / 32 / 64 / 96 / 128; 100k 1427 / 1061 / 957
// for 16 / 32 / 64; 10k 272 / 291 / 399 for 16 / 32 / 64).
constexpr size_t kNearestHitBatches = 16, kNearestHitMaxBatches = 64, kInstancesPerBatch = 1536;
// Fewer visible instances than this draw with gl_FragDepth when the batch count is automatic.
constexpr size_t kNearestHitMinInstances = 64;

// The unit box's 12 triangles, counter-clockwise seen from outside, as corners c at
// (c & 1, (c >> 1) & 1, (c >> 2) & 1): what impostor.vert's gl_VertexIndex names.
constexpr uint32_t kBoxIndexCount = 36;
constexpr uint16_t kBoxCornerIndices[kBoxIndexCount] = {4, 6, 2, 4, 2, 0, 1, 3, 7, 1, 7, 5, 1, 5, 4, 1, 4, 0,
                                                        2, 6, 7, 2, 7, 3, 2, 3, 1, 2, 1, 0, 4, 5, 7, 4, 7, 6};

// A cube map of `cube`'s texels (RGBA32F, 6 layers), ready for the shaders to sample.
GpuImage createEnvironmentImage(const VulkanContext& ctx, const EnvironmentCube& cube) {
  GpuImage image = createImage(ctx, cube.size, cube.size, 6, VK_FORMAT_R32G32B32A32_SFLOAT,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT,
                               VK_IMAGE_VIEW_TYPE_CUBE);
  uploadImage(ctx, image, cube.texels.data(), cube.texels.size() * sizeof(glm::vec4));
  return image;
}

// A mesh draw's constants: its number d + 1 goes in albedo.w, its id in the shadow map (gpu_types.h).
shader::MeshConstants meshConstants(const MeshDraw& draw, size_t d) {
  return {draw.model, glm::vec4(draw.albedo, float(d + 1))};
}

}  // namespace

Renderer::Renderer(VulkanContext& ctx, uint32_t width, uint32_t height, ImpostorVariant variant)
    : ctx_(ctx), width_(width), height_(height), variant_(variant), pipelines_(ctx),
      workers_(std::make_unique<ThreadPool>()) {
  VkDevice device = ctx.device();
  variant_.nearest_hit = variant.write_depth && variant.nearest_hit && ctx.int64Atomics();
  createTargets();
  frame_uniforms_ =
      createBuffer(ctx, sizeof(shader::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  counters_ =
      createBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  // The box's 12 triangles as indices into its 8 corners (impostor.vert): an indexed draw shades
  // each corner once where 36 vertices shaded each corner four or five times, and lavapipe's
  // vertex stage runs on one thread.
  box_indices_ = createBuffer(ctx, sizeof(kBoxCornerIndices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  std::memcpy(box_indices_.mapped, kBoxCornerIndices, sizeof(kBoxCornerIndices));

  // Two frame sets (the view's, and the light's for the shadow map) and one per pack: bindings.h.
  const VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 2},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2 * 4},
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, BC_PACK_BINDINGS * kMaxPacks + 2 * 4}};
  pool_ = createDescriptorPool(device, 2 + kMaxPacks, sizes);
  frame_set_ = allocateDescriptorSet(device, pool_, pipelines_.frameSetLayout());

  // Bilinear, clamped: the march samples between texel centres; borders are empty by padding.
  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = VK_FILTER_LINEAR;
  sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW =
      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sampler.maxLod = 0.0f;
  VK_CHECK(vkCreateSampler(device, &sampler, nullptr, &sampler_));
  sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;  // depth is fetched, never filtered
  VK_CHECK(vkCreateSampler(device, &sampler, nullptr, &nearest_));
  environment_ = createEnvironmentImage(ctx, {1, std::vector<glm::vec4>(6, glm::vec4(0.0f))});
  shadow_ = std::make_unique<ShadowPass>(ctx, variant_.shadows ? kShadowMapSize : 0, pool_,
                                         pipelines_.frameSetLayout());
  ensureCapacity(1024, 1024);
  frame_ = createFrameCommands(ctx, kTimestampCount);
}

void Renderer::createTargets() {
  // The nearest-hit resolve stores colour from a compute pass, samples the meshes' depth and
  // copies the resolved depth in.
  const bool nearest = variant_.nearest_hit;
  color_ = createImage(ctx_, width_, height_, 1, kColorFormat,
                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                           (nearest ? VK_IMAGE_USAGE_STORAGE_BIT : 0),
                       VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  depth_ =
      createImage(ctx_, width_, height_, 1, kDepthFormat,
                  VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                      (nearest ? VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT : 0),
                  VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_VIEW_TYPE_2D);
  if (nearest) nearest_hit_ = std::make_unique<NearestHitPass>(ctx_, color_, depth_);
  occluder_depth_ = createImage(ctx_, width_, height_, 1, kDepthFormat,
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_VIEW_TYPE_2D);
  ctx_.submitAndWait([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, occluder_depth_, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                 VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
}

void Renderer::destroyTargets() {
  nearest_hit_.reset();
  destroyImage(ctx_, color_);
  destroyImage(ctx_, depth_);
  destroyImage(ctx_, occluder_depth_);
}

void Renderer::resize(uint32_t width, uint32_t height) {
  if (width == width_ && height == height_) return;
  vkDeviceWaitIdle(ctx_.device());
  destroyTargets();
  width_ = width;
  height_ = height;
  createTargets();
  writeFrameDescriptors();  // the occluder image is new
}

Renderer::~Renderer() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  for (GpuPack& p : packs_) destroyPack(ctx_, p);
  for (GpuMesh& m : meshes_) destroyMesh(ctx_, m);
  destroyFrameCommands(ctx_, frame_);
  vkDestroySampler(device, sampler_, nullptr);
  vkDestroySampler(device, nearest_, nullptr);
  vkDestroyDescriptorPool(device, pool_, nullptr);
  destroyBuffer(ctx_, instances_);
  destroyBuffer(ctx_, draw_order_);
  destroyBuffer(ctx_, frame_uniforms_);
  destroyBuffer(ctx_, counters_);
  destroyBuffer(ctx_, box_indices_);
  shadow_.reset();
  destroyImage(ctx_, environment_);
  destroyTargets();
}

uint32_t Renderer::addPack(const Pack& pack, glm::vec3 tint, Representation representation,
                           const std::string& name) {
  if (packs_.size() >= kMaxPacks) throw InputError(name, "too many packs in one scene");
  packs_.push_back(uploadPack(ctx_, pack, name, representation, pool_, pipelines_.packSetLayout(),
                              sampler_, tint));
  return static_cast<uint32_t>(packs_.size() - 1);
}

void Renderer::setPackMaterial(uint32_t index, const Material& material) {
  GpuPack& pack = packs_.at(index);
  pack.absorption_coefficient = material.absorption_density * (glm::vec3(1.0f) - material.absorption_colour);
  pack.normal_reflectance = material.normalReflectance();
  pack.ior = material.ior;
}

void Renderer::setEnvironment(const EnvironmentCube& cube) {
  vkDeviceWaitIdle(ctx_.device());  // the last frame may still sample the old one
  destroyImage(ctx_, environment_);
  environment_ = createEnvironmentImage(ctx_, cube);
  variant_.environment_map = true;
  writeFrameDescriptors();
}

uint32_t Renderer::addMesh(const TriangleMesh& mesh) {
  meshes_.push_back(uploadMesh(ctx_, mesh, pipelines_.meshMaterialSetLayout()));
  return static_cast<uint32_t>(meshes_.size() - 1);
}

void Renderer::replaceMesh(uint32_t index, const TriangleMesh& mesh) {
  vkDeviceWaitIdle(ctx_.device());
  GpuMesh fresh = uploadMesh(ctx_, mesh, pipelines_.meshMaterialSetLayout());
  destroyMesh(ctx_, meshes_.at(index));
  meshes_[index] = std::move(fresh);
}

std::vector<float> Renderer::packRadii() const {
  std::vector<float> radii;
  for (const GpuPack& p : packs_) radii.push_back(p.bounding_radius);
  return radii;
}

// Grows `buffer` (doubling) to hold `needed` bytes; true when it was made anew.
static bool growStorageBuffer(const VulkanContext& ctx, GpuBuffer& buffer, VkDeviceSize needed) {
  if (buffer.buffer && buffer.size >= needed) return false;
  VkDeviceSize size = buffer.size ? buffer.size : 4096;
  while (size < needed) size *= 2;
  destroyBuffer(ctx, buffer);
  buffer = createBuffer(ctx, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  return true;
}

void Renderer::ensureCapacity(size_t instance_count, size_t draw_count) {
  const bool new_instances =
      growStorageBuffer(ctx_, instances_, instance_count * sizeof(shader::InstanceData));
  if (new_instances) uploaded_instances_ = nullptr;  // the next frame uploads them again
  const bool new_order = growStorageBuffer(ctx_, draw_order_, draw_count * sizeof(uint32_t));
  if (new_instances || new_order) writeFrameDescriptors();
}

void Renderer::writeFrameDescriptors() {
  // Without the nearest-hit pass no pipeline reads that binding; the counters stand in.
  const VkBuffer nearest_hit = nearest_hit_ ? nearest_hit_->buffer().buffer : counters_.buffer;
  const DescriptorWrite writes[] = {
      bufferDescriptor(BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, frame_uniforms_.buffer,
                       sizeof(shader::FrameUniforms)),
      bufferDescriptor(BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, instances_.buffer),
      imageDescriptor(BC_BINDING_OCCLUDER_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                      nearest_, occluder_depth_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      bufferDescriptor(BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, counters_.buffer),
      bufferDescriptor(BC_BINDING_NEAREST_HIT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nearest_hit),
      bufferDescriptor(BC_BINDING_DRAW_ORDER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, draw_order_.buffer),
      imageDescriptor(BC_BINDING_SHADOW_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nearest_,
                      shadow_->depth().view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      imageDescriptor(BC_BINDING_SHADOW_OBJECTS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nearest_,
                      shadow_->objects().view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
      imageDescriptor(BC_BINDING_ENVIRONMENT, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler_, environment_.view,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)};
  writeDescriptorSet(ctx_.device(), frame_set_, writes);
  shadow_->writeLightSet(instances_.buffer, counters_.buffer, nearest_, sampler_, environment_.view);
}

void Renderer::copyDepthToOccluder(VkCommandBuffer cmd) {
  imageBarrier(
      cmd, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
      VK_ACCESS_2_TRANSFER_READ_BIT);
  imageBarrier(cmd, occluder_depth_, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
               VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkImageCopy region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  region.extent = {width_, height_, 1};
  vkCmdCopyImage(cmd, depth_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, occluder_depth_.image,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  imageBarrier(cmd, occluder_depth_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  imageBarrier(
      cmd, depth_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

// The smallest view depth among the corners of an instance's box.
static float nearestBoxCorner(const shader::PackConstants& pack, const shader::InstanceData& inst,
                              const glm::mat4& view) {
  float nearest = INFINITY;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 q(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1));
    const glm::vec3 model = glm::vec3(pack.box_min) + q * glm::vec3(pack.box_size);
    const glm::vec3 world = glm::vec3(inst.position_phase) +
                            shader::rotateByQuat(inst.rotation, glm::vec3(inst.scale_pack) * model);
    nearest = std::min(nearest, -(view * glm::vec4(world, 1.0f)).z);
  }
  return nearest;
}

void Renderer::planNearestHit(const ImpostorList& list, const Camera& camera) {
  near_instances_.clear();
  near_offsets_.assign(1, 0);
  const glm::mat4 view = camera.view();
  const size_t pack_count = std::min(list.pack_offsets.size() - 1, packs_.size());
  for (size_t p = 0; p < pack_count; ++p) {
    const float radius = packs_[p].bounding_radius;
    for (uint32_t i = list.pack_offsets[p]; i < list.pack_offsets[p + 1]; ++i) {
      const uint32_t index = list.indexAt(i);
      const shader::InstanceData& inst = list.instances[index];
      const float r = instanceBoundingRadius(inst, radius);
      const float view_depth = -(view * glm::vec4(glm::vec3(inst.position_phase), 1.0f)).z;
      // A little margin: front faces within rounding of the near plane may be clipped too. The
      // bounding sphere screens; the box's corners decide (a box drawn twice costs twice).
      const float margin = camera.near_plane * 1.01f;
      if (view_depth - r <= margin && nearestBoxCorner(packs_[p].constants, inst, view) <= margin)
        near_instances_.push_back(index);
    }
    near_offsets_.push_back(uint32_t(near_instances_.size()));
  }
  // Fewer than 16 when there are too few instances to share out, as each batch's depth update
  // costs a pass over the pixels; more for large crowds (kNearestHitBatches).
  auto_batches_ = int(list.draw_count < 32 * kNearestHitBatches
                          ? std::max<size_t>(list.draw_count / 32, 1)
                          : std::clamp(list.draw_count / kInstancesPerBatch, kNearestHitBatches, kNearestHitMaxBatches));
}

ImpostorVariant Renderer::frameVariant() const {
  ImpostorVariant v = variant_;
  v.shadows = shadow_->mapped();
  return v;
}

int Renderer::impostorBatches() const {
  const bool nearest = nearest_this_frame_;
  if (!nearest && !(variant_.occlusion_test && variant_.write_depth)) return 1;
  return occlusion_batches_ > 0 ? occlusion_batches_ : nearest ? auto_batches_ : 1;
}

void Renderer::recordImpostors(VkCommandBuffer cmd, const ImpostorList& list,
                               const std::function<void(bool)>& begin_pass) {
  const bool nearest = nearest_this_frame_;
  const bool fragdepth_occlusion = variant_.occlusion_test && variant_.write_depth && !nearest;
  const int batch_count = impostorBatches();
  const VkShaderStageFlags push_stages = kPushStages;
  const size_t pack_count = std::min(list.pack_offsets.size() - 1, packs_.size());
  auto draw = [&](size_t p, bool front_faces, uint32_t first, uint32_t count) {
    const GpuPack& pack = packs_[p];
    ImpostorVariant variant = packVariant(frameVariant(), pack);
    variant.nearest_hit = nearest;
    variant.front_faces = front_faces;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.impostor(variant));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.layout(), 1, 1,
                            &pack.descriptors, 0, nullptr);
    vkCmdPushConstants(cmd, pipelines_.layout(), push_stages, 0, sizeof(pack.constants),
                       &pack.constants);
    vkCmdBindIndexBuffer(cmd, box_indices_.buffer, 0, VK_INDEX_TYPE_UINT16);
    vkCmdDrawIndexed(cmd, kBoxIndexCount, count, 0, 0, first);
  };
  for (int b = 0; b < batch_count; ++b) {
    // Batch b takes the b-th slice of every pack's near-to-far range, so a batch holds instances
    // of about the same depth whatever the pack.
    if (fragdepth_occlusion) copyDepthToOccluder(cmd);
    if (nearest && b > 0) {
      // The previous batch's hits (storage writes) are read by the depth update, which writes the
      // depth the previous batch tested (and the next draws test).
      const VkPipelineStageFlags2 fragment = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                                             VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                             VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
      memoryBarrier(cmd, fragment,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, fragment,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    }
    begin_pass(false);
    if (nearest && b > 0) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.nearestDepth());
      vkCmdDraw(cmd, 3, 1, 0, 0);
    }
    // Boxes the near plane cuts lose front faces to clipping: their back faces go first (they
    // are the nearest), untested, and their front faces come again with their batch.
    if (nearest && b == 0)
      for (size_t p = 0; p < pack_count; ++p)
        if (near_offsets_[p + 1] > near_offsets_[p])
          draw(p, false, order_regions_.near_boxes + near_offsets_[p], near_offsets_[p + 1] - near_offsets_[p]);
    for (size_t p = 0; p < pack_count; ++p) {
      const uint64_t begin = list.pack_offsets[p], end = list.pack_offsets[p + 1];
      const uint32_t first = uint32_t(begin + (end - begin) * b / batch_count);
      const uint32_t last = uint32_t(begin + (end - begin) * (b + 1) / batch_count);
      if (last > first) draw(p, nearest, first, last - first);
    }
    vkCmdEndRendering(cmd);
  }
}

Renderer::ImpostorList Renderer::impostorList(const FrameInput& frame) {
  ImpostorList list;
  if (frame.ordered) {
    const DrawOrder& o = *frame.ordered;
    list.instances = o.instances.data();
    list.instance_count = o.instances.size();
    list.order = o.order.data();
    list.draw_count = uint32_t(o.order.size());
    list.pack_offsets = o.pack_offsets;
  } else if (frame.impostors) {
    const VisibleSet& v = *frame.impostors;
    list.instances = v.instances.data();
    list.instance_count = v.instances.size();
    list.draw_count = uint32_t(v.instances.size());
    list.pack_offsets = v.pack_offsets;
  }
  return list;
}

void Renderer::uploadImpostors(const ImpostorList& list, uint64_t instances_version) {
  order_regions_ = DrawOrderRegions::of(list.draw_count, uint32_t(near_instances_.size()),
                                       uint32_t(split_.smallCount()), tile_bins_.word_count);
  ensureCapacity(list.instance_count, order_regions_.end);
  const bool unchanged = instances_version != 0 && list.instances == uploaded_instances_ &&
                         list.instance_count == uploaded_count_ && instances_version == uploaded_version_;
  // memcpy from a null pointer is undefined even for 0 bytes, and a frame of meshes only has no
  // instances (nor near ones): copy only what there is.
  if (!unchanged && list.instance_count > 0)
    std::memcpy(instances_.mapped, list.instances, list.instance_count * sizeof(shader::InstanceData));
  uploaded_instances_ = list.instances;
  uploaded_count_ = list.instance_count;
  uploaded_version_ = instances_version;
  uint32_t* order = static_cast<uint32_t*>(draw_order_.mapped);
  if (list.order && list.draw_count > 0)
    std::memcpy(order, list.order, list.draw_count * sizeof(uint32_t));
  else if (!list.order)
    for (uint32_t i = 0; i < list.draw_count; ++i) order[i] = i;
  if (!near_instances_.empty())
    std::memcpy(order + order_regions_.near_boxes, near_instances_.data(), near_instances_.size() * sizeof(uint32_t));
  if (split_.smallCount() > 0)
    std::memcpy(order + order_regions_.small, split_.small_order.data(), split_.smallCount() * sizeof(uint32_t));
  if (!tile_bins_.packs.empty())
    std::memcpy(order + order_regions_.bins, tile_bins_.words.data(), tile_bins_.word_count * sizeof(uint32_t));
}

void Renderer::planShadows(const ImpostorList& list, const FrameInput& frame, shader::FrameUniforms& uniforms) {
  std::vector<WorldSphere> receivers, mesh_casters;
  const size_t pack_count = std::min(list.pack_offsets.size() - 1, packs_.size());
  for (size_t p = 0; p < pack_count && list.pack_offsets.size() > 1; ++p)
    for (uint32_t i = list.pack_offsets[p]; i < list.pack_offsets[p + 1]; ++i) {
      const shader::InstanceData& inst = list.instances[list.indexAt(i)];
      receivers.push_back({glm::vec3(inst.position_phase), instanceBoundingRadius(inst, packs_[p].bounding_radius)});
    }
  for (const MeshDraw& draw : frame.meshes) {
    const Box& b = meshes_.at(draw.mesh).bounds;
    const float scale = std::max({glm::length(glm::vec3(draw.model[0])), glm::length(glm::vec3(draw.model[1])),
                                  glm::length(glm::vec3(draw.model[2]))});
    const WorldSphere sphere{glm::vec3(draw.model * glm::vec4(b.centre(), 1.0f)), 0.5f * b.diagonal() * scale};
    receivers.push_back(sphere);
    mesh_casters.push_back(sphere);
  }
  const bool grown = shadow_->plan({list.instances, list.instance_count}, packRadii(), receivers, mesh_casters, uniforms);
  if (grown) writeFrameDescriptors();
}

void Renderer::render(const FrameInput& frame,
                      const std::function<void(VkCommandBuffer, const GpuImage&)>& after,
                      std::span<const VkSemaphore> wait, std::span<const VkSemaphore> signal) {
  const auto started = std::chrono::steady_clock::now();
  near_plane_ = frame.camera.near_plane;
  shader::FrameUniforms uniforms = makeFrameUniforms(frame.camera, frame.light, width_, height_);
  ImpostorList list = impostorList(frame);
  if (shadow_->enabled()) planShadows(list, frame, uniforms);
  std::memcpy(frame_uniforms_.mapped, &uniforms, sizeof(uniforms));
  // With a handful of instances there is little to reject early and nothing for batches to share
  // out, and gl_FragDepth alone was measured faster there (one screen-filling object: ~1.3x).
  nearest_this_frame_ = nearest_hit_ && list.draw_count > 0 &&
                        (occlusion_batches_ > 0 || list.draw_count >= kNearestHitMinInstances);
  split_.small_order.clear();
  split_.tiled_order.clear();
  tile_bins_.packs.clear();
  if (nearest_this_frame_ && (small_instance_radius_px_ > 0.0f || tiled_pass_)) {
    // Instances a few pixels across go to the small-instance pass, the rest the near plane leaves
    // whole to the tiled pass; the boxes are what remains.
    const std::vector<float> radii = packRadii();
    splitSmallInstances(list.instances, list.order, list.pack_offsets, radii, frame.camera, height_,
                        small_instance_radius_px_, tiled_pass_, split_, workers_.get());
    if (split_.smallCount() > 0 || split_.tiledCount() > 0) {
      if (split_.tiledCount() > 0)
        binTiledInstances(list.instances, split_.tiled_order, split_.tiled_offsets, packs_, frame.camera, width_,
                          height_, tile_bins_, workers_.get());
      list.order = split_.box_order.data();
      list.draw_count = uint32_t(split_.box_order.size());
      list.pack_offsets = split_.box_offsets;
    }
  }
  // The shadow map's casters are drawn from the instances too, seen or not.
  const bool computed = split_.smallCount() > 0 || split_.tiledCount() > 0;
  if (list.draw_count > 0 || computed || (shadow_->enabled() && list.instance_count > 0)) {
    // The nearest-hit pass draws the boxes the near plane cuts once more, from behind the rest.
    if (nearest_this_frame_)
      planNearestHit(list, frame.camera);
    else
      near_instances_.clear();
    uploadImpostors(list, frame.ordered ? frame.ordered->instances_version : 0);
  }

  // The CPU's part before the GPU starts: the split, the bins, the uploads (and the shadow plan).
  times_.cpu_prepare_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  VkCommandBuffer cmd = beginFrame(frame_);
  if (variant_.count_fragments) resetCounters(cmd, counters_);
  writeTimestamp(frame_, kFrameStart);
  if (shadow_->enabled()) {
    std::vector<ShadowPass::MeshCaster> casters;
    for (size_t d = 0; d < frame.meshes.size(); ++d)
      casters.push_back({&meshes_.at(frame.meshes[d].mesh), meshConstants(frame.meshes[d], d)});
    shadow_->record(cmd, pipelines_, packs_, variant_, casters, box_indices_.buffer, kBoxIndexCount);
  }
  writeTimestamp(frame_, kAfterShadowMap);
  prepareTargets(cmd, color_, &depth_);

  auto beginPass = [&](bool clear) {
    beginTargetRendering(cmd, color_, &depth_, clear, frame.clear_color);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.layout(), 0, 1,
                            &frame_set_, 0, nullptr);
  };
  const VkShaderStageFlags push_stages = kPushStages;

  // Pass 1: polygon meshes.
  beginPass(true);
  if (!frame.meshes.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.mesh(shadow_->mapped()));
    for (size_t d = 0; d < frame.meshes.size(); ++d) {
      const MeshDraw& draw = frame.meshes[d];
      const GpuMesh& mesh = meshes_.at(draw.mesh);
      const shader::MeshConstants constants = meshConstants(draw, d);
      vkCmdPushConstants(cmd, pipelines_.layout(), push_stages, 0, sizeof(constants), &constants);
      VkDeviceSize offset = 0;
      vkCmdBindVertexBuffers(cmd, 0, 1, &mesh.vertices.buffer, &offset);
      for (const GpuMeshPart& part : mesh.parts) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.layout(), BC_SET_MESH_MATERIAL, 1,
                                &part.material, 0, nullptr);
        vkCmdDraw(cmd, part.vertex_count, 1, part.first_vertex, 0);
      }
    }
  }
  vkCmdEndRendering(cmd);
  writeTimestamp(frame_, kAfterMeshes);

  // Pass 2: impostors, one instanced draw of the 12-triangle box per pack (and batch), between
  // the nearest-hit seed and resolve where that is on.
  // Then the tiled pass and the small-instance pass, which test against the boxes' hits.
  const bool impostors = list.draw_count > 0 || computed;
  const bool nearest = impostors && nearest_this_frame_;
  if (nearest) nearest_hit_->recordSeed(cmd, !frame.meshes.empty());
  if (impostors) recordImpostors(cmd, list, beginPass);
  writeTimestamp(frame_, kAfterBoxes);
  if (nearest)
    recordTiledInstances(cmd, pipelines_, frameVariant(), frame_set_, packs_, tile_bins_, order_regions_.bins);
  writeTimestamp(frame_, kAfterTiledPass);
  if (nearest && split_.smallCount() > 0) {
    nearest_hit_->recordTileDepth(cmd);
    recordSmallInstances(cmd, pipelines_, frameVariant(), frame_set_, packs_, split_, order_regions_.small);
  }
  if (nearest) nearest_hit_->recordResolve(cmd);  // leaves both targets in TRANSFER_SRC_OPTIMAL
  writeTimestamp(frame_, kAfterResolve);

  if (!nearest) finishTargets(cmd, color_, depth_);
  if (after) after(cmd, color_);
  const FrameTimestamps ticks = submitFrameAndWait(ctx_, frame_, wait, signal);
  times_.shadow_ms = shadow_->enabled() ? ticks.ms(kFrameStart, kAfterShadowMap) : 0.0;
  times_.mesh_ms = ticks.ms(kAfterShadowMap, kAfterMeshes);
  times_.impostor_ms = ticks.ms(kAfterMeshes, kAfterResolve);
  times_.box_ms = ticks.ms(kAfterMeshes, kAfterBoxes);
  times_.tiled_ms = ticks.ms(kAfterBoxes, kAfterTiledPass);
  times_.small_ms = ticks.ms(kAfterTiledPass, kAfterResolve);
  times_.total_ms = ticks.ms(kFrameStart, kAfterResolve);
  shaded_fragments_ =
      variant_.count_fragments ? *static_cast<const uint32_t*>(counters_.mapped) : 0;
}

ColorImage Renderer::readColor() {
  ColorImage img{width_, height_, std::vector<uint8_t>(size_t(width_) * height_ * 4)};
  readImage(ctx_, color_, img.rgba.data(), img.rgba.size());
  return img;
}

std::vector<float> Renderer::readViewDepth() {
  std::vector<float> z(size_t(width_) * height_);
  readImage(ctx_, depth_, z.data(), z.size() * sizeof(float));
  for (float& v : z) v = viewDepthFromDepthBuffer(v, near_plane_);
  return z;
}

}  // namespace boxcast
