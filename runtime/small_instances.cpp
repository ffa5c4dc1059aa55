#include "runtime/small_instances.h"

#include <algorithm>
#include <cmath>

#include "core/thread_pool.h"
#include "runtime/visibility.h"
#include "runtime/vk_resources.h"

namespace boxcast {
namespace {

constexpr uint32_t kInstancesPerGroup = 64;  // impostor_small.comp: one invocation per instance
// Batches: one per kInstancesPerBatch small instances, at most kMaxBatches.
constexpr size_t kInstancesPerBatch = 16384, kMaxBatches = 16;
// A pack's slots per splitting worker, at least (ThreadPool::workersFor).
constexpr uint32_t kMinSlotsPerWorker = 16384;

}  // namespace

void splitSmallInstances(const shader::InstanceData* instances, const uint32_t* order,
                         std::span<const uint32_t> pack_offsets, std::span<const float> pack_radius,
                         const Camera& camera, uint32_t height_px, float max_radius_px, bool tiles,
                         InstanceSplit& out, ThreadPool* pool, unsigned threads) {
  out.box_order.clear();
  out.small_order.clear();
  out.tiled_order.clear();
  out.box_offsets.assign(1, 0);
  out.small_offsets.assign(1, 0);
  out.tiled_offsets.assign(1, 0);
  const glm::mat4 view = camera.view();
  const glm::vec3 view_z(view[0][2], view[1][2], view[2][2]);  // view z of world point p: dot(view_z, p) + view[3][2]
  // Pixels per world unit at unit view depth.
  const float pixels_per_unit = float(height_px) / (2.0f * std::tan(glm::radians(camera.fov_y_degrees) * 0.5f));
  // A box within rounding of the near plane may lose front faces to clipping; such boxes stay with
  // the box pass, which handles them (Renderer::planNearestHit).
  const float near_margin = camera.near_plane * 1.01f;
  const size_t packs = std::min(pack_offsets.size() - 1, pack_radius.size());
  for (size_t p = 0; p < packs; ++p) {
    const uint32_t begin = pack_offsets[p], n = pack_offsets[p + 1] - begin;
    const unsigned workers = pool ? ThreadPool::workersFor(threads, n, kMinSlotsPerWorker) : 1;
    if (out.parts.size() < workers - 1) out.parts.resize(workers - 1);
    // Worker 0 appends to the split itself, the others to their parts, appended after in order.
    auto splitSlice = [&](unsigned w) {
      std::vector<uint32_t>& small = w == 0 ? out.small_order : out.parts[w - 1].small;
      std::vector<uint32_t>& tiled = w == 0 ? out.tiled_order : out.parts[w - 1].tiled;
      std::vector<uint32_t>& box = w == 0 ? out.box_order : out.parts[w - 1].box;
      if (w > 0) small.clear(), tiled.clear(), box.clear();
      for (uint32_t i = begin + sliceBegin(n, workers, w), end = begin + sliceBegin(n, workers, w + 1); i < end; ++i) {
        const uint32_t index = order ? order[i] : i;
        const shader::InstanceData& inst = instances[index];
        const float r = instanceBoundingRadius(inst, pack_radius[p]);
        const float depth = -(glm::dot(view_z, glm::vec3(inst.position_phase)) + view[3][2]);
        const bool whole = depth - r > near_margin;
        if (whole && r * pixels_per_unit <= max_radius_px * depth)
          small.push_back(index);
        else
          (whole && tiles ? tiled : box).push_back(index);
      }
    };
    if (workers > 1)
      pool->forEachWorker(workers, splitSlice);
    else
      splitSlice(0);
    for (unsigned w = 1; w < workers; ++w) {
      const InstanceSplit::Part& part = out.parts[w - 1];
      out.small_order.insert(out.small_order.end(), part.small.begin(), part.small.end());
      out.tiled_order.insert(out.tiled_order.end(), part.tiled.begin(), part.tiled.end());
      out.box_order.insert(out.box_order.end(), part.box.begin(), part.box.end());
    }
    out.box_offsets.push_back(uint32_t(out.box_order.size()));
    out.small_offsets.push_back(uint32_t(out.small_order.size()));
    out.tiled_offsets.push_back(uint32_t(out.tiled_order.size()));
  }
}

void dispatchImpostorPass(VkCommandBuffer cmd, Pipelines& pipelines, VkPipeline pipeline, const GpuPack& pack,
                          glm::uvec4 span, uint32_t groups) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines.layout(), 1, 1, &pack.descriptors, 0, nullptr);
  struct {
    shader::PackConstants pack;
    glm::uvec4 span;
  } push{pack.constants, span};
  static_assert(sizeof(push) == kPackPushBytes);
  vkCmdPushConstants(cmd, pipelines.layout(), kPushStages, 0, sizeof(push), &push);
  vkCmdDispatch(cmd, std::min(groups, kComputeGroupsPerRow), (groups + kComputeGroupsPerRow - 1) / kComputeGroupsPerRow, 1);
}

void recordSmallInstances(VkCommandBuffer cmd, Pipelines& pipelines, const ImpostorVariant& variant,
                          VkDescriptorSet frame_set, std::span<const GpuPack> packs, const InstanceSplit& split,
                          uint32_t draw_slot_base) {
  if (split.smallCount() == 0) return;
  // The box pass's and the tiled pass's hits (storage writes) are read and raised by this pass.
  constexpr VkAccessFlags2 kStorage = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines.layout(), 0, 1, &frame_set, 0, nullptr);
  const size_t pack_count = std::min(split.small_offsets.size() - 1, packs.size());
  // In front-to-back batches with a barrier between them, as the box pass: a batch's hits are all
  // in the buffer before the next batch's pixels test against it (within one dispatch the workers
  // take instances side by side, and a far one need not wait for the near one that hides it).
  const uint32_t batches = uint32_t(std::clamp<size_t>(split.smallCount() / kInstancesPerBatch, 1, kMaxBatches));
  for (uint32_t b = 0; b < batches; ++b) {
    if (b > 0)
      memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
    for (size_t p = 0; p < pack_count; ++p) {
      const uint64_t begin = split.small_offsets[p], end = split.small_offsets[p + 1];
      const uint32_t first = uint32_t(begin + (end - begin) * b / batches);
      const uint32_t count = uint32_t(begin + (end - begin) * (b + 1) / batches) - first;
      if (count == 0) continue;
      ImpostorVariant v = packVariant(variant, packs[p]);
      v.nearest_hit = true;
      dispatchImpostorPass(cmd, pipelines, pipelines.impostorSmall(v), packs[p], glm::uvec4(draw_slot_base + first, count, 0, 0),
                           (count + kInstancesPerGroup - 1) / kInstancesPerGroup);
    }
  }
  // The resolve reads what this pass wrote.
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

}  // namespace boxcast
