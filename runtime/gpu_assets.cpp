#include "runtime/gpu_assets.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "bindings.h"
#include "runtime/vk_check.h"

namespace boxcast {

GpuPack uploadPack(const VulkanContext& ctx, const Pack& pack, VkDescriptorPool pool,
                   VkDescriptorSetLayout layout, VkSampler sampler, glm::vec3 albedo) {
  const PlanarLayers& planar = pack.planar;
  if (planar.layer_count != 4)
    throw VulkanError("uploadPack: only 4-layer planar packs are drawn so far");
  const uint32_t res = static_cast<uint32_t>(planar.resolution);
  const size_t texels = static_cast<size_t>(res) * res;

  GpuPack gpu;
  std::vector<uint64_t> half_depth(texels);
  for (size_t t = 0; t < texels; ++t) {
    const float* d = &planar.depth[t * 4];
    half_depth[t] = glm::packHalf4x16(glm::vec4(d[0], d[1], d[2], d[3]));
  }
  gpu.depth_layers = createImage(ctx, res, res, 1, VK_FORMAT_R16G16B16A16_SFLOAT,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                 VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D);
  uploadImage(ctx, gpu.depth_layers, half_depth.data(), half_depth.size() * sizeof(uint64_t));

  // Layer after layer, as the array image wants them.
  const uint32_t layers = static_cast<uint32_t>(planar.layer_count);
  std::vector<uint32_t> normals(texels * layers);
  for (uint32_t l = 0; l < layers; ++l)
    for (size_t t = 0; t < texels; ++t) {
      const glm::vec3 n = planar.normal[t * layers + l];
      normals[l * texels + t] = glm::packUnorm4x8(glm::vec4(n * 0.5f + 0.5f, 1.0f));
    }
  gpu.normals = createImage(ctx, res, res, layers, VK_FORMAT_R8G8B8A8_UNORM,
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                            VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
  uploadImage(ctx, gpu.normals, normals.data(), normals.size() * sizeof(uint32_t));

  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &alloc, &gpu.descriptors));
  VkDescriptorImageInfo images[2] = {
      {sampler, gpu.depth_layers.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
      {sampler, gpu.normals.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet writes[2]{};
  const uint32_t bindings[2] = {BC_BINDING_DEPTH_LAYERS, BC_BINDING_NORMALS};
  for (int i = 0; i < 2; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = gpu.descriptors;
    writes[i].dstBinding = bindings[i];
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    writes[i].pImageInfo = &images[i];
  }
  vkUpdateDescriptorSets(ctx.device(), 2, writes, 0, nullptr);

  const Box& box = pack.manifest.box;
  gpu.constants.box_min = glm::vec4(box.min, 0.0f);
  gpu.constants.box_size = glm::vec4(box.size(), 0.0f);
  gpu.constants.albedo = glm::vec4(albedo, 1.0f);
  gpu.constants.layer_info = glm::ivec4(planar.axis, planar.layer_count, 0, 0);
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 corner((c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y,
                           (c & 4) ? box.max.z : box.min.z);
    gpu.bounding_radius = std::max(gpu.bounding_radius, glm::length(corner));
  }
  return gpu;
}

void destroyPack(const VulkanContext& ctx, GpuPack& pack) {
  destroyImage(ctx, pack.depth_layers);
  destroyImage(ctx, pack.normals);
  pack.descriptors = VK_NULL_HANDLE;  // freed with its pool
}

GpuMesh uploadMesh(const VulkanContext& ctx, const TriangleMesh& mesh) {
  GpuMesh gpu;
  gpu.vertex_count = static_cast<uint32_t>(mesh.triangles.size() * 3);
  std::vector<glm::vec3> interleaved;
  interleaved.reserve(gpu.vertex_count * 2);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      interleaved.push_back(mesh.positions[mesh.triangles[t][k]]);
      interleaved.push_back(mesh.corner_normals[3 * t + k]);
    }
  const VkDeviceSize bytes = std::max<VkDeviceSize>(interleaved.size() * sizeof(glm::vec3), 16);
  gpu.vertices = createBuffer(ctx, bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::memcpy(gpu.vertices.mapped, interleaved.data(), interleaved.size() * sizeof(glm::vec3));
  return gpu;
}

void destroyMesh(const VulkanContext& ctx, GpuMesh& mesh) { destroyBuffer(ctx, mesh.vertices); }

}  // namespace boxcast
