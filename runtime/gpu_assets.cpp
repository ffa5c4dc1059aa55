#include "runtime/gpu_assets.h"

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "bindings.h"
#include "cpu_layer_pyramid.h"
#include "core/accuracy_bar.h"
#include "core/input_error.h"
#include "runtime/vk_descriptors.h"

namespace boxcast {
namespace {

constexpr glm::vec3 kGreyAlbedo{0.75f};  // the baker's colour for meshes without one

GpuImage sampledImage(const VulkanContext& ctx, uint32_t side, uint32_t layers, VkFormat format,
                      VkImageViewType type, uint32_t levels = 1) {
  return createImage(ctx, side, side, layers, format,
                     VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                     VK_IMAGE_ASPECT_COLOR_BIT, type, levels);
}

// The depth layers' texel format. Their values are half floats (halfQuantised: what the pack
// stores and the CPU's searches sample), held as 32-bit floats because lavapipe filters those
// faster: the search's every sample is a bilinear fetch of this image (docs/results/tiled_pass.md
// measures the frames), for twice the memory. Linear filtering of 32-bit floats is optional in
// Vulkan; a device without it gets the half floats themselves.
VkFormat depthFormat(const VulkanContext& ctx) {
  VkFormatProperties properties{};
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), VK_FORMAT_R32G32B32A32_SFLOAT, &properties);
  const bool filters = properties.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  return filters ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
}

// Depth d rounded to half floats, as the pack holds it.
glm::vec4 halfQuantised(glm::vec4 d) { return glm::unpackHalf4x16(glm::packHalf4x16(d)); }

// A depth image of depthFormat(ctx) from half-quantised texels (and the regions' offsets into
// them, in texels): as they are, or packed back into half floats.
GpuImage uploadDepthTexels(const VulkanContext& ctx, uint32_t side, uint32_t layers, VkImageViewType type,
                           uint32_t levels, const std::vector<glm::vec4>& texels,
                           std::vector<VkBufferImageCopy> regions) {
  const VkFormat format = depthFormat(ctx);
  GpuImage image = sampledImage(ctx, side, layers, format, type, levels);
  if (format == VK_FORMAT_R32G32B32A32_SFLOAT) {
    for (VkBufferImageCopy& r : regions) r.bufferOffset *= sizeof(glm::vec4);
    uploadImage(ctx, image, texels.data(), texels.size() * sizeof(glm::vec4), regions);
  } else {
    std::vector<uint64_t> half(texels.size());
    for (size_t t = 0; t < texels.size(); ++t) half[t] = glm::packHalf4x16(texels[t]);
    for (VkBufferImageCopy& r : regions) r.bufferOffset *= sizeof(uint64_t);
    uploadImage(ctx, image, half.data(), half.size() * sizeof(uint64_t), regions);
  }
  return image;
}

// Depth layers first..first+3 of each image in `images` (those past its count as empty, inverted
// pairs (1, 0)), half-quantised, one array layer per image.
GpuImage uploadDepth(const VulkanContext& ctx, const std::vector<const PlanarLayers*>& images,
                     VkImageViewType type, int first = 0) {
  const uint32_t res = uint32_t(images[0]->resolution);
  const size_t texels = size_t(res) * res;
  std::vector<glm::vec4> depth(texels * images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const PlanarLayers& l = *images[i];
    for (size_t t = 0; t < texels; ++t) {
      glm::vec4 d(1.0f, 0.0f, 1.0f, 0.0f);
      for (int c = 0; c < 4 && first + c < l.layer_count; ++c) d[c] = l.depth[t * size_t(l.layer_count) + size_t(first + c)];
      depth[i * texels + t] = halfQuantised(d);
    }
  }
  VkBufferImageCopy whole{};
  whole.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, uint32_t(images.size())};
  whole.imageExtent = {res, res, 1};
  return uploadDepthTexels(ctx, res, uint32_t(images.size()), type, 1, depth, {whole});
}

