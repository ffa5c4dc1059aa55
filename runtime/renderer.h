// Draws a frame into an offscreen target: polygon meshes first, then the impostors, each pass
// bracketed by GPU timestamps. With the nearest-hit pass (crowds) the impostors go three ways: the
// boxes the near plane cuts as instanced boxes, instances a few pixels across to the small-instance
// pass, the rest to the tiled pass; a few instances alone are all boxes. Headless readback of colour and
// view depth serves tests, benchmarks and `render --out`; a window blits the same target.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/material.h"
#include "scene/camera.h"
#include "runtime/environment_map.h"
#include "runtime/gpu_assets.h"
#include "runtime/gpu_frame.h"
#include "runtime/nearest_hit.h"
#include "runtime/pipelines.h"
#include "runtime/shadow_pass.h"
#include "runtime/small_instances.h"
#include "runtime/tiled_instances.h"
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
  // The impostors, grouped by pack index (Renderer::addPack order), in one of two forms: the
  // instances themselves in draw order, or (preferred for large crowds, `ordered`) every instance
  // plus a draw order over them, which spares the CPU a gather of 64-byte records per frame.
  const VisibleSet* impostors = nullptr;
  const DrawOrder* ordered = nullptr;  // used when set (impostors is then ignored)
  glm::vec4 clear_color{0.0f};            // alpha 0: "nothing here" for tests and --out
};

struct PassTimes {
  double shadow_ms = 0.0;  // the shadow map (the `shadows` effect; 0 without it)
  double mesh_ms = 0.0;
  double impostor_ms = 0.0;  // box_ms + tiled_ms + small_ms
  double box_ms = 0.0;       // the nearest-hit seed and the boxes' batches
  double tiled_ms = 0.0;     // the tiled pass
  double small_ms = 0.0;     // the small-instance pass and the nearest-hit resolve
  double total_ms = 0.0;
  double cpu_prepare_ms = 0.0;  // CPU, before the GPU's part: splitting, binning, uploading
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
  // The scene material of pack `index` (what the absorption effect reads).
  void setPackMaterial(uint32_t index, const Material& material);
  // The scene's environment image as a cube map (runtime/environment_map.h): what reflection,
  // refraction and absorption see past the volume from now on, in place of the procedural sky.
  void setEnvironment(const EnvironmentCube& cube);
  uint32_t addMesh(const TriangleMesh& mesh);
  // Mesh `index` (from addMesh) becomes `mesh` from the next frame on: a ground truth posed anew
  // every frame (scene_runner/pack_meshes.h). Waits for the device first (render() has already).
  void replaceMesh(uint32_t index, const TriangleMesh& mesh);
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
  // 16, fewer for under 512 instances, up to 64 past 24k, gl_FragDepth for under 64; else 1).
  void setOcclusionBatches(int batches) { occlusion_batches_ = batches < 0 ? 0 : batches; }
  // Instances up to this radius in pixels go to the small-instance pass (runtime/small_instances.h)
  // where the nearest-hit pass runs; 0 sends none there.
  void setSmallInstanceRadius(float pixels) { small_instance_radius_px_ = std::max(pixels, 0.0f); }
  // Whether the rest of the instances the near plane leaves whole go to the tiled pass
  // (runtime/tiled_instances.h, the default) or are drawn as boxes.
  void setTiledPass(bool on) { tiled_pass_ = on; }
  // How many impostors the last frame drew into the shadow map (the `shadows` effect).
  size_t lastShadowCasters() const { return shadow_->casterCount(); }
  // How many instances the last frame's small-instance pass ray-cast.
  size_t lastSmallInstances() const { return split_.smallCount(); }
  // How many instances the last frame's tiled pass ray-cast, and in how many tile entries.
  size_t lastTiledInstances() const { return split_.tiledCount(); }
  size_t lastTileEntries() const { return tile_bins_.packs.empty() ? 0 : tile_bins_.entries; }
  // Batches the impostor pass runs in (what the setting above resolves to).
  int impostorBatches() const;
  // The variant in use (nearest_hit off where the device lacks 64-bit atomics).
  const ImpostorVariant& variant() const { return variant_; }
  // The impostor variants whose pipelines this renderer has built (Pipelines::builtVariants).
  std::vector<ImpostorVariant> builtImpostorVariants() const { return pipelines_.builtVariants(); }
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
  // Room for the instances and the draw order (with the near-plane boxes' entries).
  void ensureCapacity(size_t instance_count, size_t draw_count);
  void writeFrameDescriptors();
  void copyDepthToOccluder(VkCommandBuffer cmd);
  // The variant this frame draws with: the shadow lookups only where the frame has a map (a frame
  // with nothing to shadow draws the variant without them).
  ImpostorVariant frameVariant() const;
  // What the impostor pass draws this frame, from either form of FrameInput: box i of the draws
  // is instances[order[i]] (order null: instances[i]).
  struct ImpostorList {
    const shader::InstanceData* instances = nullptr;
    size_t instance_count = 0;
    const uint32_t* order = nullptr;
    uint32_t draw_count = 0;
    std::span<const uint32_t> pack_offsets;
    uint32_t indexAt(uint32_t i) const { return order ? order[i] : i; }
  };
  static ImpostorList impostorList(const FrameInput& frame);
  // The `shadows` effect, per frame: the map's view fitted to what the camera sees (`list`, before
  // the small-instance split) and the meshes, its casters culled; the map's part of `uniforms`.
  void planShadows(const ImpostorList& list, const FrameInput& frame, shader::FrameUniforms& uniforms);
  // Uploads the instances (unless unchanged) and the draw order, with the near-plane boxes' extra
  // entries behind it.
  void uploadImpostors(const ImpostorList& list, uint64_t instances_version);
  // Nearest-hit pass, per frame: the boxes the near plane cuts, and the batch count.
  void planNearestHit(const ImpostorList& list, const Camera& camera);
  void recordImpostors(VkCommandBuffer cmd, const ImpostorList& list,
                       const std::function<void(bool)>& begin_pass);

