// Packs and polygon meshes as the GPU holds them.
#pragma once

#include <cstdint>

#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "gpu_types.h"
#include "runtime/vk_resources.h"

namespace boxcast {

struct GpuPack {
  GpuImage depth_layers;  // RGBA16F, planar layers 0..3
  GpuImage normals;       // RGBA8 array, one layer per depth layer
  VkDescriptorSet descriptors = VK_NULL_HANDLE;
  shader::PackConstants constants{};
  float bounding_radius = 0.0f;  // about the model origin, bounds the whole box
};

GpuPack uploadPack(const VulkanContext& ctx, const Pack& pack, VkDescriptorPool pool,
                   VkDescriptorSetLayout layout, VkSampler sampler, glm::vec3 albedo);
void destroyPack(const VulkanContext& ctx, GpuPack& pack);

// Non-indexed triangles (3 vertices each: position, corner normal), so creases stay sharp.
struct GpuMesh {
  GpuBuffer vertices;
  uint32_t vertex_count = 0;
};

GpuMesh uploadMesh(const VulkanContext& ctx, const TriangleMesh& mesh);
void destroyMesh(const VulkanContext& ctx, GpuMesh& mesh);

}  // namespace boxcast
