#include "runtime/instanced_meshes.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "bindings.h"
#include "runtime/graphics_pipeline.h"
#include "runtime/pipelines.h"
#include "runtime/vk_descriptors.h"

// SPIR-V compiled at build time (shaders/CMakeLists.txt).
#include "mesh_plain_frag_spv.h"
#include "mesh_instanced_count_frag_spv.h"
#include "mesh_instanced_vert_spv.h"

namespace boxcast {
namespace {

struct Vertex {
  glm::vec3 position, normal;
};

// Indexed vertices from a mesh's corners: a corner shares its vertex with every other corner at
// the same position with the same normal, so creases stay split and smooth parts share.
void indexCorners(const TriangleMesh& mesh, std::vector<Vertex>& vertices, std::vector<uint32_t>& indices) {
  struct Key {
    uint32_t position;
    glm::vec3 normal;
    bool operator==(const Key& o) const { return position == o.position && normal == o.normal; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint32_t bits[3];
      std::memcpy(bits, &k.normal, sizeof(bits));
      return (size_t(k.position) * 0x9E3779B97F4A7C15ull) ^ (bits[0] * 31u + bits[1] * 17u + bits[2]);
    }
  };
  std::unordered_map<Key, uint32_t, KeyHash> seen;
  indices.reserve(mesh.triangles.size() * 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Key key{mesh.triangles[t][k], mesh.corner_normals[3 * t + k]};
      auto [it, inserted] = seen.emplace(key, uint32_t(vertices.size()));
      if (inserted) vertices.push_back({mesh.positions[key.position], key.normal});
      indices.push_back(it->second);
    }
}

}  // namespace

InstancedMeshes::InstancedMeshes(VulkanContext& ctx, uint32_t width, uint32_t height, bool count_fragments)
    : ctx_(ctx), width_(width), height_(height), count_fragments_(count_fragments) {
  VkDevice device = ctx.device();
  color_ = createImage(ctx, width, height, 1, kColorFormat,
                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                       VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  depth_ = createImage(ctx, width, height, 1, kDepthFormat,
                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                       VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_VIEW_TYPE_2D);
  frame_uniforms_ = createBuffer(ctx, sizeof(shader::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  counters_ = createBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);

  const VkShaderStageFlags all = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorSetLayoutBinding bindings[] = {
      {BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, all, nullptr},
      {BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
      {BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  bindings_ = createPassBindings(device, bindings, {all, 0, sizeof(shader::MeshConstants)});

  vert_ = createShaderModule(device, mesh_instanced_vert_spv);
  frag_ = count_fragments ? createShaderModule(device, mesh_instanced_count_frag_spv)
                          : createShaderModule(device, mesh_plain_frag_spv);
  const VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attributes[] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)}};
  VkPipelineVertexInputStateCreateInfo input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  input.vertexBindingDescriptionCount = 1;
  input.pVertexBindingDescriptions = &binding;
  input.vertexAttributeDescriptionCount = 2;
  input.pVertexAttributeDescriptions = attributes;
  // Closed meshes, back faces culled: what a polygon crowd would be drawn with.
  pipeline_ = createGraphicsPipeline(device, bindings_.layout, {vert_, frag_, &input, VK_CULL_MODE_BACK_BIT, true});

  ensureInstanceCapacity(1024);
  frame_ = createFrameCommands(ctx, 2);
}

InstancedMeshes::~InstancedMeshes() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  for (GpuInstancedMesh& m : meshes_)
    for (GpuLod& l : m.lods) {
      destroyBuffer(ctx_, l.vertices);
      destroyBuffer(ctx_, l.indices);
    }
  destroyFrameCommands(ctx_, frame_);
  vkDestroyPipeline(device, pipeline_, nullptr);
  vkDestroyShaderModule(device, vert_, nullptr);
  vkDestroyShaderModule(device, frag_, nullptr);
  destroyPassBindings(device, bindings_);
  destroyBuffer(ctx_, instances_);
  destroyBuffer(ctx_, frame_uniforms_);
  destroyBuffer(ctx_, counters_);
  destroyImage(ctx_, color_);
  destroyImage(ctx_, depth_);
}

uint32_t InstancedMeshes::addMesh(std::span<const MeshLod> lods, glm::vec3 albedo) {
  GpuInstancedMesh gpu;
  gpu.albedo = albedo;
  for (const MeshLod& lod : lods) {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    indexCorners(lod.mesh, vertices, indices);
    for (const glm::vec3& p : lod.mesh.positions) gpu.radius = std::max(gpu.radius, glm::length(p));
    GpuLod g;
    g.index_count = uint32_t(indices.size());
    g.error_model = lod.error_model;
    g.vertices = createBuffer(ctx_, std::max<size_t>(vertices.size() * sizeof(Vertex), 16),
                              VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    g.indices = createBuffer(ctx_, std::max<size_t>(indices.size() * sizeof(uint32_t), 16),
                             VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    std::memcpy(g.vertices.mapped, vertices.data(), vertices.size() * sizeof(Vertex));
    std::memcpy(g.indices.mapped, indices.data(), indices.size() * sizeof(uint32_t));
    gpu.lods.push_back(g);
  }
  meshes_.push_back(std::move(gpu));
  return uint32_t(meshes_.size() - 1);
}

uint64_t InstancedMeshes::gpuBytes(uint32_t mesh) const {
  uint64_t bytes = 0;
  for (const GpuLod& l : meshes_.at(mesh).lods) bytes += l.vertices.size + l.indices.size;
  return bytes;
}

void InstancedMeshes::ensureInstanceCapacity(size_t count) {
  const VkDeviceSize needed = std::max<size_t>(count, 1) * sizeof(shader::InstanceData);
  if (instances_.buffer && instances_.size >= needed) return;
  VkDeviceSize size = instances_.size ? instances_.size : 1024 * sizeof(shader::InstanceData);
  while (size < needed) size *= 2;
  vkDeviceWaitIdle(ctx_.device());
  destroyBuffer(ctx_, instances_);
  instances_ = createBuffer(ctx_, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  writeDescriptors();
}

void InstancedMeshes::writeDescriptors() {
  const DescriptorWrite writes[] = {
      bufferDescriptor(BC_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, frame_uniforms_.buffer,
                       sizeof(shader::FrameUniforms)),
      bufferDescriptor(BC_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, instances_.buffer),
      bufferDescriptor(BC_BINDING_COUNTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, counters_.buffer)};
  writeDescriptorSet(ctx_.device(), bindings_.set, writes);
}

void InstancedMeshes::selectLods(const Camera& camera, const VisibleSet& visible, float lod_pixel_error) {
  mesh_count_ = std::min(meshes_.size(), visible.pack_offsets.empty() ? 0 : visible.pack_offsets.size() - 1);
  max_lods_ = 1;
  for (const GpuInstancedMesh& m : meshes_) max_lods_ = std::max(max_lods_, m.lods.size());
  const glm::mat4 view = camera.view();
  // Pixels per world unit at view depth z: pixels_at_unit_depth / z (the projection flips y, so
  // its [1][1] is negative). A stand-in target chooses as the target it stands in for would.
  const uint32_t height = lod_reference_height_ ? lod_reference_height_ : height_;
  const float pixels_at_unit_depth =
      std::abs(camera.projection(float(width_) / float(height_))[1][1]) * 0.5f * float(height);
  group_counts_.assign(mesh_count_ * max_lods_, 0);
  lod_of_.resize(mesh_count_ ? visible.pack_offsets[mesh_count_] : 0);
  for (size_t m = 0; m < mesh_count_; ++m) {
    const GpuInstancedMesh& mesh = meshes_[m];
    for (size_t i = visible.pack_offsets[m]; i < visible.pack_offsets[m + 1]; ++i) {
      uint32_t lod = 0;
      if (lod_pixel_error >= 0.0f && mesh.lods.size() > 1) {
        const shader::InstanceData& inst = visible.instances[i];
        const float z = -(view * glm::vec4(glm::vec3(inst.position_phase), 1.0f)).z;
        const glm::vec3 s = glm::abs(glm::vec3(inst.scale_pack));
        const float scale = std::max({s.x, s.y, s.z});
        // The nearest point of the instance sets the LOD: behind the near plane, full detail.
        const float nearest = z - mesh.radius * scale;
        if (nearest > camera.near_plane) {
          const float pixels_per_model_unit = scale * pixels_at_unit_depth / nearest;
          for (uint32_t l = uint32_t(mesh.lods.size()) - 1; l > 0; --l)
            if (mesh.lods[l].error_model * pixels_per_model_unit <= lod_pixel_error) {
              lod = l;
              break;
            }
        }
      }
      lod_of_[i] = lod;
      ++group_counts_[m * max_lods_ + lod];
    }
  }
}

uint64_t InstancedMeshes::plannedTriangles(const Camera& camera, const VisibleSet& visible,
                                           float lod_pixel_error, std::vector<uint64_t>* lod_instances) {
  selectLods(camera, visible, lod_pixel_error);
  uint64_t triangles = 0;
  if (lod_instances) lod_instances->assign(max_lods_, 0);
  for (size_t m = 0; m < mesh_count_; ++m)
    for (size_t l = 0; l < meshes_[m].lods.size(); ++l) {
      const uint64_t count = group_counts_[m * max_lods_ + l];
      triangles += count * (meshes_[m].lods[l].index_count / 3);
      if (lod_instances) (*lod_instances)[l] += count;
    }
  return triangles;
}

void InstancedMeshes::render(const Camera& camera, const Light& light, const VisibleSet& visible,
                             float lod_pixel_error, glm::vec4 clear_color) {
  near_plane_ = camera.near_plane;
  const shader::FrameUniforms uniforms = makeFrameUniforms(camera, light, width_, height_);
  std::memcpy(frame_uniforms_.mapped, &uniforms, sizeof(uniforms));

  // LOD per instance, then the instances regrouped by (mesh, LOD), near to far kept inside each.
  selectLods(camera, visible, lod_pixel_error);
  const size_t mesh_count = mesh_count_, max_lods = max_lods_;
  const std::vector<uint32_t>& counts = group_counts_;
  const size_t total = mesh_count ? visible.pack_offsets[mesh_count] : 0;
  std::vector<uint32_t> first(counts.size(), 0);
  for (size_t g = 1; g < counts.size(); ++g) first[g] = first[g - 1] + counts[g - 1];
  ensureInstanceCapacity(total);
  {
    auto* out = static_cast<shader::InstanceData*>(instances_.mapped);
    std::vector<uint32_t> cursor = first;
    for (size_t m = 0; m < mesh_count; ++m)
      for (size_t i = visible.pack_offsets[m]; i < visible.pack_offsets[m + 1]; ++i)
        out[cursor[m * max_lods + lod_of_[i]]++] = visible.instances[i];
  }

  VkCommandBuffer cmd = beginFrame(frame_);
  if (count_fragments_) resetCounters(cmd, counters_);
  prepareTargets(cmd, color_, &depth_);
  writeTimestamp(frame_, 0);
  beginTargetRendering(cmd, color_, &depth_, true, clear_color);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bindings_.layout, 0, 1,
                          &bindings_.set, 0, nullptr);
  triangles_ = 0;
  lod_instances_.assign(max_lods, 0);
  for (size_t m = 0; m < mesh_count; ++m) {
    const GpuInstancedMesh& mesh = meshes_[m];
    const shader::MeshConstants constants{glm::mat4(1.0f), glm::vec4(mesh.albedo, 1.0f)};
    vkCmdPushConstants(cmd, bindings_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(constants), &constants);
    for (size_t l = 0; l < mesh.lods.size(); ++l) {
      const uint32_t count = counts[m * max_lods + l];
      if (count == 0) continue;
      const GpuLod& lod = mesh.lods[l];
      const VkDeviceSize offset = 0;
      vkCmdBindVertexBuffers(cmd, 0, 1, &lod.vertices.buffer, &offset);
      vkCmdBindIndexBuffer(cmd, lod.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, lod.index_count, count, 0, 0, first[m * max_lods + l]);
      triangles_ += uint64_t(lod.index_count / 3) * count;
      lod_instances_[l] += count;
    }
  }
  vkCmdEndRendering(cmd);
  writeTimestamp(frame_, 1);
  finishTargets(cmd, color_, depth_);
  if (count_fragments_)
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  times_.total_ms = submitFrameAndWait(ctx_, frame_).ms(0, 1);
  shaded_fragments_ = count_fragments_ ? *static_cast<const uint32_t*>(counters_.mapped) : 0;
}

std::vector<float> InstancedMeshes::readViewDepth() {
  std::vector<float> z(size_t(width_) * height_);
  readImage(ctx_, depth_, z.data(), z.size() * sizeof(float));
  for (float& v : z) v = viewDepthFromDepthBuffer(v, near_plane_);
  return z;
}

ColorImage InstancedMeshes::readColor() {
  ColorImage img{width_, height_, std::vector<uint8_t>(size_t(width_) * height_ * 4)};
  readImage(ctx_, color_, img.rgba.data(), img.rgba.size());
  return img;
}

}  // namespace boxcast