  VulkanContext& ctx_;
  uint32_t width_, height_;
  ImpostorVariant variant_;
  float near_plane_ = 0.01f;
  Pipelines pipelines_;
  GpuImage color_, depth_;
  GpuImage occluder_depth_;  // the depth buffer as it stood before the current batch
  std::unique_ptr<NearestHitPass> nearest_hit_;  // variant_.nearest_hit only
  std::unique_ptr<ShadowPass> shadow_;           // the map with variant_.shadows, else its stand-ins
  GpuBuffer counters_;                           // debug counters written by the impostor shader
  VkSampler nearest_ = VK_NULL_HANDLE;
  GpuImage environment_;  // a cube map: the scene's (setEnvironment), else a 1-texel stand-in
  int occlusion_batches_ = 0;
  InstanceSplit split_;  // this frame's instances: boxes, small-instance pass, tiled pass
  float small_instance_radius_px_ = kSmallInstanceRadiusPixels;
  bool tiled_pass_ = true;
  TileBins tile_bins_;  // this frame's tiled instances, binned
  // The split's and the binning's workers (core/thread_pool.h): its threads start on first use.
  std::unique_ptr<ThreadPool> workers_;
  std::vector<uint32_t> near_instances_;  // boxes the near plane cuts, per pack (instance indices)
  DrawOrderRegions order_regions_;        // this frame's layout of the draw-order buffer
  std::vector<uint32_t> near_offsets_;
  int auto_batches_ = 1;
  bool nearest_this_frame_ = false;
  uint64_t shaded_fragments_ = 0;
  GpuBuffer frame_uniforms_;
  GpuBuffer instances_;
  GpuBuffer draw_order_;  // uint32 per drawn box (BC_BINDING_DRAW_ORDER)
  GpuBuffer box_indices_;  // the box's triangles over its corners (kBoxCornerIndices)
  // The DrawOrder instances last uploaded (pointer, count, version), to skip unchanged uploads.
  const void* uploaded_instances_ = nullptr;
  size_t uploaded_count_ = 0;
  uint64_t uploaded_version_ = 0;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet frame_set_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
  FrameCommands frame_;  // kTimestampCount timestamps
  std::vector<GpuPack> packs_;
  std::vector<GpuMesh> meshes_;
  PassTimes times_;
};

}  // namespace boxcast
