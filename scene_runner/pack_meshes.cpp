#include "scene_runner/pack_meshes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "baker/mesh_sequence.h"
#include "baker/rig_frames.h"
#include "baker/rig_import.h"
#include "core/input_error.h"
#include "scene_runner/scene_instances.h"
#include "scene_runner/scene_runner.h"

namespace boxcast {

std::optional<SceneMeshAnimation> packMeshAnimation(const Pack& pack, bool mesh_given) {
  if (!pack.manifest.animation) return std::nullopt;
  const Animation& a = *pack.manifest.animation;
  SceneMeshAnimation out;
  out.frame_count = a.frame_count;
  out.frames_per_second = int(std::lround(a.clips.at(0).frames_per_second));
  if (a.source == "rig") return std::nullopt;
  if (a.source.rfind("deform ", 0) == 0) {
    out.deform = a.source.substr(7);
    if (a.clips.size() > 1) {
      // "deform swim,dart": clip k's deformation, k-th in the list.
      std::string list = out.deform + ",";
      for (const ClipEntry& c : a.clips) {
        const size_t comma = list.find(',');
        if (comma == 0 || comma == std::string::npos)
          throw InputError(pack.manifest.source_mesh, "animation source '" + a.source + "' names fewer deformations than clips");
        out.deform_clips.emplace_back(list.substr(0, comma), c.frame_count);
        list.erase(0, comma + 1);
      }
      out.deform.clear();
    }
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

PackSource loadPackSource(const Pack& pack) {
  PackSource source;
  source.path = pack.manifest.source_mesh;
  source.animation = pack.manifest.animation;
  if (source.animation && source.animation->source == "rig") {
    auto rig = std::make_shared<Rig>(importRig(source.path, false));
    for (const ClipEntry& clip : source.animation->clips)
      if (rig->findClip(clip.name) < 0)
        throw InputError(source.path, "has no clip '" + clip.name + "', which the pack was baked from (re-bake it)");
    source.frames.push_back(posedMesh(*rig, restPose(*rig), source.path));
    source.rig = std::move(rig);
    return source;
  }
  source.frames = sceneMeshFrames(packSourceMesh(pack, glm::vec3(1.0f)));
  if (source.animation && source.frames.size() != size_t(source.animation->frame_count))
    throw InputError(source.path, "gives " + std::to_string(source.frames.size()) + " frames, the pack " +
                                      std::to_string(source.animation->frame_count));
  return source;
}

size_t instanceFrame(const PackSource& source, const InstancePlayback& playback, double time_s) {
  if (!source.animation || source.rig) return 0;
  return framePick(*source.animation, playback, time_s).frame_a;
}

TriangleMesh instanceMesh(const PackSource& source, const InstancePlayback& playback, double time_s) {
  if (!source.rig) return source.frames[instanceFrame(source, playback, time_s)];
  const Animation& a = *source.animation;
  const PosePick pick = posePick(a, playback, time_s);
  const Rig& rig = *source.rig;
  auto sample = [&](uint32_t clip, double clip_time_s) {
    return sampleClipPose(rig, size_t(rig.findClip(a.clips[clip].name)), clip_time_s, a.clips[clip].loop);
  };
  LocalPose pose = sample(pick.clip_a, pick.time_a);
  if (pick.weight_b > 0.0) pose = blendPoses(pose, sample(pick.clip_b, pick.time_b), float(pick.weight_b));
  return posedMesh(rig, pose, source.path);
}

void appendPackMeshDraws(const DrawOrder& visible, const std::vector<InstancePlayback>& playbacks, double time_s,
                         PackMeshes& meshes, Renderer& renderer, std::vector<MeshDraw>& draws) {
  const size_t packs = std::min(meshes.frames.size(), visible.pack_offsets.empty() ? 0 : visible.pack_offsets.size() - 1);
  size_t slot = 0;
  for (size_t p = 0; p < packs; ++p) {
    const PackSource& source = meshes.sources[p];
    for (uint32_t k = visible.pack_offsets[p]; k < visible.pack_offsets[p + 1]; ++k) {
      const uint32_t index = visible.order[k];
      const shader::InstanceData& instance = visible.instances[index];
      const InstancePlayback playback = playbackOf(instance, playbacks, index);
      uint32_t mesh = meshes.frames[p][instanceFrame(source, playback, time_s)];
      if (source.rig) {
        const TriangleMesh posed = instanceMesh(source, playback, time_s);
        if (slot == meshes.posed_slots.size()) meshes.posed_slots.push_back(renderer.addMesh(posed));
        else renderer.replaceMesh(meshes.posed_slots[slot], posed);
        mesh = meshes.posed_slots[slot++];
      }
      draws.push_back({mesh, instanceModel(instance), meshes.albedo[p]});
    }
  }
}

}  // namespace boxcast
