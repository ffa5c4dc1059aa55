// The scene the CPU ray tracer sees: meshes, and objects that place them (a model matrix, a tint,
// an optional material), as one Embree scene with one instance per object, so a crowd of copies of
// one mesh costs one BVH. Two queries: the first hit with what shading needs (normals, albedo), and
// whether anything of a chosen set of objects lies on a segment (shadow rays).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "core/material.h"
#include "core/triangle_mesh.h"

namespace boxcast {

struct TracedObject {
  uint32_t mesh = 0;               // TracedScene::addMesh's index
  glm::mat4 model{1.0f};           // model to world, affine (non-uniform scale allowed)
  glm::vec3 tint{1.0f};            // multiplies the mesh's albedo (TriangleMesh::albedoAt)
  std::optional<Material> material;  // none: opaque, lit and shadowed only (a scene's polygon meshes)
};

struct SurfaceHit {
  float t = 0.0f;         // along the ray; world units for a unit direction
  uint32_t object = 0;    // TracedScene::addObject's index
  glm::vec3 point{0.0f};  // world
  glm::vec3 normal{0.0f};       // shading normal: the corner normals interpolated, world, unit
  glm::vec3 face_normal{0.0f};  // the triangle's own, world, unit, on its outside (counter-clockwise)
  glm::vec3 albedo{0.0f};       // tint * the mesh's albedo at the hit
};

// Which objects may cast a shadow ray's shadow: the effects `self-shadowing` (the object on
// itself), `shadows` (onto other objects), or both.
enum class ShadowCasters { all, same_object, other_objects };

class TracedScene {
 public:
  TracedScene();
  ~TracedScene();
  TracedScene(const TracedScene&) = delete;
  TracedScene& operator=(const TracedScene&) = delete;

  uint32_t addMesh(TriangleMesh mesh);  // needs corner normals (loadMesh and the shapes give them)
  uint32_t addObject(const TracedObject& object);
  // Builds the acceleration structures; the queries need it, and nothing may be added after it.
  void commit();

  // The nearest hit on o + t d for t in [t_near, t_far].
  std::optional<SurfaceHit> intersect(glm::vec3 o, glm::vec3 d, float t_near, float t_far) const;
  // Whether a surface of `casters` (relative to `object`) lies on o + t d, t in [t_near, t_far].
  bool occluded(glm::vec3 o, glm::vec3 d, float t_near, float t_far, ShadowCasters casters, uint32_t object) const;

  const TracedObject& object(uint32_t index) const { return objects_[index].object; }
  size_t objectCount() const { return objects_.size(); }
  // A distance that separates a secondary ray's origin from the surface it leaves at `point` on
  // `object`: well above float rounding at that size and position, well below any feature.
  float surfaceOffset(uint32_t object, glm::vec3 point) const;

 private:
  struct Placed {
    TracedObject object;
    glm::mat3 normal_matrix;  // inverse transpose of the model's linear part
    float radius;             // world size of the object's bounding sphere
  };
  struct MeshScene {
    TriangleMesh mesh;
    std::vector<glm::vec3> face_normals;  // unit, model space
    RTCScene scene = nullptr;
  };
  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  std::vector<MeshScene> meshes_;
  std::vector<Placed> objects_;
};

}  // namespace boxcast
