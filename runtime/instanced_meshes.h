// The polygon peer of the impostor pass, for `boxcast bench instances`: the same instances
// (shader::InstanceData: position, rotation, non-uniform scale, pack index = mesh index) drawn as
// instanced triangle meshes, the way a user would otherwise draw a crowd: indexed, back faces
// culled, early depth test, front-to-back order, one instanced draw per mesh and level of detail.
// The LODs are given (the runtime does not simplify meshes; tools/ does, with meshoptimizer), and
// each instance gets the coarsest one whose geometric error projects to at most a given number of
// pixels (meshoptimizer's LOD rule). It renders into its own colour and depth target, with GPU
// timestamps around the pass, and shades as mesh.frag does.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/triangle_mesh.h"
#include "scene/camera.h"
#include "runtime/gpu_frame.h"
#include "runtime/renderer.h"
#include "runtime/visibility.h"
#include "runtime/vk_context.h"
#include "runtime/vk_descriptors.h"
#include "runtime/vk_resources.h"

namespace boxcast {

// One level of detail of a mesh.
struct MeshLod {
  TriangleMesh mesh;         // positions, triangles, corner_normals (model units)
  float error_model = 0.0f;  // how far (model units) this LOD may stray from the full mesh
};

struct InstancedMeshTimes {
  double total_ms = 0.0;  // the pass: clear, every draw, store (GPU timestamps)
};

class InstancedMeshes {
 public:
  // count_fragments: a debug variant whose fragment shader counts its invocations (early depth
  // test forced, so it counts what the plain variant shades).
  InstancedMeshes(VulkanContext& ctx, uint32_t width, uint32_t height, bool count_fragments = false);
  ~InstancedMeshes();
  InstancedMeshes(const InstancedMeshes&) = delete;
  InstancedMeshes& operator=(const InstancedMeshes&) = delete;

  // lods[0] is the full mesh, later ones coarser with growing error_model. Returns the mesh's
  // index, which is the pack index (scale_pack.w) of the instances that use it.
  uint32_t addMesh(std::span<const MeshLod> lods, glm::vec3 albedo);
  // LODs are chosen as if the target were `height` pixels tall (0: its own height), so that a tiny
  // target standing in for a full one (a vertex-cost measurement) draws the same LODs.
  void setLodReferenceHeight(uint32_t height) { lod_reference_height_ = height; }
  size_t lodCount(uint32_t mesh) const { return meshes_.at(mesh).lods.size(); }
  uint32_t triangleCount(uint32_t mesh, size_t lod) const { return meshes_.at(mesh).lods.at(lod).index_count / 3; }
  // Bytes of the mesh's vertex and index buffers, every LOD (what it holds on the GPU).
  uint64_t gpuBytes(uint32_t mesh) const;

  // Draws `visible` (grouped by mesh as VisibleSet groups by pack; near to far inside a group) and
  // waits. lod_pixel_error < 0: every instance at full detail; else each gets the coarsest LOD
  // whose error_model, scaled by the instance and projected at its distance, is at most that many
  // pixels.
  void render(const Camera& camera, const Light& light, const VisibleSet& visible,
              float lod_pixel_error = -1.0f, glm::vec4 clear_color = glm::vec4(0.0f));

  // What render() with these arguments would draw, without drawing: triangles, and instances per
  // LOD (summed over meshes) in `lod_instances` if given.
  uint64_t plannedTriangles(const Camera& camera, const VisibleSet& visible, float lod_pixel_error,
                            std::vector<uint64_t>* lod_instances = nullptr);

  const InstancedMeshTimes& lastTimes() const { return times_; }
  uint64_t lastTriangles() const { return triangles_; }  // triangles submitted by the last frame
  // Instances drawn at each LOD by the last frame (summed over meshes; index = LOD).
  const std::vector<uint64_t>& lastLodInstances() const { return lod_instances_; }
  uint64_t lastShadedFragments() const { return shaded_fragments_; }  // count_fragments only
  std::vector<float> readViewDepth();  // view depth per pixel (world units), +inf = background
  ColorImage readColor();
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }

 private:
  struct GpuLod {
    GpuBuffer vertices, indices;
    uint32_t index_count = 0;
    float error_model = 0.0f;
  };
  struct GpuInstancedMesh {
    std::vector<GpuLod> lods;
    glm::vec3 albedo;
    float radius = 0.0f;  // about the model origin
  };

  // Fills lod_of_ (per visible instance) and group_counts_ (per mesh and LOD, max_lods_ apart).
  void selectLods(const Camera& camera, const VisibleSet& visible, float lod_pixel_error);
  void ensureInstanceCapacity(size_t count);
  void writeDescriptors();

  VulkanContext& ctx_;
  uint32_t width_, height_;
  bool count_fragments_;
  float near_plane_ = 0.01f;
  GpuImage color_, depth_;
  GpuBuffer frame_uniforms_, instances_, counters_;
  PassBindings bindings_;  // frame uniforms, instances, counters; MeshConstants pushed
  VkShaderModule vert_ = VK_NULL_HANDLE, frag_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  FrameCommands frame_;  // two timestamps: before and after the pass
  std::vector<GpuInstancedMesh> meshes_;
  std::vector<uint32_t> lod_of_;        // per visible instance, scratch
  std::vector<uint32_t> group_counts_;  // instances per (mesh, LOD), scratch
  size_t mesh_count_ = 0, max_lods_ = 1;  // of the last selectLods
  uint32_t lod_reference_height_ = 0;
  InstancedMeshTimes times_;
  uint64_t triangles_ = 0, shaded_fragments_ = 0;
  std::vector<uint64_t> lod_instances_;
};

}  // namespace boxcast
