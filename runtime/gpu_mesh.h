// Polygon meshes as the GPU holds them, with their materials: the ground truth's `--mode mesh`
// draws the same colour the baker bakes (core/triangle_mesh.h, albedoAt), so that a difference
// between the two images is the impostor's.
#pragma once

#include <cstdint>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "core/box.h"
#include "core/triangle_mesh.h"
#include "runtime/vk_resources.h"

namespace boxcast {

// One vertex of a mesh's non-indexed triangles (shaders/mesh.vert's inputs, in this order).
struct MeshVertex {
  glm::vec3 position;  // model units
  glm::vec3 normal;    // the corner normal
  glm::vec3 factor;    // linear colour factor: TriangleMesh::cornerFactor (white for a mesh without colour)
  glm::vec2 uv;        // texture coordinate as the sampler takes it: (u, 1 - v)
};
static_assert(sizeof(MeshVertex) == 44 && offsetof(MeshVertex, factor) == 24 && offsetof(MeshVertex, uv) == 36);

// A run of the mesh's triangles that share a material, and the albedo texture they read
// (set BC_SET_MESH_MATERIAL; a white texel for a material without a texture).
struct GpuMeshPart {
  uint32_t first_vertex = 0, vertex_count = 0;
  const SurfaceMaterial* surface = nullptr;  // the mesh's material (upload only); none: untextured
  VkDescriptorSet material = VK_NULL_HANDLE;
};

// Non-indexed triangles (3 vertices each), so creases stay sharp, grouped into parts by material.
struct GpuMesh {
  GpuBuffer vertices;
  uint32_t vertex_count = 0;
  Box bounds;  // model space (the shadow map's fit)
  std::vector<GpuMeshPart> parts;
  std::vector<GpuImage> textures;  // sRGB RGBA8; [0] is the white texel
  std::vector<VkSampler> samplers;  // one per part: its material's wrap modes
  VkDescriptorPool pool = VK_NULL_HANDLE;  // the parts' sets
};

// `material_layout`: the layout of set BC_SET_MESH_MATERIAL (Pipelines::meshMaterialSetLayout).
GpuMesh uploadMesh(const VulkanContext& ctx, const TriangleMesh& mesh, VkDescriptorSetLayout material_layout);
void destroyMesh(const VulkanContext& ctx, GpuMesh& mesh);

// The vertices uploadMesh writes, parts in material order (what a test can check on the CPU).
std::vector<MeshVertex> meshVertices(const TriangleMesh& mesh, std::vector<GpuMeshPart>* parts = nullptr);

}  // namespace boxcast
