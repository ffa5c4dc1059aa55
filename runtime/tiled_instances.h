// The tiled pass: instances wholly in front of the near plane, and larger than the small-instance
// pass takes (runtime/small_instances.h), are ray-cast by a compute pass in screen tiles
// (shaders/impostor_tiles.comp) straight into the nearest-hit buffer, instead of being drawn as
// boxes. lavapipe shades a box's vertices and sets up its triangles on one thread, and runs the
// fragment shader's whole code for every block of pixels a box touches; here the CPU bins instances
// into tiles and each pixel walks its tile's list near to far, marching only the instances it
// crosses in front of the hit in hand, and shading only the nearest hit.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "bindings.h"
#include "gpu_types.h"
#include "scene/camera.h"
#include "runtime/gpu_assets.h"
#include "runtime/pipelines.h"

namespace boxcast {

class ThreadPool;

inline constexpr uint32_t kTilePixels = BC_TILE_PIXELS;  // bindings.h: impostor_tiles.comp's workgroup

// What binning takes of an instance: its pixels and how near a hit on it can be.
struct TileFootprint {
  glm::ivec2 first, last;  // pixel centres it may cover, inclusive (last < first: none)
  float nearest;           // reversed-Z depth: its box's nearest corner, or its volume sphere's front
};

// Instances binned into tiles, uploaded as they are. Per pack, from a vec4 on: per instance its ray
// record, four vec4 (the eye in box coordinates, w the instance; the rows of the map from a
// view-space direction to box coordinates), computed once here instead of at every pixel that
// tests the instance; per tile that any of its instances may cover three words, the tile
// (x | y << 16) and the word range of its entries. Per entry four words: its instance's ray
// record (word), the nearest a hit on it can be (reversed-Z depth bits; a list runs from the
// nearest, so nothing after an entry is nearer), and the pixels it may cover (x0 | x1 << 16,
// y0 | y1 << 16, inclusive).
struct TileBins {
  std::vector<uint32_t> words;  // the first word_count are this frame's
  size_t word_count = 0;
  std::vector<uint32_t> packs;  // per pack that has tiles: the pack, its first tile's word, its tile count
  size_t entries = 0;           // tile entries in all (statistics)
  // Kept from frame to frame so that binning allocates nothing once warm.
  std::vector<uint32_t> cursor, keys, slots, key_scratch, slot_scratch;
  std::vector<TileFootprint> footprints;
  std::vector<std::vector<uint32_t>> worker_counts;  // per helper worker: its slice's entries per tile
};

// The draw-order buffer (BC_BINDING_DRAW_ORDER) holds four regions one after another, in words:
// the boxes' order, the boxes the near plane cuts, the small instances' order, and the tile bins,
// which start on a vec4 as their ray records are read as vectors. Computed once a frame
// (Renderer::uploadImpostors) and handed to the passes that read them.
struct DrawOrderRegions {
  uint32_t near_boxes = 0;  // the boxes' order is [0, near_boxes)
  uint32_t small = 0;       // the near plane's boxes are [near_boxes, small)
  uint32_t bins = 0;        // the small instances are [small, small + their count); the bins from here
  uint32_t end = 0;         // one past the bins

  static DrawOrderRegions of(uint32_t boxes, uint32_t near_boxes, uint32_t small_instances, uint32_t bin_words) {
    DrawOrderRegions r;
    r.near_boxes = boxes;
    r.small = boxes + near_boxes;
    r.bins = (r.small + small_instances + 3u) & ~3u;
    r.end = r.bins + bin_words;
    return r;
  }
};

// Bins the instances order[offsets[p], offsets[p + 1]) of each pack p into tiles of kTilePixels
// square: each into every tile its footprint touches (its box's projection, within its volume
// sphere's: core/volume_sphere.h), each tile's list sorted near to far. Every instance must lie
// wholly in front of the near plane (its bounding sphere: splitSmallInstances sees to it). With a
// pool, the footprints are shared out over `threads` of its workers (0: one per hardware thread);
// the bins are the same for any count.
void binTiledInstances(const shader::InstanceData* instances, std::span<const uint32_t> order,
                       std::span<const uint32_t> offsets, std::span<const GpuPack> packs, const Camera& camera,
                       uint32_t width_px, uint32_t height_px, TileBins& out, ThreadPool* pool = nullptr,
                       unsigned threads = 0);

// Records the tiled pass after the box pass: one dispatch per pack, a workgroup per tile, reading
// the bins from word `word_base` of the uploaded draw-order buffer. frame_set: descriptor set 0.
void recordTiledInstances(VkCommandBuffer cmd, Pipelines& pipelines, const ImpostorVariant& variant,
                          VkDescriptorSet frame_set, std::span<const GpuPack> packs, const TileBins& bins,
                          uint32_t word_base);

}  // namespace boxcast
