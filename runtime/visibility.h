// Per-frame CPU visibility: frustum culling and front-to-back sorting of instances, so that the
// impostor pass fills near pixels first and later fragments can be rejected before they march.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "gpu_types.h"

namespace boxcast {

using shader::InstanceData;

// Six planes (a,b,c,d), inside where dot(plane.xyz, p) + plane.w >= 0, extracted from a
// view-projection matrix. Works with the runtime's reversed-Z infinite projection (whose far plane
// is degenerate and is dropped).
struct Frustum {
  glm::vec4 planes[6];
  int plane_count = 0;
  static Frustum fromViewProjection(const glm::mat4& view_proj);
  bool intersectsSphere(const glm::vec3& centre, float radius) const;
};

// The radius of the sphere about an instance's position that bounds its box: its pack's radius
// (about the model origin) times its largest scale. The cull, the small-instance split, the
// near-plane check and the shadow map's fit all bound an instance so.
inline float instanceBoundingRadius(const InstanceData& inst, float pack_radius) {
  const glm::vec3 s = glm::abs(glm::vec3(inst.scale_pack));
  return pack_radius * std::max({s.x, s.y, s.z});
}

// The instances that survive culling, grouped by pack (one instanced draw per pack) and, inside a
// group, sorted near to far by view depth.
struct VisibleSet {
  std::vector<InstanceData> instances;  // drawable order
  std::vector<uint32_t> pack_offsets;   // group p is instances[pack_offsets[p], pack_offsets[p+1])
};

// The visible instances as a draw order over the caller's instances (cullAndSortDrawOrder): what
// the renderer draws through without gathering the instances (FrameInput::ordered).
struct DrawOrder {
  std::span<const InstanceData> instances;  // all of them, as given; must outlive the frame's render
  // 0: the instances may differ every frame (the renderer uploads them each frame); else they are
  // uploaded only when this differs from the last frame's (a caller bumps it when they change).
  uint64_t instances_version = 0;
  std::vector<uint32_t> order;          // indices into `instances`, in VisibleSet's arrangement
  std::vector<uint32_t> pack_offsets;   // group p is order[pack_offsets[p], pack_offsets[p+1])
};

// The project's worker pool (core/thread_pool.h): persistent threads, so a frame spawns none.
class ThreadPool;

// Sort keys: pack index in the top bits, the view depth quantised linearly over the visible depth
// range below, kSortKeyBits in all so that two 11-bit radix passes sort them. With P packs the
// depth gets visibilityDepthBits(P) bits; the quantum is (max - min visible depth) / (2^bits - 1)
// and the order is exact up to it: two instances whose depths differ by more than one quantum are
// always near to far, closer ones may swap (among equal keys the input order is kept).
inline constexpr int kSortKeyBits = 22;
int visibilityDepthBits(uint32_t pack_count);

// Reused between frames so the per-frame work allocates nothing once warm.
struct VisibilityScratch {
  std::vector<uint64_t> items, items_tmp;  // (key << 32) | instance index; the cull's depths
  std::vector<uint32_t> packs;             // per survivor, before keys exist
  std::vector<uint32_t> histograms;        // per thread and pass, one count per radix digit
  std::shared_ptr<ThreadPool> workers;  // copies of a scratch share the pool
  // For benchmarks: sort the same items with std::sort (one thread, everything else unchanged), to
  // compare the radix sort with like for like.
  bool use_std_sort = false;
};

// pack_radius[p]: radius about the model origin that bounds pack p's box; an instance's sphere is
// radius * max(scale) about its position. view: world to view (camera looks down -z).
// Throws std::invalid_argument naming the first instance whose pack is not in pack_radius, or
// whose scale is not positive on every axis (NaN included): such an instance cannot be drawn, and
// dropping it silently would hide the caller's mistake.
// Sorting is an LSD radix sort on quantised (pack, view depth) keys, parallel over `threads`
// (0: one per hardware thread).
void cullAndSortFrontToBack(std::span<const InstanceData> instances,
                            std::span<const float> pack_radius, const glm::mat4& view,
                            const glm::mat4& view_proj, VisibleSet& out,
                            VisibilityScratch& scratch, unsigned threads = 0);

// The draw order alone: order[i] is the index in `instances` of the i-th visible instance, grouped
// by pack and sorted exactly as cullAndSortFrontToBack arranges them, which is this plus a gather of
// the 64-byte instances. For a renderer that keeps every instance on the GPU and draws through the
// order, it saves that gather: 4 bytes a visible instance written instead of 64 read at random and
// 64 written. order.size() must be >= instances.size(); pack_offsets as above. Returns the count.
uint32_t cullAndSortDrawOrder(std::span<const InstanceData> instances, std::span<const float> pack_radius,
                              const glm::mat4& view, const glm::mat4& view_proj, std::span<uint32_t> order,
                              std::span<uint32_t> pack_offsets, VisibilityScratch& scratch,
                              unsigned threads = 0);
// The same into a DrawOrder (out.instances becomes `instances`; its version is the caller's).
void cullAndSortDrawOrder(std::span<const InstanceData> instances, std::span<const float> pack_radius,
                          const glm::mat4& view, const glm::mat4& view_proj, DrawOrder& out,
                          VisibilityScratch& scratch, unsigned threads = 0);

// Whether the cull runs four instances at a time in SSE (x86-64, unless built with
// -DBOXCAST_SIMD=OFF) or the portable scalar loop alone; both give the same result.
bool visibilityUsesSimd();

}  // namespace boxcast
