// A scene's packs drawn as the meshes they were baked from: the ground truth of a whole scene
// (`render SCENE --mode mesh`, SceneRunOptions::packs_as_meshes). Every instance becomes one mesh
// draw with its own transform, showing the animation frame its phase picks at the frame's time, as
// the impostor shader picks its tile, so an image of the scene can be compared with its impostors
// pixel for pixel.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "core/clip_playback.h"
#include "core/pack.h"
#include "core/rig.h"
#include "runtime/renderer.h"
#include "scene/scene.h"
#include "runtime/visibility.h"

namespace boxcast {

// How the mesh of an animated pack moves: every frame the bake drew, to be shown at the time the
// impostor shows its tile (the deformation of the rest mesh, or the sequence's files). A mesh
// given in place of the pack's source (`mesh_given`) stands still for a sequence, and is the rest
// mesh deformed for a deformation. nullopt for a still pack, and for a rig's clips, which are
// posed per instance instead (PackSource).
std::optional<SceneMeshAnimation> packMeshAnimation(const Pack& pack, bool mesh_given);

// A pack's source as the ground truth draws it: its frames (one for a still pack, every atlas
// frame of a deformation or sequence), or for a rig's clips the rig itself, posed exactly for each
// instance at its clip time and fade (its rest pose in frames[0]).
struct PackSource {
  std::vector<TriangleMesh> frames;
  std::shared_ptr<const Rig> rig;
  std::optional<Animation> animation;
  std::filesystem::path path;
};
PackSource loadPackSource(const Pack& pack);

// The mesh an instance shows with `playback` at `time_s`: a rig pack's posed exactly (posePick:
// each clip sampled at its time, the fade's two poses blended before skinning); else the frame
// framePick's frame a names (what the impostor shows where it shows one frame).
TriangleMesh instanceMesh(const PackSource& source, const InstancePlayback& playback, double time_s);
// The frame index of that mesh for a pack drawn through its frames (0 for a still pack).
size_t instanceFrame(const PackSource& source, const InstancePlayback& playback, double time_s);

// The pack's source mesh (a file, or a procedural name) as a scene mesh in its own colours times
// `albedo`, animated like the pack.
SceneMesh packSourceMesh(const Pack& pack, glm::vec3 albedo);

// The radius about the model origin that bounds the pack's box (what culling needs of it; the
// renderer's GpuPack::bounding_radius is the same number).
float packBoundingRadius(const Pack& pack);

// Model to world for an instance: translate, rotate by its quaternion, scale (as the box pass).
glm::mat4 instanceModel(const shader::InstanceData& instance);

// The packs' meshes on the renderer: frames[p] holds pack p's mesh per animation frame (one for a
// still pack), each drawn with albedo[p]; a rig pack's instances are posed each frame into mesh
// slots of their own (posed_slots, grown as needed).
struct PackMeshes {
  std::vector<PackSource> sources;  // their frames emptied once on the renderer (frames below)
  std::vector<std::vector<uint32_t>> frames;
  std::vector<glm::vec3> albedo;
  std::vector<uint32_t> posed_slots;
};

// Appends one draw per instance of `visible`, near to far within each pack, at the poses
// `playbacks` (per instance of visible.instances) give at time_s; a rig pack's instance is posed
// and uploaded through `renderer` into a slot.
void appendPackMeshDraws(const DrawOrder& visible, const std::vector<InstancePlayback>& playbacks, double time_s,
                         PackMeshes& meshes, Renderer& renderer, std::vector<MeshDraw>& draws);

}  // namespace boxcast