// Planar depth layers first..first+3 (those past the pack's count as empty, inverted pairs (1, 0))
// with the skip pyramid (shaders/shared/cpu_layer_pyramid.h) as mip levels 1..: level 0 is what
// every march samples (the sampler's maxLod = 0 keeps filtering there), the coarser levels are
// min/max bounds that only kSearchMinMaxSkip reads, with texelFetch.
GpuImage uploadDepthWithPyramid(const VulkanContext& ctx, const PlanarLayers& layers, int first) {
  const uint32_t res = uint32_t(layers.resolution);
  const size_t texels = size_t(res) * res;
  std::vector<glm::vec4> all(texels);  // level 0: exactly what the CPU's searches sample
  for (size_t t = 0; t < texels; ++t) {
    glm::vec4 d(1.0f, 0.0f, 1.0f, 0.0f);
    for (int c = 0; c < 4 && first + c < layers.layer_count; ++c)
      d[c] = layers.depth[t * size_t(layers.layer_count) + size_t(first + c)];
    all[t] = halfQuantised(d);
  }
  // The pyramid's bounds are half floats already (rounded outwards, cpu_layer_pyramid.h).
  const shader::LayerPyramid pyramid = shader::buildLayerPyramid(int(res), int(res), all.data());
  const uint32_t levels = uint32_t(shader::pyramidLevels(pyramid));
  std::vector<VkBufferImageCopy> regions;
  for (uint32_t level = 0; level < levels; ++level) {
    const glm::ivec2 size = pyramid.sizes[level];
    VkBufferImageCopy region{};
    region.bufferOffset = 0;
    if (level > 0) {
      region.bufferOffset = all.size();  // in texels: uploadDepthTexels scales it
      all.insert(all.end(), pyramid.levels[level].begin(), pyramid.levels[level].end());
    }
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
    region.imageExtent = {uint32_t(size.x), uint32_t(size.y), 1};
    regions.push_back(region);
  }

  return uploadDepthTexels(ctx, res, 1, VK_IMAGE_VIEW_TYPE_2D, levels, all, std::move(regions));
}

// Normals (or albedo) of every layer of every image: array layer i * L + l.
GpuImage uploadSurface(const VulkanContext& ctx, const std::vector<const PlanarLayers*>& images,
                       bool albedo) {
  const uint32_t res = uint32_t(images[0]->resolution);
  const uint32_t layers = uint32_t(images[0]->layer_count);
  const size_t texels = size_t(res) * res;
  std::vector<uint32_t> rgba(texels * layers * images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const PlanarLayers& l = *images[i];
    for (uint32_t layer = 0; layer < layers; ++layer)
      for (size_t t = 0; t < texels; ++t) {
        glm::vec3 v;
        if (albedo)
          v = l.albedo.empty() ? kGreyAlbedo : l.albedo[t * layers + layer];
        else
          v = l.normal[t * layers + layer] * 0.5f + 0.5f;
        rgba[(i * layers + layer) * texels + t] = glm::packUnorm4x8(glm::vec4(v, 1.0f));
      }
  }
  GpuImage image = sampledImage(ctx, res, uint32_t(images.size()) * layers, VK_FORMAT_R8G8B8A8_UNORM,
                                VK_IMAGE_VIEW_TYPE_2D_ARRAY);
  uploadImage(ctx, image, rgba.data(), rgba.size() * sizeof(uint32_t));
  return image;
}

