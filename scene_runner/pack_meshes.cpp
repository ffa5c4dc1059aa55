#include "scene_runner/pack_meshes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "baker/mesh_sequence.h"
#include "core/input_error.h"
#include "scene_runner/scene_runner.h"

namespace boxcast {

std::optional<SceneMeshAnimation> packMeshAnimation(const Pack& pack, bool mesh_given) {
  if (!pack.manifest.animation) return std::nullopt;
  const Animation& a = *pack.manifest.animation;
  SceneMeshAnimation out;
  out.frame_count = a.frame_count;
  out.frames_per_second = int(a.frames_per_second);
  if (a.source.rfind("deform ", 0) == 0) {
    out.deform = a.source.substr(7);
  } else if (a.source.rfind("sequence ", 0) == 0) {
    if (mesh_given) return std::nullopt;
    for (const auto& path : sequenceFrames(a.source.substr(9), a.frame_count)) out.frames.push_back(path.string());
    if (int(out.frames.size()) != a.frame_count)
      throw InputError(a.source.substr(9), "the sequence has " + std::to_string(out.frames.size()) +
                                               " frames, the pack " + std::to_string(a.frame_count));
  } else {
    throw InputError(pack.manifest.source_mesh, "unknown animation source '" + a.source + "'");
  }
  return out;
}

SceneMesh packSourceMesh(const Pack& pack, glm::vec3 albedo) {
  SceneMesh mesh{pack.manifest.source_mesh, glm::mat4(1.0f), albedo};
  mesh.source_colours = true;
  mesh.animation = packMeshAnimation(pack, false);
  return mesh;
}

float packBoundingRadius(const Pack& pack) {
  const Box& box = pack.manifest.box;
  float radius = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                      (corner & 4) ? box.max.z : box.min.z);
    radius = std::max(radius, glm::length(p));
  }
  return radius;
}

glm::mat4 instanceModel(const shader::InstanceData& instance) {
  const glm::vec4 q = instance.rotation;
  const glm::mat4 rotation = glm::mat4_cast(glm::quat(q.w, q.x, q.y, q.z));
  return glm::translate(glm::mat4(1.0f), glm::vec3(instance.position_phase)) * rotation *
         glm::scale(glm::mat4(1.0f), glm::vec3(instance.scale_pack));
}

size_t instanceFrameAt(const shader::InstanceData& instance, double time_s, size_t frame_count,
                       int frames_per_second) {
  if (frame_count <= 1) return 0;
  return size_t(animationFrameAt(time_s, instance.position_phase.w, int(frame_count), frames_per_second));
}

void appendPackMeshDraws(const DrawOrder& visible, const PackMeshes& meshes, double time_s,
                         std::vector<MeshDraw>& draws) {
  const size_t packs = std::min(meshes.frames.size(), visible.pack_offsets.empty() ? 0 : visible.pack_offsets.size() - 1);
  for (size_t p = 0; p < packs; ++p) {
    const std::vector<uint32_t>& frames = meshes.frames[p];
    for (uint32_t k = visible.pack_offsets[p]; k < visible.pack_offsets[p + 1]; ++k) {
      const shader::InstanceData& instance = visible.instances[visible.order[k]];
      const size_t frame = instanceFrameAt(instance, time_s, frames.size(), meshes.frames_per_second[p]);
      draws.push_back({frames[frame], instanceModel(instance), meshes.albedo[p]});
    }
  }
}

}  // namespace boxcast
