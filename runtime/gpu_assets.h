// Packs and polygon meshes as the GPU holds them.
#pragma once

#include <cstdint>

#include "core/volume_sphere.h"
#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "gpu_types.h"
#include "runtime/gpu_mesh.h"
#include "runtime/vk_resources.h"

namespace boxcast {

// Which of a pack's representations to draw. automatic: planar when the pack has it, else cube.
enum class Representation { automatic, planar, cube };
// "auto", "planar" or "cube"; throws InputError naming `field` (a flag or scene field) otherwise.
Representation representationFromName(const std::string& field, const std::string& name);

struct GpuPack {
  GpuImage depth_layers;  // RGBA16F 2D: planar layers 0..3 (a 1-texel stand-in for a cube pack)
  GpuImage depth_layers_high;  // RGBA16F 2D: planar layers 4..7 (a stand-in below 8 layers)
  GpuImage cube_layers;   // RGBA16F array of 6 faces (a 1-texel stand-in for a planar pack)
  GpuImage cube_layers_high;  // RGBA16F array of 6 faces: cube layers 4..7 (a stand-in below 8 layers)
  // Cap flags (bindings.h), only where the drawn representation has caps; an unused cap binding
  // takes an image of its type that is bound anyway (the shader does not read it).
  GpuImage cap_layers;       // RGBA8 2D: planar cap flags of layers 0..3
  GpuImage cap_layers_high;  // RGBA8 2D: planar cap flags of layers 4..7
  GpuImage cube_caps;        // RGBA8 array of 6 faces: cube cap flags of layers 0..3
  GpuImage cube_caps_high;   // RGBA8 array of 6 faces: cube cap flags of layers 4..7
  GpuImage normals;       // RGBA8 array, indexed as BC_BINDING_NORMALS says
  GpuImage albedo;        // RGBA8 array, indexed like the normals
  VkDescriptorSet descriptors = VK_NULL_HANDLE;
  shader::PackConstants constants{};
  bool cube = false;      // drawn as a cube map
  bool animated = false;  // frames in an atlas
  bool eight_layers = false;  // layers 4..7 in depth_layers_high (planar) or cube_layers_high
  bool caps = false;          // the drawn representation flags caps (an open mesh's), in the cap images
  float bounding_radius = 0.0f;  // about the model origin, bounds the whole box
  // Around what the drawn representation holds (core/volume_sphere.h; the box's own for an
  // animated pack), model units; also in the constants (PackConstants).
  VolumeSphere volume;
  // The scene material's Beer-Lambert coefficient per world unit and channel (core/material.h:
  // density * (1 - absorption colour)); read only where the scene asks for absorption.
  glm::vec3 absorption_coefficient{0.0f};
  // The scene material's reflectance at normal incidence (Material::normalReflectance) and index
  // of refraction; read only where the scene asks for reflection or refraction.
  float normal_reflectance = 0.04f;
  float ior = 1.5f;
};

// Throws InputError naming `name` if the pack has nothing the runtime can draw as asked.
GpuPack uploadPack(const VulkanContext& ctx, const Pack& pack, const std::string& name,
                   Representation representation, VkDescriptorPool pool,
                   VkDescriptorSetLayout layout, VkSampler sampler, glm::vec3 tint);
void destroyPack(const VulkanContext& ctx, GpuPack& pack);

// The bytes uploadPack allocates on the GPU for `pack` drawn as a cube map or as planar layers: the
// depth images (RGBA16F; planar with its skip pyramid as mips, twice for 8 layers), the normals and
// the albedo (RGBA8 per layer), the cap flags (RGBA8 per 4 layers, where the pack has caps), and the
// 1-texel stand-ins.
uint64_t packGpuBytes(const Pack& pack, bool cube);

}  // namespace boxcast