// Cap flags of layers first..first+3 of each image in `images` (raycast.h, "Caps"), one array layer
// per image: RGBA8, channel c = layer first + c's flag (PlanarLayers::cap, 255 a cap).
GpuImage uploadCaps(const VulkanContext& ctx, const std::vector<const PlanarLayers*>& images,
                    VkImageViewType type, int first) {
  const uint32_t res = uint32_t(images[0]->resolution);
  const size_t texels = size_t(res) * res;
  std::vector<uint32_t> flags(texels * images.size(), 0u);
  for (size_t i = 0; i < images.size(); ++i) {
    const PlanarLayers& l = *images[i];
    for (size_t t = 0; t < texels; ++t) {
      glm::vec4 c(0.0f);
      for (int k = 0; k < 4 && first + k < l.layer_count; ++k)
        c[k] = float(l.cap[t * size_t(l.layer_count) + size_t(first + k)]) / float(kCapFlag);
      flags[i * texels + t] = glm::packUnorm4x8(c);
    }
  }
  GpuImage image = sampledImage(ctx, res, uint32_t(images.size()), VK_FORMAT_R8G8B8A8_UNORM, type);
  uploadImage(ctx, image, flags.data(), flags.size() * sizeof(uint32_t));
  return image;
}

// A 1-texel image for a binding the pack's representation does not use.
GpuImage standIn(const VulkanContext& ctx, uint32_t layers, VkImageViewType type) {
  std::vector<uint64_t> texel(layers, glm::packHalf4x16(glm::vec4(1.0f, 0.0f, 1.0f, 0.0f)));
  GpuImage image = sampledImage(ctx, 1, layers, VK_FORMAT_R16G16B16A16_SFLOAT, type);
  uploadImage(ctx, image, texel.data(), texel.size() * sizeof(uint64_t));
  return image;
}

}  // namespace

Representation representationFromName(const std::string& field, const std::string& name) {
  if (name == "auto") return Representation::automatic;
  if (name == "planar") return Representation::planar;
  if (name == "cube") return Representation::cube;
  throw InputError(field, "expected auto, planar or cube, got '" + name + "'");
}

