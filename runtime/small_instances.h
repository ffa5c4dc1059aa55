// The small-instance pass: instances a few pixels across are ray-cast by a compute pass
// (shaders/impostor_small.comp) straight into the nearest-hit buffer, instead of being drawn as
// boxes. lavapipe shades a box's vertices on one thread and sets up its 12 triangles for the few
// pixels they cover; the compute pass runs on every core and marches each such pixel once.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "bindings.h"
#include "gpu_types.h"
#include "scene/camera.h"
#include "runtime/gpu_assets.h"
#include "runtime/pipelines.h"

namespace boxcast {

class ThreadPool;

// `variant` as pack `pack` draws it: its representation, animation and layer count.
inline ImpostorVariant packVariant(ImpostorVariant variant, const GpuPack& pack) {
  variant.cube = pack.cube;
  variant.animated = pack.animated;
  variant.eight_layers = pack.eight_layers;
  variant.caps = pack.caps;
  // The pack's material, only where the scene asks for absorption (else every pack shares the
  // coefficient 0 and today's pipelines).
  variant.absorption_coefficient = variant.absorption ? pack.absorption_coefficient : glm::vec3(0.0f);
  variant.normal_reflectance = variant.reflection ? pack.normal_reflectance : kUnsetNormalReflectance;
  variant.ior = variant.refraction ? pack.ior : kUnsetIor;
  return variant;
}

// An instance whose bounding sphere spans at most this radius in pixels (measured at its centre's
// view depth) goes to the small-instance pass. Past it the tiled pass wins (runtime/tiled_instances.h):
// its vectors are blocks of pixels, and an instance this small leaves most of a block idle; below it
// the tiled pass measured 1.4x slower on 4-pixel asteroids (docs/results/small_instances.md).
inline constexpr float kSmallInstanceRadiusPixels = 5.0f;

// A draw order split in three, each part grouped by pack like the whole (pack p's part is
// order[offsets[p], offsets[p + 1]), near to far as it was).
struct InstanceSplit {
  std::vector<uint32_t> box_order, box_offsets;      // drawn as boxes
  std::vector<uint32_t> small_order, small_offsets;  // ray-cast by the small-instance pass
  std::vector<uint32_t> tiled_order, tiled_offsets;  // ray-cast by the tiled pass (runtime/tiled_instances.h)
  size_t smallCount() const { return small_order.size(); }
  size_t tiledCount() const { return tiled_order.size(); }
  // Per helper worker, its slice of a pack, split; kept from frame to frame (allocates nothing warm).
  struct Part {
    std::vector<uint32_t> box, small, tiled;
  };
  std::vector<Part> parts;
};

// Splits the draw order (slot i is instances[order[i]], order null: instances[i]; pack p's slots
// are [pack_offsets[p], pack_offsets[p + 1])) by screen size. An instance wholly in front of the
// near plane (with a margin) is small when its bounding sphere's radius (pack_radius[p] times the
// largest scale) spans at most max_radius_px, and tiled otherwise if `tiles` (else a box). The
// near plane's boxes stay boxes. height_px: the image height. With a pool, each pack's slots are
// shared out over `threads` of its workers (0: one per hardware thread), to the same split.
void splitSmallInstances(const shader::InstanceData* instances, const uint32_t* order,
                         std::span<const uint32_t> pack_offsets, std::span<const float> pack_radius,
                         const Camera& camera, uint32_t height_px, float max_radius_px, bool tiles,
                         InstanceSplit& out, ThreadPool* pool = nullptr, unsigned threads = 0);

// One dispatch of an impostor compute pass over `pack`: `pipeline` (a variant of the pack's), its
// descriptors as set 1, its constants and `span` pushed (impostor_common.glsl, PackBlock), and
// `groups` workgroups in rows of kComputeGroupsPerRow (a dispatch's x is limited).
inline constexpr uint32_t kComputeGroupsPerRow = BC_COMPUTE_GROUPS_PER_ROW;  // bindings.h
void dispatchImpostorPass(VkCommandBuffer cmd, Pipelines& pipelines, VkPipeline pipeline, const GpuPack& pack,
                          glm::uvec4 span, uint32_t groups);

// Records the small-instance pass between the box pass and the nearest-hit resolve: one dispatch
// per pack over its slots of the draw order, which start at draw_slot_base in the uploaded order
// buffer. frame_set: descriptor set 0 (frame, instances, draw order, nearest-hit buffer).
void recordSmallInstances(VkCommandBuffer cmd, Pipelines& pipelines, const ImpostorVariant& variant,
                          VkDescriptorSet frame_set, std::span<const GpuPack> packs, const InstanceSplit& split,
                          uint32_t draw_slot_base);

}  // namespace boxcast
