#include "runtime/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bindings.h"
#include "core/input_error.h"
#include "runtime/vk_check.h"
#include "transform.h"

namespace boxcast {
namespace {

constexpr uint32_t kMaxPacks = 256;
constexpr uint32_t kTimestampCount = 3;  // frame start, after meshes, after impostors
// The most front-to-back batches the nearest-hit pass picks by itself (setOcclusionBatches may
// ask for more): more cost more in depth updates than they save (bench_overdraw).
constexpr int kNearestHitBatches = 16;
// Fewer visible instances than this draw with gl_FragDepth when the batch count is automatic.
constexpr size_t kNearestHitMinInstances = 64;

}  // namespace

Renderer::Renderer(VulkanContext& ctx, uint32_t width, uint32_t height, ImpostorVariant variant)
    : ctx_(ctx), width_(width), height_(height), variant_(variant), pipelines_(ctx) {
  VkDevice device = ctx.device();
  variant_.nearest_hit = variant.write_depth && variant.nearest_hit && ctx.int64Atomics();
  createTargets();
  frame_uniforms_ =
      createBuffer(ctx, sizeof(shader::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  counters_ =
      createBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);

  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3},
                                  {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4 * kMaxPacks + 1}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1 + kMaxPacks;
  pool_info.poolSizeCount = 3;
  pool_info.pPoolSizes = sizes;
  VK_CHECK(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool_));
  VkDescriptorSetLayout frame_layout = pipelines_.frameSetLayout();
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool_;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &frame_layout;
  VK_CHECK(vkAllocateDescriptorSets(device, &alloc, &frame_set_));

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
  ensureInstanceCapacity(1024);

  VkQueryPoolCreateInfo query{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  query.queryType = VK_QUERY_TYPE_TIMESTAMP;
  query.queryCount = kTimestampCount;
  VK_CHECK(vkCreateQueryPool(device, &query, nullptr, &timestamps_));

  VkCommandBufferAllocateInfo cmd_alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cmd_alloc.commandPool = ctx.commandPool();
  cmd_alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cmd_alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(device, &cmd_alloc, &cmd_));
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device, &fence, nullptr, &fence_));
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
  vkDestroyFence(device, fence_, nullptr);
  vkFreeCommandBuffers(device, ctx_.commandPool(), 1, &cmd_);
  vkDestroyQueryPool(device, timestamps_, nullptr);
  vkDestroySampler(device, sampler_, nullptr);
  vkDestroySampler(device, nearest_, nullptr);
  vkDestroyDescriptorPool(device, pool_, nullptr);
  destroyBuffer(ctx_, instances_);
  destroyBuffer(ctx_, frame_uniforms_);
  destroyBuffer(ctx_, counters_);
  destroyTargets();
}

uint32_t Renderer::addPack(const Pack& pack, glm::vec3 tint, Representation representation,
                           const std::string& name) {
  if (packs_.size() >= kMaxPacks) throw InputError(name, "too many packs in one scene");
  packs_.push_back(uploadPack(ctx_, pack, name, representation, pool_, pipelines_.packSetLayout(),
                              sampler_, tint));
  return static_cast<uint32_t>(packs_.size() - 1);
}

uint32_t Renderer::addMesh(const TriangleMesh& mesh) {
  meshes_.push_back(uploadMesh(ctx_, mesh));
  return static_cast<uint32_t>(meshes_.size() - 1);
}

std::vector<float> Renderer::packRadii() const {
  std::vector<float> radii;
  for (const GpuPack& p : packs_) radii.push_back(p.bounding_radius);
  return radii;
}