GpuPack uploadPack(const VulkanContext& ctx, const Pack& pack, const std::string& name,
                   Representation representation, VkDescriptorPool pool,
                   VkDescriptorSetLayout layout, VkSampler sampler, glm::vec3 tint) {
  GpuPack gpu;
  gpu.animated = pack.manifest.animation.has_value();
  const PlanarLayers& planar = gpu.animated ? pack.planar_atlas : pack.planar;
  const bool has_planar = planar.resolution > 0;
  const bool has_cube = pack.cube.has_value() && pack.cube->resolution > 0;
  gpu.cube = representation == Representation::cube ||
             (representation == Representation::automatic &&
              automaticRepresentation(pack.manifest.report, has_planar, has_cube) == "cube");
  if (gpu.cube ? !has_cube : !has_planar)
    throw InputError(name, std::string("the pack has no ") + (gpu.cube ? "cube map" : "planar layers") +
                               " to draw");
  const int layer_count = gpu.cube ? pack.cube->layer_count : planar.layer_count;
  // The shader marches one RGBA texture of up to 4 layers, or two of them.
  if (gpu.cube && layer_count != 4 && layer_count != 8)
    throw InputError(name, "a cube map is drawn with 4 or 8 layers (this one has " + std::to_string(layer_count) + ")");
  gpu.eight_layers = layer_count > 4;

  std::vector<const PlanarLayers*> images;
  if (gpu.cube) {
    for (const PlanarLayers& face : pack.cube->faces) images.push_back(&face);
    gpu.cube_layers = uploadDepth(ctx, images, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
    gpu.cube_layers_high = gpu.eight_layers ? uploadDepth(ctx, images, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 4)
                                            : standIn(ctx, 1, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
    gpu.depth_layers = standIn(ctx, 1, VK_IMAGE_VIEW_TYPE_2D);
  } else {
    images.push_back(&planar);
    gpu.depth_layers = uploadDepthWithPyramid(ctx, planar, 0);
    gpu.cube_layers = standIn(ctx, 6, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
    gpu.cube_layers_high = standIn(ctx, 1, VK_IMAGE_VIEW_TYPE_2D_ARRAY);
  }
  gpu.depth_layers_high = gpu.eight_layers && !gpu.cube ? uploadDepthWithPyramid(ctx, planar, 4)
                                                        : standIn(ctx, 1, VK_IMAGE_VIEW_TYPE_2D);
  gpu.normals = uploadSurface(ctx, images, false);
  gpu.albedo = uploadSurface(ctx, images, true);
  // Cap flags: every grid of the representation holds them, or none does (dropUnusedCaps).
  gpu.caps = !images[0]->cap.empty();
  for (const PlanarLayers* grid : images)
    if (grid->cap.size() != (gpu.caps ? grid->depth.size() : 0))
      throw InputError(name, "cap flags missing on some grids or of the wrong size");
  const bool planar_caps = gpu.caps && !gpu.cube, cube_caps = gpu.caps && gpu.cube;
  if (planar_caps) gpu.cap_layers = uploadCaps(ctx, images, VK_IMAGE_VIEW_TYPE_2D, 0);
  if (planar_caps && gpu.eight_layers) gpu.cap_layers_high = uploadCaps(ctx, images, VK_IMAGE_VIEW_TYPE_2D, 4);
  if (cube_caps) gpu.cube_caps = uploadCaps(ctx, images, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0);
  if (cube_caps && gpu.eight_layers) gpu.cube_caps_high = uploadCaps(ctx, images, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 4);
  // A cap binding the shader does not read (no caps, or not drawn) takes an image of its type that
  // is bound anyway: the shader reads cap flags only where the pipeline says the pack has them.
  const auto capImage = [](const GpuImage& caps, const GpuImage& other) { return caps.view ? &caps : &other; };

  gpu.descriptors = allocateDescriptorSet(ctx.device(), pool, layout);
  const uint32_t bindings[BC_PACK_BINDINGS] = {BC_BINDING_DEPTH_LAYERS,      BC_BINDING_NORMALS,
                                               BC_BINDING_CUBE_LAYERS,       BC_BINDING_ALBEDO,
                                               BC_BINDING_DEPTH_LAYERS_HIGH, BC_BINDING_CUBE_LAYERS_HIGH,
                                               BC_BINDING_CAP_LAYERS,        BC_BINDING_CAP_LAYERS_HIGH,
                                               BC_BINDING_CUBE_CAPS,         BC_BINDING_CUBE_CAPS_HIGH};
  const GpuImage* bound[BC_PACK_BINDINGS] = {&gpu.depth_layers,
                                             &gpu.normals,
                                             &gpu.cube_layers,
                                             &gpu.albedo,
                                             &gpu.depth_layers_high,
                                             &gpu.cube_layers_high,
                                             capImage(gpu.cap_layers, gpu.depth_layers_high),
                                             capImage(gpu.cap_layers_high, gpu.depth_layers_high),
                                             capImage(gpu.cube_caps, gpu.cube_layers_high),
                                             capImage(gpu.cube_caps_high, gpu.cube_layers_high)};
  DescriptorWrite writes[BC_PACK_BINDINGS];
  for (int i = 0; i < BC_PACK_BINDINGS; ++i)
    writes[i] = imageDescriptor(bindings[i], VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler,
                                bound[i]->view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  writeDescriptorSet(ctx.device(), gpu.descriptors, writes);

  const Box& box = pack.manifest.box;
  shader::PackConstants& c = gpu.constants;
  c.box_min = glm::vec4(box.min, 0.0f);
  c.box_size = glm::vec4(box.size(), 0.0f);
  c.albedo = glm::vec4(tint, 1.0f);
  c.layer_info = glm::ivec4(planar.axis, layer_count, 1, 0);
  if (has_cube) {
    c.cube_centre = glm::vec4(box.toUnit(pack.cube->centre), 0.0f);
    c.cube_scale = glm::vec4(box.size() / pack.cube->radius, 0.0f);
  }
  if (gpu.animated) {
    const Animation& a = *pack.manifest.animation;
    const TileGrid& grid = gpu.cube ? a.cube_tiles : a.planar_tiles;
    c.layer_info.z = a.frame_count;
    c.tiles = glm::vec4(float(grid.columns), float(grid.tile_resolution), float(grid.gutter), 0.0f);
  }
  // The tiled pass's proxy (runtime/tiled_instances.h), around every frame of an animated pack (a
  // cube map's sphere reads its radial depths alone, so its atlas is bounded as a still cube is).
  const Animation* animation = gpu.animated ? &*pack.manifest.animation : nullptr;
  gpu.volume = gpu.cube ? cubeVolumeSphere(*pack.cube)
                        : planarVolumeSphere(planar, box, animation ? &animation->planar_tiles : nullptr);
  c.box_min.w = gpu.volume.centre.x;
  c.box_size.w = gpu.volume.centre.y;
  c.cube_scale.w = gpu.volume.centre.z;
  c.tiles.w = gpu.volume.radius;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                      (corner & 4) ? box.max.z : box.min.z);
    gpu.bounding_radius = std::max(gpu.bounding_radius, glm::length(p));
  }
  return gpu;
}

uint64_t packGpuBytes(const Pack& pack, bool cube) {
  // The stand-ins uploadPack binds: 1 texel each, the cube map's stand-in 6.
  constexpr uint64_t kDepthTexel = 8, kSurfaceTexel = 4, kCapTexel = 4;
  const PlanarLayers& planar = pack.manifest.animation ? pack.planar_atlas : pack.planar;
  if (cube) {
    if (!pack.cube) return 0;
    const uint64_t texels = uint64_t(pack.cube->resolution) * uint64_t(pack.cube->resolution) * kCubeFaces;
    const uint64_t depth_images = pack.cube->layer_count > 4 ? 2 : 1;
    const uint64_t stand_ins = (depth_images == 2 ? 2 : 3) * kDepthTexel;
    const uint64_t caps = pack.cube->faces[0].cap.empty() ? 0 : depth_images * kCapTexel;
    return texels * (depth_images * kDepthTexel + 2 * kSurfaceTexel * uint64_t(pack.cube->layer_count) + caps) +
           stand_ins;
  }
  if (planar.resolution == 0) return 0;
  // Level 0, then the pyramid's levels: halved while the side stays even (cpu_layer_pyramid.h).
  uint64_t depth_texels = uint64_t(planar.resolution) * uint64_t(planar.resolution);
  for (int side = planar.resolution / 2;; side /= 2) {
    depth_texels += uint64_t(side) * uint64_t(side);
    if (side < 2 || side % 2 != 0) break;
  }
  const uint64_t depth_images = planar.layer_count > 4 ? 2 : 1;
  const uint64_t texels = uint64_t(planar.resolution) * uint64_t(planar.resolution);
  const uint64_t stand_ins = (6 + 1 + (depth_images == 2 ? 0 : 1)) * kDepthTexel;
  const uint64_t caps = planar.cap.empty() ? 0 : texels * depth_images * kCapTexel;
  return depth_images * depth_texels * kDepthTexel + texels * 2 * kSurfaceTexel * uint64_t(planar.layer_count) +
         caps + stand_ins;
}

void destroyPack(const VulkanContext& ctx, GpuPack& pack) {
  destroyImage(ctx, pack.depth_layers);
  destroyImage(ctx, pack.depth_layers_high);
  destroyImage(ctx, pack.cube_layers);
  destroyImage(ctx, pack.cube_layers_high);
  destroyImage(ctx, pack.cap_layers);
  destroyImage(ctx, pack.cap_layers_high);
  destroyImage(ctx, pack.cube_caps);
  destroyImage(ctx, pack.cube_caps_high);
  destroyImage(ctx, pack.normals);
  destroyImage(ctx, pack.albedo);
  pack.descriptors = VK_NULL_HANDLE;  // freed with its pool
}

}  // namespace boxcast
