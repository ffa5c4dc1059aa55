// Draws a frame into an offscreen target: polygon meshes first, then one instanced box draw per
// pack (the impostor pass), each pass bracketed by GPU timestamps. Headless readback of colour and
// view depth serves tests, benchmarks and `render --out`; a window blits the same target.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "runtime/camera.h"
#include "runtime/gpu_assets.h"
#include "runtime/nearest_hit.h"
#include "runtime/pipelines.h"
#include "runtime/visibility.h"
#include "runtime/vk_context.h"

namespace boxcast {

struct MeshDraw {
  uint32_t mesh = 0;  // index from Renderer::addMesh
  glm::mat4 model{1.0f};
  glm::vec3 albedo{0.8f};
};

struct FrameInput {
  Camera camera;
  Light light;
  std::vector<MeshDraw> meshes;
  const VisibleSet* impostors = nullptr;  // grouped by pack index (Renderer::addPack order)
  glm::vec4 clear_color{0.0f};            // alpha 0: "nothing here" for tests and --out
  double time_s = 0.0;                    // global scene time (animation)
};

struct PassTimes {
  double mesh_ms = 0.0;
  double impostor_ms = 0.0;
  double total_ms = 0.0;
};

struct ColorImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row 0 at the top
};

class Renderer {
 public:
  Renderer(VulkanContext& ctx, uint32_t width, uint32_t height, ImpostorVariant variant = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // `tint` multiplies the baked albedo; `name` is what errors about the pack call it.
  uint32_t addPack(const Pack& pack, glm::vec3 tint = glm::vec3(1.0f),
                   Representation representation = Representation::automatic,
                   const std::string& name = "pack");
  uint32_t addMesh(const TriangleMesh& mesh);
  const GpuPack& pack(uint32_t index) const { return packs_[index]; }
  std::vector<float> packRadii() const;

  // Renders and waits. `after` (optional) records more work on the finished colour target, which
  // it finds in TRANSFER_SRC_OPTIMAL (a window blits it to the swapchain image here).
  void render(const FrameInput& frame,
              const std::function<void(VkCommandBuffer, const GpuImage&)>& after = {},
              std::span<const VkSemaphore> wait = {}, std::span<const VkSemaphore> signal = {});

  ColorImage readColor();
  std::vector<float> readViewDepth();  // view depth per pixel (world units), +inf = background
  const PassTimes& lastPassTimes() const { return times_; }
  // Fragments that ran the march in the last frame (variant.count_fragments only, else 0).
  uint64_t lastShadedFragments() const { return shaded_fragments_; }
  // Front-to-back batches of the impostor pass; between two, the depth so far is updated for the
  // next batch's occlusion test (nearest-hit: its early depth test; gl_FragDepth with
  // occlusion_test: its occluder copy). 1 = one draw per pack; 0 = the default (nearest-hit:
  // 16, fewer for under 512 instances, gl_FragDepth for under 64; else 1).
  void setOcclusionBatches(int batches) { occlusion_batches_ = batches < 0 ? 0 : batches; }
  // Batches the impostor pass runs in (what the setting above resolves to).
  int impostorBatches() const;
  // The variant in use (nearest_hit off where the device lacks 64-bit atomics).
  const ImpostorVariant& variant() const { return variant_; }
  // Whether the last frame's impostors went through the nearest-hit buffer (with an automatic
  // batch count, frames of under 64 instances use gl_FragDepth).
  bool nearestHitLastFrame() const { return nearest_this_frame_; }
  // New target size (a resized window): the colour, depth and occluder images are made anew.
  void resize(uint32_t width, uint32_t height);
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  VulkanContext& context() { return ctx_; }

 private:
  void createTargets();
  void destroyTargets();
  void ensureInstanceCapacity(size_t count);
  void writeFrameDescriptors();
  void copyDepthToOccluder(VkCommandBuffer cmd);
  // Nearest-hit pass, per frame: the boxes the near plane cuts, and the batch count.
  void planNearestHit(const VisibleSet& visible, const Camera& camera);
  void recordImpostors(VkCommandBuffer cmd, const VisibleSet& visible,
                       const std::function<void(bool)>& begin_pass);
  void readback(const GpuImage& image, void* out, size_t bytes);

  VulkanContext& ctx_;
  uint32_t width_, height_;
  ImpostorVariant variant_;
  float near_plane_ = 0.01f;
  Pipelines pipelines_;
  GpuImage color_, depth_;
  GpuImage occluder_depth_;  // the depth buffer as it stood before the current batch
  std::unique_ptr<NearestHitPass> nearest_hit_;  // variant_.nearest_hit only
  GpuBuffer counters_;                           // debug counters written by the impostor shader
  VkSampler nearest_ = VK_NULL_HANDLE;
  int occlusion_batches_ = 0;
  std::vector<shader::InstanceData> near_instances_;  // boxes the near plane cuts, per pack
  std::vector<uint32_t> near_offsets_;
  int auto_batches_ = 1;
  bool nearest_this_frame_ = false;
  uint64_t shaded_fragments_ = 0;
  GpuBuffer frame_uniforms_;
  GpuBuffer instances_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet frame_set_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
  VkQueryPool timestamps_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<GpuPack> packs_;
  std::vector<GpuMesh> meshes_;
  PassTimes times_;
};

}  // namespace boxcast
