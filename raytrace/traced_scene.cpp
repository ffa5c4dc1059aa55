#include "raytrace/traced_scene.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace boxcast {
namespace {

// A shadow ray's context: Embree hands the filter the context pointer, so it is the first member.
struct ShadowContext {
  RTCIntersectContext context;
  ShadowCasters casters;
  uint32_t object;
};

void keepChosenCasters(const RTCFilterFunctionNArguments* args) {
  const auto* shadow = reinterpret_cast<const ShadowContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const bool same = RTCHitN_instID(args->hit, args->N, i, 0) == shadow->object;
    if ((shadow->casters == ShadowCasters::same_object && !same) ||
        (shadow->casters == ShadowCasters::other_objects && same))
      args->valid[i] = 0;
  }
}

RTCRay makeRay(glm::vec3 o, glm::vec3 d, float t_near, float t_far) {
  RTCRay ray{};
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = t_near;
  ray.tfar = t_far;
  ray.mask = 0xFFFFFFFFu;
  return ray;
}

void checkDevice(RTCDevice device, const char* what) {
  if (const RTCError error = rtcGetDeviceError(device); error != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(error) + ")");
}

}  // namespace

TracedScene::TracedScene() : device_(rtcNewDevice(nullptr)) {
  if (!device_) throw std::runtime_error("Embree: cannot create device");
  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
}

TracedScene::~TracedScene() {
  for (MeshScene& m : meshes_)
    if (m.scene) rtcReleaseScene(m.scene);
  if (top_) rtcReleaseScene(top_);
  if (device_) rtcReleaseDevice(device_);
}

uint32_t TracedScene::addMesh(TriangleMesh mesh) {
  if (mesh.triangles.empty() || mesh.corner_normals.size() != 3 * mesh.triangles.size())
    throw std::invalid_argument("TracedScene::addMesh: a mesh without triangles or corner normals");
  MeshScene m;
  m.scene = rtcNewScene(device_);
  // The filter that picks shadow casters runs on the instanced meshes' triangles.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(uint32_t), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    rtcReleaseScene(m.scene);
    throw std::runtime_error("Embree: cannot allocate geometry buffers");
  }
  std::copy_n(&mesh.positions[0].x, 3 * mesh.positions.size(), vertices);
  std::copy_n(&mesh.triangles[0].x, 3 * mesh.triangles.size(), indices);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(m.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(m.scene);
  checkDevice(device_, "mesh build");
  m.face_normals.reserve(mesh.triangles.size());
  for (const glm::uvec3& tri : mesh.triangles) {
    const glm::vec3 n = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                                   mesh.positions[tri[2]] - mesh.positions[tri[0]]);
    const float length = glm::length(n);
    m.face_normals.push_back(length > 0.0f ? n / length : glm::vec3(0.0f));
  }
  m.mesh = std::move(mesh);
  meshes_.push_back(std::move(m));
  return uint32_t(meshes_.size() - 1);
}

uint32_t TracedScene::addObject(const TracedObject& object) {
  if (object.mesh >= meshes_.size()) throw std::invalid_argument("TracedScene::addObject: no such mesh");
  const uint32_t id = uint32_t(objects_.size());
  RTCGeometry instance = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(instance, meshes_[object.mesh].scene);
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &object.model[0][0]);
  rtcCommitGeometry(instance);
  rtcAttachGeometryByID(top_, instance, id);  // the hit's instID is the object's index
  rtcReleaseGeometry(instance);
  checkDevice(device_, "instance");
  const glm::mat3 linear(object.model);
  const Box box = meshes_[object.mesh].mesh.bounds();
  const glm::vec3 axes = glm::vec3(glm::length(linear[0]), glm::length(linear[1]), glm::length(linear[2]));
  objects_.push_back({object, glm::transpose(glm::inverse(linear)), 0.5f * glm::length((box.max - box.min) * axes)});
  return id;
}

void TracedScene::commit() {
  rtcCommitScene(top_);
  checkDevice(device_, "scene build");
}

float TracedScene::surfaceOffset(uint32_t object, glm::vec3 point) const {
  const glm::vec3 a = glm::abs(point);
  return 1e-4f * objects_[object].radius + 1e-6f * std::max({a.x, a.y, a.z});
}

std::optional<SurfaceHit> TracedScene::intersect(glm::vec3 o, glm::vec3 d, float t_near, float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray = makeRay(o, d, t_near, t_far);
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const uint32_t id = query.hit.instID[0];
  const Placed& placed = objects_[id];
  const MeshScene& m = meshes_[placed.object.mesh];
  const uint32_t prim = query.hit.primID;
  const float u = query.hit.u, v = query.hit.v;
  const glm::vec3* corners = &m.mesh.corner_normals[3 * size_t(prim)];
  const glm::vec3 n = (1.0f - u - v) * corners[0] + u * corners[1] + v * corners[2];
  SurfaceHit hit;
  hit.t = query.ray.tfar;
  hit.object = id;
  hit.point = o + hit.t * d;
  hit.normal = glm::normalize(placed.normal_matrix * n);
  hit.face_normal = glm::normalize(placed.normal_matrix * m.face_normals[prim]);
  hit.albedo = placed.object.tint * m.mesh.albedoAt(prim, u, v);
  return hit;
}

bool TracedScene::occluded(glm::vec3 o, glm::vec3 d, float t_near, float t_far, ShadowCasters casters,
                           uint32_t object) const {
  ShadowContext shadow{};
  rtcInitIntersectContext(&shadow.context);
  shadow.casters = casters;
  shadow.object = object;
  if (casters != ShadowCasters::all) shadow.context.filter = keepChosenCasters;
  RTCRay ray = makeRay(o, d, t_near, t_far);
  rtcOccluded1(top_, &shadow.context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf when something is hit
}

}  // namespace boxcast