void Renderer::ensureInstanceCapacity(size_t count) {
  const VkDeviceSize needed = count * sizeof(shader::InstanceData);
  if (instances_.buffer && instances_.size >= needed) return;
  VkDeviceSize size = instances_.size ? instances_.size : 1024 * sizeof(shader::InstanceData);
  while (size < needed) size *= 2;
  destroyBuffer(ctx_, instances_);
  instances_ = createBuffer(ctx_, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  writeFrameDescriptors();
}

void Renderer::writeFrameDescriptors() {
  VkDescriptorBufferInfo frame{frame_uniforms_.buffer, 0, sizeof(shader::FrameUniforms)};
  VkDescriptorBufferInfo inst{instances_.buffer, 0, VK_WHOLE_SIZE};
  VkDescriptorBufferInfo counters{counters_.buffer, 0, VK_WHOLE_SIZE};
  VkDescriptorImageInfo occluder{nearest_, occluder_depth_.view,
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  // Without the nearest-hit pass no pipeline reads that binding; the counters stand in.
  VkDescriptorBufferInfo nearest_hit{
      nearest_hit_ ? nearest_hit_->buffer().buffer : counters_.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[5]{};
  const uint32_t bindings[5] = {BC_BINDING_FRAME, BC_BINDING_INSTANCES, BC_BINDING_OCCLUDER_DEPTH,
                                BC_BINDING_COUNTERS, BC_BINDING_NEAREST_HIT};
  const VkDescriptorType types[5] = {
      VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
      VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
      VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  for (int i = 0; i < 5; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = frame_set_;
    writes[i].dstBinding = bindings[i];
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = types[i];
  }
  writes[0].pBufferInfo = &frame;
  writes[1].pBufferInfo = &inst;
  writes[2].pImageInfo = &occluder;
  writes[3].pBufferInfo = &counters;
  writes[4].pBufferInfo = &nearest_hit;
  vkUpdateDescriptorSets(ctx_.device(), 5, writes, 0, nullptr);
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

void Renderer::planNearestHit(const VisibleSet& visible, const Camera& camera) {
  near_instances_.clear();
  near_offsets_.assign(1, 0);
  const glm::mat4 view = camera.view();
  const size_t pack_count = std::min(visible.pack_offsets.size() - 1, packs_.size());
  for (size_t p = 0; p < pack_count; ++p) {
    const float radius = packs_[p].bounding_radius;
    for (uint64_t i = visible.pack_offsets[p]; i < visible.pack_offsets[p + 1]; ++i) {
      const shader::InstanceData& inst = visible.instances[i];
      const glm::vec3 s = glm::abs(glm::vec3(inst.scale_pack));
      const float r = radius * std::max({s.x, s.y, s.z});
      const float view_depth = -(view * glm::vec4(glm::vec3(inst.position_phase), 1.0f)).z;
      // A little margin: front faces within rounding of the near plane may be clipped too. The
      // bounding sphere screens; the box's corners decide (a box drawn twice costs twice).
      const float margin = camera.near_plane * 1.01f;
      if (view_depth - r <= margin && nearestBoxCorner(packs_[p].constants, inst, view) <= margin)
        near_instances_.push_back(inst);
    }
    near_offsets_.push_back(uint32_t(near_instances_.size()));
  }
  // bench_overdraw measured 16 batches best both on a dense block (depth complexity ~29) and a
  // sparse one (~3); fewer when there are too few instances to share out, as each batch's depth
  // update costs a pass over the pixels.
  auto_batches_ = int(std::clamp<size_t>(visible.instances.size() / 32, 1, kNearestHitBatches));
}

int Renderer::impostorBatches() const {
  const bool nearest = nearest_this_frame_;
  if (!nearest && !(variant_.occlusion_test && variant_.write_depth)) return 1;
  return occlusion_batches_ > 0 ? occlusion_batches_ : nearest ? auto_batches_ : 1;
}

void Renderer::recordImpostors(VkCommandBuffer cmd, const VisibleSet& visible,
                               const std::function<void(bool)>& begin_pass) {
  const bool nearest = nearest_this_frame_;
  const bool fragdepth_occlusion = variant_.occlusion_test && variant_.write_depth && !nearest;
  const int batch_count = impostorBatches();
  const VkShaderStageFlags push_stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const size_t pack_count = std::min(visible.pack_offsets.size() - 1, packs_.size());
  auto draw = [&](size_t p, bool front_faces, uint32_t first, uint32_t count) {
    const GpuPack& pack = packs_[p];
    ImpostorVariant variant = variant_;
    variant.cube = pack.cube;
    variant.animated = pack.animated;
    variant.nearest_hit = nearest;
    variant.front_faces = front_faces;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.impostor(variant));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.layout(), 1, 1,
                            &pack.descriptors, 0, nullptr);
    vkCmdPushConstants(cmd, pipelines_.layout(), push_stages, 0, sizeof(pack.constants),
                       &pack.constants);
    vkCmdDraw(cmd, 36, count, 0, first);
  };
  for (int b = 0; b < batch_count; ++b) {
    // Batch b takes the b-th slice of every pack's near-to-far range, so a batch holds instances
    // of about the same depth whatever the pack.
    if (fragdepth_occlusion) copyDepthToOccluder(cmd);
    if (nearest && b > 0) nearest_hit_->recordDepthUpdate(cmd);
    begin_pass(false);
    // Boxes the near plane cuts lose front faces to clipping: their back faces go first (they
    // are the nearest), untested, and their front faces come again with their batch.
    if (nearest && b == 0)
      for (size_t p = 0; p < pack_count; ++p)
        if (near_offsets_[p + 1] > near_offsets_[p])
          draw(p, false, uint32_t(visible.instances.size()) + near_offsets_[p],
               near_offsets_[p + 1] - near_offsets_[p]);
    for (size_t p = 0; p < pack_count; ++p) {
      const uint64_t begin = visible.pack_offsets[p], end = visible.pack_offsets[p + 1];
      const uint32_t first = uint32_t(begin + (end - begin) * b / batch_count);
      const uint32_t last = uint32_t(begin + (end - begin) * (b + 1) / batch_count);
      if (last > first) draw(p, nearest, first, last - first);
    }
    vkCmdEndRendering(cmd);
  }
}

void Renderer::render(const FrameInput& frame,
                      const std::function<void(VkCommandBuffer, const GpuImage&)>& after,
                      std::span<const VkSemaphore> wait, std::span<const VkSemaphore> signal) {
  near_plane_ = frame.camera.near_plane;
  const shader::FrameUniforms uniforms =
      makeFrameUniforms(frame.camera, frame.light, width_, height_, frame.time_s);
  std::memcpy(frame_uniforms_.mapped, &uniforms, sizeof(uniforms));
  const VisibleSet* visible = frame.impostors;
  // With a handful of instances there is little to reject early and nothing for batches to share
  // out, and gl_FragDepth alone was measured faster there (one screen-filling object: ~1.3x).
  nearest_this_frame_ =
      nearest_hit_ && visible &&
      (occlusion_batches_ > 0 || visible->instances.size() >= kNearestHitMinInstances);
  if (visible && !visible->instances.empty()) {
    // The nearest-hit pass draws the boxes the near plane cuts once more, from behind the rest.
    if (nearest_this_frame_)
      planNearestHit(*visible, frame.camera);
    else
      near_instances_.clear();
    const size_t count = visible->instances.size();
    ensureInstanceCapacity(count + near_instances_.size());
    std::memcpy(instances_.mapped, visible->instances.data(), count * sizeof(shader::InstanceData));
    std::memcpy(static_cast<shader::InstanceData*>(instances_.mapped) + count,
                near_instances_.data(), near_instances_.size() * sizeof(shader::InstanceData));
  }

  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  VkCommandBuffer cmd = cmd_;
  vkCmdResetQueryPool(cmd, timestamps_, 0, kTimestampCount);
  if (variant_.count_fragments) {
    vkCmdFillBuffer(cmd, counters_.buffer, 0, VK_WHOLE_SIZE, 0);
    VkMemoryBarrier2 fill{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    fill.srcStageMask = VK_PIPELINE_STAGE_2_CLEAR_BIT;
    fill.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    fill.dstStageMask = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    fill.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &fill;
    vkCmdPipelineBarrier2(cmd, &dep);
  }
  imageBarrier(cmd, color_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  imageBarrier(
      cmd, depth_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps_, 0);

  auto beginPass = [&](bool clear) {
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = color_.view;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    const glm::vec4& c = frame.clear_color;
    color.clearValue.color = {{c.r, c.g, c.b, c.a}};
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = depth_.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: 0 is infinitely far
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, {width_, height_}};
    info.layerCount = 1;
    info.colorAttachmentCount = 1;
    info.pColorAttachments = &color;
    info.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &info);
    VkViewport viewport{0.0f, 0.0f, float(width_), float(height_), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {width_, height_}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.layout(), 0, 1,
                            &frame_set_, 0, nullptr);
  };
  const VkShaderStageFlags push_stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

  // Pass 1: polygon meshes.
  beginPass(true);
  if (!frame.meshes.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.mesh());
    for (const MeshDraw& draw : frame.meshes) {
      const GpuMesh& mesh = meshes_.at(draw.mesh);
      shader::MeshConstants constants{draw.model, glm::vec4(draw.albedo, 1.0f)};
      vkCmdPushConstants(cmd, pipelines_.layout(), push_stages, 0, sizeof(constants), &constants);
      VkDeviceSize offset = 0;
      vkCmdBindVertexBuffers(cmd, 0, 1, &mesh.vertices.buffer, &offset);
      vkCmdDraw(cmd, mesh.vertex_count, 1, 0, 0);
    }
  }
  vkCmdEndRendering(cmd);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps_, 1);

  // Pass 2: impostors, one instanced draw of the 12-triangle box per pack (and batch), between
  // the nearest-hit seed and resolve where that is on.
  const bool impostors = visible && !visible->instances.empty();
  const bool nearest = impostors && nearest_this_frame_;
  if (nearest) nearest_hit_->recordSeed(cmd, !frame.meshes.empty());
  if (impostors) recordImpostors(cmd, *visible, beginPass);
  if (nearest) nearest_hit_->recordResolve(cmd);  // leaves both targets in TRANSFER_SRC_OPTIMAL
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps_, 2);

  if (!nearest) {
    imageBarrier(
        cmd, color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
        VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    imageBarrier(cmd, depth_, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  }
  if (after) after(cmd, color_);
  VK_CHECK(vkEndCommandBuffer(cmd));

  std::vector<VkPipelineStageFlags> wait_stages(wait.size(), VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = static_cast<uint32_t>(wait.size());
  submit.pWaitSemaphores = wait.data();
  submit.pWaitDstStageMask = wait_stages.data();
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  submit.signalSemaphoreCount = static_cast<uint32_t>(signal.size());
  submit.pSignalSemaphores = signal.data();
  VK_CHECK(vkResetFences(ctx_.device(), 1, &fence_));
  VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence_));
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));

  uint64_t ticks[kTimestampCount];
  VK_CHECK(vkGetQueryPoolResults(ctx_.device(), timestamps_, 0, kTimestampCount, sizeof(ticks),
                                 ticks, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double ms_per_tick = ctx_.properties().limits.timestampPeriod * 1e-6;
  times_.mesh_ms = double(ticks[1] - ticks[0]) * ms_per_tick;
  times_.impostor_ms = double(ticks[2] - ticks[1]) * ms_per_tick;
  times_.total_ms = double(ticks[2] - ticks[0]) * ms_per_tick;
  shaded_fragments_ =
      variant_.count_fragments ? *static_cast<const uint32_t*>(counters_.mapped) : 0;
}

void Renderer::readback(const GpuImage& image, void* out, size_t bytes) {
  GpuBuffer staging = createBuffer(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ctx_.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferImageCopy region{};
    region.imageSubresource = {image.aspect, 0, 0, 1};
    region.imageExtent = {image.width, image.height, 1};
    vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.buffer,
                           1, &region);
  });
  std::memcpy(out, staging.mapped, bytes);
  destroyBuffer(ctx_, staging);
}

ColorImage Renderer::readColor() {
  ColorImage img{width_, height_, std::vector<uint8_t>(size_t(width_) * height_ * 4)};
  readback(color_, img.rgba.data(), img.rgba.size());
  return img;
}

std::vector<float> Renderer::readViewDepth() {
  std::vector<float> z(size_t(width_) * height_);
  readback(depth_, z.data(), z.size() * sizeof(float));
  for (float& v : z) v = viewDepthFromDepthBuffer(v, near_plane_);
  return z;
}

}  // namespace boxcast
