#include "runtime/gpu_mesh.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "bindings.h"
#include "runtime/vk_check.h"
#include "runtime/vk_descriptors.h"

namespace boxcast {
namespace {

VkSamplerAddressMode addressMode(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::clamp_to_edge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case TextureWrap::mirrored_repeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case TextureWrap::repeat:
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
  }
}

// Bilinear without mips, as AlbedoImage::sampleLinear filters (the bake and the ray tracer).
VkSampler createAlbedoSampler(VkDevice device, TextureWrap wrap_u, TextureWrap wrap_v) {
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = info.minFilter = VK_FILTER_LINEAR;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = addressMode(wrap_u);
  info.addressModeV = addressMode(wrap_v);
  info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  info.maxLod = 0.0f;
  VkSampler sampler = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSampler(device, &info, nullptr, &sampler));
  return sampler;
}

GpuImage uploadAlbedo(const VulkanContext& ctx, uint32_t width, uint32_t height, const uint8_t* rgba8) {
  GpuImage image = createImage(ctx, width, height, 1, VK_FORMAT_R8G8B8A8_SRGB,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT,
                               VK_IMAGE_VIEW_TYPE_2D);
  uploadImage(ctx, image, rgba8, size_t(width) * height * 4);
  return image;
}

}  // namespace

std::vector<MeshVertex> meshVertices(const TriangleMesh& mesh, std::vector<GpuMeshPart>* parts) {
  const size_t count = mesh.triangles.size();
  // Triangles grouped by material, in file order within each.
  std::vector<uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  auto material = [&](uint32_t t) { return t < mesh.triangle_materials.size() ? mesh.triangle_materials[t] : 0u; };
  if (!mesh.triangle_materials.empty())
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return material(a) < material(b); });
  const bool colour = mesh.hasColour();
  std::vector<MeshVertex> vertices;
  vertices.reserve(3 * count);
  for (size_t i = 0; i < count; ++i) {
    const uint32_t t = order[i];
    const SurfaceMaterial* surface = mesh.materialOf(t);
    if (parts && (parts->empty() || (colour && material(t) != material(order[i - 1]))))
      parts->push_back({uint32_t(vertices.size()), 0, surface, VK_NULL_HANDLE});
    const bool textured = surface && surface->texture && 3 * t + 2 < mesh.corner_uvs.size();
    for (int k = 0; k < 3; ++k) {
      const size_t c = 3 * size_t(t) + k;
      const glm::vec2 uv = textured ? mesh.corner_uvs[c] : glm::vec2(0.0f);
      vertices.push_back({mesh.positions[mesh.triangles[t][k]], mesh.corner_normals[c],
                          colour ? mesh.cornerFactor(c) : glm::vec3(1.0f), glm::vec2(uv.x, 1.0f - uv.y)});
    }
    if (parts) parts->back().vertex_count += 3;
  }
  return vertices;
}

GpuMesh uploadMesh(const VulkanContext& ctx, const TriangleMesh& mesh, VkDescriptorSetLayout material_layout) {
  GpuMesh gpu;
  gpu.vertex_count = uint32_t(mesh.triangles.size() * 3);
  gpu.bounds = mesh.bounds();
  const std::vector<MeshVertex> vertices = meshVertices(mesh, &gpu.parts);
  const VkDeviceSize bytes = std::max<VkDeviceSize>(vertices.size() * sizeof(MeshVertex), 16);
  gpu.vertices = createBuffer(ctx, bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  if (!vertices.empty()) std::memcpy(gpu.vertices.mapped, vertices.data(), vertices.size() * sizeof(MeshVertex));

  VkDevice device = ctx.device();
  const uint8_t white[4] = {255, 255, 255, 255};
  gpu.textures.push_back(uploadAlbedo(ctx, 1, 1, white));
  const uint32_t set_count = std::max<uint32_t>(1, uint32_t(gpu.parts.size()));
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, set_count};
  gpu.pool = createDescriptorPool(device, set_count, {&size, 1});
  // Each texture uploads once, however many parts share it.
  std::vector<std::pair<const AlbedoImage*, size_t>> uploaded;
  for (GpuMeshPart& part : gpu.parts) {
    size_t texture = 0;
    TextureWrap wrap_u = TextureWrap::repeat, wrap_v = TextureWrap::repeat;
    if (const SurfaceMaterial* surface = part.surface; surface && surface->texture && !mesh.corner_uvs.empty()) {
      const AlbedoImage* image = surface->texture.get();
      const auto found = std::find_if(uploaded.begin(), uploaded.end(), [&](const auto& u) { return u.first == image; });
      if (found != uploaded.end()) {
        texture = found->second;
      } else {
        gpu.textures.push_back(uploadAlbedo(ctx, uint32_t(image->width), uint32_t(image->height), image->rgba8.data()));
        texture = gpu.textures.size() - 1;
        uploaded.emplace_back(image, texture);
      }
      wrap_u = surface->wrap_u;
      wrap_v = surface->wrap_v;
    }
    gpu.samplers.push_back(createAlbedoSampler(device, wrap_u, wrap_v));
    part.material = allocateDescriptorSet(device, gpu.pool, material_layout);
    const DescriptorWrite write = imageDescriptor(BC_BINDING_MESH_ALBEDO, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                                  gpu.samplers.back(), gpu.textures[texture].view,
                                                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    writeDescriptorSet(device, part.material, {&write, 1});
    part.surface = nullptr;  // the mesh it points into is the caller's
  }
  return gpu;
}

void destroyMesh(const VulkanContext& ctx, GpuMesh& mesh) {
  destroyBuffer(ctx, mesh.vertices);
  for (GpuImage& image : mesh.textures) destroyImage(ctx, image);
  for (VkSampler sampler : mesh.samplers) vkDestroySampler(ctx.device(), sampler, nullptr);
  if (mesh.pool) vkDestroyDescriptorPool(ctx.device(), mesh.pool, nullptr);
  mesh.textures.clear();
  mesh.samplers.clear();
  mesh.parts.clear();
  mesh.pool = VK_NULL_HANDLE;
}

}  // namespace boxcast
