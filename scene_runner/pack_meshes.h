// A scene's packs drawn as the meshes they were baked from: the ground truth of a whole scene
// (`render SCENE --mode mesh`, SceneRunOptions::packs_as_meshes). Every instance becomes one mesh
// draw with its own transform, showing the animation frame its phase picks at the frame's time, as
// the impostor shader picks its tile, so an image of the scene can be compared with its impostors
// pixel for pixel.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "core/pack.h"
#include "runtime/renderer.h"
#include "runtime/scene.h"
#include "runtime/visibility.h"

namespace boxcast {

// How the mesh of an animated pack moves: every frame the bake drew, to be shown at the time the
// impostor shows its tile (the deformation of the rest mesh, or the sequence's files). A mesh
// given in place of the pack's source (`mesh_given`) stands still for a sequence, and is the rest
// mesh deformed for a deformation. nullopt for a still pack.
std::optional<SceneMeshAnimation> packMeshAnimation(const Pack& pack, bool mesh_given);

// The pack's source mesh (a file, or a procedural name) as a scene mesh in its own colours times
// `albedo`, animated like the pack.
SceneMesh packSourceMesh(const Pack& pack, glm::vec3 albedo);

// The radius about the model origin that bounds the pack's box (what culling needs of it; the
// renderer's GpuPack::bounding_radius is the same number).
float packBoundingRadius(const Pack& pack);

// Model to world for an instance: translate, rotate by its quaternion, scale (as the box pass).
glm::mat4 instanceModel(const shader::InstanceData& instance);

// The frame (0..frame_count-1) an instance of a pack shows at time_s: the impostor shader's rule
// (animationFrameAt) with the instance's phase; 0 for a still pack (one frame).
size_t instanceFrameAt(const shader::InstanceData& instance, double time_s, size_t frame_count,
                       int frames_per_second);

// The packs' meshes on the renderer: frames[p] holds pack p's mesh per animation frame (one for a
// still pack), each drawn with albedo[p].
struct PackMeshes {
  std::vector<std::vector<uint32_t>> frames;
  std::vector<int> frames_per_second;
  std::vector<glm::vec3> albedo;
};

// Appends one draw per instance of `visible`, near to far within each pack.
void appendPackMeshDraws(const DrawOrder& visible, const PackMeshes& meshes, double time_s,
                         std::vector<MeshDraw>& draws);

}  // namespace boxcast
