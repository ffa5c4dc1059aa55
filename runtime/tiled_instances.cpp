#include "runtime/tiled_instances.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <utility>

#include "animation.h"
#include "core/thread_pool.h"
#include "runtime/small_instances.h"
#include "runtime/vk_resources.h"
#include "transform.h"

namespace boxcast {
namespace {

// The range of x / z over a circle of radius r centred at (x, z), z > r: the slopes of its two
// tangents through the eye (a sphere's exact extent on screen along one axis).
glm::vec2 tangentSlopes(float x, float z, float r) {
  const float root = std::sqrt(std::max(x * x + z * z - r * r, 0.0f));
  const float den = z * z - r * r;
  return {(x * z - r * root) / den, (x * z + r * root) / den};
}

// Words per tile entry (impostor_tiles.comp): the instance's ray record, the nearest a hit on it
// can be, and the pixel rectangle it may cover (x0 | x1 << 16, y0 | y1 << 16).
constexpr uint32_t kEntryWords = 4;
// Words per ray record, four vec4 (writeRayRecord): the eye in box coordinates and the instance,
// then the three rows of the view-to-box map. Records start on a vec4, for the shader's vector loads.
constexpr uint32_t kRayRecordWords = 16;

// The instance's ray record (kRayRecordWords, impostor_tiles.comp): the eye in box coordinates and
// the linear map from a view-space direction to box coordinates, whose rows are the box's edges
// (view space, `axes`, orthogonal: a rotation of a scaled box) over their squared lengths. So a
// pixel's ray is in the box's frame after nine products, where the instance's quaternion and scale
// took two rotations and four divisions per pixel and entry.
void writeRayRecord(const glm::vec3& origin, const glm::vec3 (&axes)[3], uint32_t instance, uint32_t* record) {
  float values[kRayRecordWords] = {};
  for (int a = 0; a < 3; ++a) {
    const glm::vec3 row = axes[a] / glm::dot(axes[a], axes[a]);
    values[a] = -glm::dot(row, origin);
    for (int c = 0; c < 3; ++c) values[4 * (a + 1) + c] = row[c];
  }
  std::memcpy(record, values, sizeof(values));
  record[3] = instance;
}

// An animated planar pack's box holds every frame; the instance's pose holds only the part of it
// that InstanceData::pose.w gives (animationPoseBounds, which the shader's search keeps to as
// well). The box (corner and edges, view space) cut to that part; false where it is empty.
bool poseBoundsBox(const shader::InstanceData& inst, const GpuPack& pack, glm::vec3& corner, glm::vec3 (&edges)[3]) {
  if (!pack.animated || pack.cube || inst.pose.w == 0u) return true;
  glm::vec3 lo, hi;
  shader::animationPoseBounds(inst.pose, lo, hi);
  if (glm::any(glm::greaterThan(lo, hi))) return false;
  lo = glm::clamp(lo, 0.0f, 1.0f);
  hi = glm::clamp(hi, 0.0f, 1.0f);
  for (int k = 0; k < 3; ++k) {
    corner += lo[k] * edges[k];
    edges[k] *= hi[k] - lo[k];
  }
  return true;
}

// The pixels of an instance: its box's eight corners projected (every one in front of the eye, as
// splitSmallInstances keeps only spheres wholly in front of the near plane), within its volume
// sphere's projection.
TileFootprint tileFootprint(const shader::InstanceData& inst, const GpuPack& pack, const glm::mat4& view,
                            const glm::vec2& focal, const glm::vec2& size, float near_plane, uint32_t instance,
                            uint32_t* ray_record) {
  const glm::vec3 scale(inst.scale_pack), box_min(pack.constants.box_min), box_size(pack.constants.box_size);
  const glm::mat3 view_rotation(view);
  const glm::vec3 origin =
      glm::vec3(view * glm::vec4(glm::vec3(inst.position_phase) + shader::rotateByQuat(inst.rotation, scale * box_min), 1.0f));
  glm::vec3 axes[3];
  for (int a = 0; a < 3; ++a) {
    glm::vec3 e(0.0f);
    e[a] = scale[a] * box_size[a];
    axes[a] = view_rotation * shader::rotateByQuat(inst.rotation, e);
  }
  writeRayRecord(origin, axes, instance, ray_record);
  TileFootprint f{glm::ivec2(1), glm::ivec2(0), 0.0f};
  // The box, or the part of it the pose holds.
  glm::vec3 corner = origin, edges[3] = {axes[0], axes[1], axes[2]};
  if (!poseBoundsBox(inst, pack, corner, edges)) return f;  // shows nothing: last < first
  glm::vec2 lo(INFINITY), hi(-INFINITY);
  float nearest_depth = INFINITY;  // view depth is linear, so a box's nearest point is a corner
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 v = corner + float(c & 1) * edges[0] + float((c >> 1) & 1) * edges[1] + float((c >> 2) & 1) * edges[2];
    const glm::vec2 pixel = (focal * glm::vec2(v) / -v.z * 0.5f + 0.5f) * size;
    lo = glm::min(lo, pixel);
    hi = glm::max(hi, pixel);
    nearest_depth = std::min(nearest_depth, -v.z);
  }
  // The volume's sphere (core/volume_sphere.h) bounds what can be hit tighter than the box, often:
  // the pixels are those of both, the nearest point the farther of the two bounds'.
  const float max_scale = std::max({std::abs(scale.x), std::abs(scale.y), std::abs(scale.z)});
  const float radius = pack.volume.radius * max_scale;
  const glm::vec3 centre = origin + view_rotation * shader::rotateByQuat(inst.rotation, scale * (pack.volume.centre - box_min));
  const float sphere_depth = -centre.z;
  if (sphere_depth - radius > 0.0f) {
    nearest_depth = std::max(nearest_depth, sphere_depth - radius);
    for (int axis = 0; axis < 2; ++axis) {
      const glm::vec2 slopes = tangentSlopes(centre[axis], sphere_depth, radius);
      const float a = (focal[axis] * slopes.x * 0.5f + 0.5f) * size[axis];
      const float b = (focal[axis] * slopes.y * 0.5f + 0.5f) * size[axis];
      lo[axis] = std::max(lo[axis], std::min(a, b));
      hi[axis] = std::min(hi[axis], std::max(a, b));
    }
  }
  // Pixels whose centre the rectangle may hold, with a quarter pixel for the rounding of the two
  // roads to the same ray (here and the shader's); the slab test decides.
  f.first = glm::max(glm::ivec2(glm::ceil(glm::max(lo - 0.75f, -1.0f))), glm::ivec2(0));
  f.last = glm::min(glm::ivec2(glm::floor(glm::min(hi - 0.25f, size))), glm::ivec2(size) - 1);
  f.nearest = near_plane / nearest_depth;
  return f;
}

// Sorts `keys` ascending with `values` alongside: an LSD radix sort, 11 bits a pass.
void radixSortPairs(std::vector<uint32_t>& keys, std::vector<uint32_t>& values, std::vector<uint32_t>& key_scratch,
                    std::vector<uint32_t>& value_scratch) {
  constexpr int kBits = 11;
  constexpr uint32_t kBuckets = 1u << kBits;
  key_scratch.resize(keys.size());
  value_scratch.resize(values.size());
  uint32_t count[kBuckets];
  for (int shift = 0; shift < 32; shift += kBits) {
    std::fill(std::begin(count), std::end(count), 0u);
    for (uint32_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (size_t i = 0; i < keys.size(); ++i) {
      const uint32_t at = count[(keys[i] >> shift) & (kBuckets - 1)]++;
      key_scratch[at] = keys[i];
      value_scratch[at] = values[i];
    }
    keys.swap(key_scratch);
    values.swap(value_scratch);
  }
}

// Instances per binning worker, at least (ThreadPool::workersFor).
constexpr uint32_t kMinInstancesPerWorker = 8192;

}  // namespace

void binTiledInstances(const shader::InstanceData* instances, std::span<const uint32_t> order,
                       std::span<const uint32_t> offsets, std::span<const GpuPack> packs, const Camera& camera,
                       uint32_t width_px, uint32_t height_px, TileBins& out, ThreadPool* pool, unsigned threads) {
  out.packs.clear();
  out.entries = 0;
  out.word_count = 0;
  const glm::mat4 view = camera.view();
  const glm::mat4 proj = camera.projection(float(width_px) / float(height_px));
  const glm::vec2 focal{proj[0][0], proj[1][1]}, size{float(width_px), float(height_px)};
  const uint32_t tiles_x = (width_px + kTilePixels - 1) / kTilePixels;
  const uint32_t tiles_y = (height_px + kTilePixels - 1) / kTilePixels;
  std::vector<uint32_t>& cursor = out.cursor;
  cursor.resize(size_t(tiles_x) * tiles_y);
  std::vector<TileFootprint>& footprints = out.footprints;
  const size_t pack_count = std::min(offsets.size() - 1, packs.size());
  for (size_t p = 0; p < pack_count; ++p) {
    const uint32_t begin = offsets[p], end = offsets[p + 1];
    if (begin == end) continue;
    footprints.resize(end - begin);
    out.keys.resize(end - begin);
    out.slots.resize(end - begin);
    // The pack's ray records first, one per instance, then its tiles' records and entries.
    const uint32_t first_ray_record = uint32_t((out.word_count + 3) & ~size_t(3));
    const size_t records_end = first_ray_record + size_t(kRayRecordWords) * (end - begin);
    if (out.words.size() < records_end) out.words.resize(records_end);
    // Each worker takes a slice of the instances and counts its tiles' entries apart; the counts
    // are summed after, so the bins are the same whatever the worker count.
    const unsigned workers = pool ? ThreadPool::workersFor(threads, end - begin, kMinInstancesPerWorker) : 1;
    out.worker_counts.resize(workers - 1);
    for (std::vector<uint32_t>& counts : out.worker_counts) counts.assign(cursor.size(), 0u);
    std::fill(cursor.begin(), cursor.end(), 0u);
    auto footprintSlice = [&](unsigned w) {
      const uint32_t first = begin + sliceBegin(end - begin, workers, w);
      const uint32_t last = begin + sliceBegin(end - begin, workers, w + 1);
      uint32_t* counts = w == 0 ? cursor.data() : out.worker_counts[w - 1].data();
      for (uint32_t i = first; i < last; ++i) {
        // The draw order is by depth, so the instances are read at random: fetch ahead.
        if (i + 16 < last) __builtin_prefetch(&instances[order[i + 16]]);
        TileFootprint& f = footprints[i - begin];
        uint32_t* ray_record = out.words.data() + first_ray_record + size_t(kRayRecordWords) * (i - begin);
        f = tileFootprint(instances[order[i]], packs[p], view, focal, size, camera.near_plane, order[i], ray_record);
        // Near to far by the box's nearest corner: reversed-Z depths are >= 0, so their bits order
        // as they do, and the complement sorts the nearest first.
        uint32_t bits;
        std::memcpy(&bits, &f.nearest, sizeof(bits));
        out.keys[i - begin] = ~bits;
        out.slots[i - begin] = i;
        for (int y = f.first.y / int(kTilePixels); y <= f.last.y / int(kTilePixels) && f.first.x <= f.last.x; ++y)
          for (int x = f.first.x / int(kTilePixels); x <= f.last.x / int(kTilePixels); ++x) ++counts[y * tiles_x + x];
      }
    };
    if (workers > 1)
      pool->forEachWorker(workers, footprintSlice);
    else
      footprintSlice(0);
    for (const std::vector<uint32_t>& counts : out.worker_counts)
      for (size_t t = 0; t < cursor.size(); ++t) cursor[t] += counts[t];
    // Sorted so, each tile's list is too, and nothing after an entry can be nearer than it: the
    // shader's way out of its walk.
    radixSortPairs(out.keys, out.slots, out.key_scratch, out.slot_scratch);
    // Each tile's record, then its entries' words, in one array: the counts become cursors. The
    // array only grows, so a frame like the last writes it without clearing it first.
    const uint32_t first_record = uint32_t(records_end);
    uint32_t tiles = 0;
    size_t entries = 0;
    for (uint32_t count : cursor) {
      tiles += count > 0;
      entries += count;
    }
    uint32_t word = first_record + 3 * tiles;
    const size_t end_word = word + kEntryWords * entries;
    if (out.words.size() < end_word) out.words.resize(end_word);
    uint32_t* words = out.words.data();
    uint32_t record = first_record;
    for (uint32_t t = 0; t < cursor.size(); ++t) {
      if (cursor[t] == 0) continue;
      const uint32_t n = kEntryWords * cursor[t];
      words[record] = (t % tiles_x) | (t / tiles_x) << 16;
      words[record + 1] = word;
      words[record + 2] = word + n;
      record += 3;
      cursor[t] = word;
      word += n;
    }
    for (uint32_t slot : out.slots) {
      const TileFootprint& f = footprints[slot - begin];
      const uint32_t rect_x = uint32_t(f.first.x) | uint32_t(f.last.x) << 16;
      const uint32_t rect_y = uint32_t(f.first.y) | uint32_t(f.last.y) << 16;
      uint32_t nearest;
      std::memcpy(&nearest, &f.nearest, sizeof(nearest));
      for (int y = f.first.y / int(kTilePixels); y <= f.last.y / int(kTilePixels) && f.first.x <= f.last.x; ++y)
        for (int x = f.first.x / int(kTilePixels); x <= f.last.x / int(kTilePixels); ++x) {
          uint32_t* entry = words + cursor[y * tiles_x + x];
          entry[0] = first_ray_record + kRayRecordWords * (slot - begin);
          entry[1] = nearest;
          entry[2] = rect_x;
          entry[3] = rect_y;
          cursor[y * tiles_x + x] += kEntryWords;
        }
    }
    out.word_count = end_word;
    out.entries += entries;
    out.packs.push_back(uint32_t(p));
    out.packs.push_back(first_record);
    out.packs.push_back(tiles);
  }
}

void recordTiledInstances(VkCommandBuffer cmd, Pipelines& pipelines, const ImpostorVariant& variant,
                          VkDescriptorSet frame_set, std::span<const GpuPack> packs, const TileBins& bins,
                          uint32_t word_base) {
  if (bins.packs.empty()) return;
  // The box pass's hits (fragment storage writes) are read and raised by this pass.
  constexpr VkAccessFlags2 kStorage = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines.layout(), 0, 1, &frame_set, 0, nullptr);
  bool first_dispatch = true;
  for (size_t g = 0; g + 2 < bins.packs.size(); g += 3) {
    const uint32_t p = bins.packs[g];
    const uint32_t tiles = bins.packs[g + 2];
    if (tiles == 0) continue;
    // Each pixel is one invocation's within a dispatch; the next pack's reads what this one wrote.
    if (!first_dispatch)
      memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kStorage);
    first_dispatch = false;
    ImpostorVariant v = packVariant(variant, packs[p]);
    v.nearest_hit = true;
    dispatchImpostorPass(cmd, pipelines, pipelines.impostorTiles(v), packs[p], glm::uvec4(bins.packs[g + 1], tiles, word_base, 0),
                         tiles);
  }
  // The small-instance pass and the resolve read what this pass wrote.
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

}  // namespace boxcast
