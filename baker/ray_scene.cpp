// Embree scene and queries (ray_scene.h). Measured here: collecting crossings with a filter bakes a
// 256^2 sphere or torus about 1.4-1.5x faster than re-casting from past each hit.
#include "baker/ray_scene.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "baker/winding_number.h"

namespace boxcast {
namespace {

void collectCrossing(const RTCFilterFunctionNArguments* args) {
  auto* collector = reinterpret_cast<CrossingCollector*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    // During the filter call tfar holds the candidate hit distance.
    collector->crossings->push_back({RTCRayN_tfar(args->ray, args->N, i), RTCHitN_primID(args->hit, args->N, i),
                                     RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)});
    args->valid[i] = 0;  // reject: keep traversing
  }
}

RTCRayHit makeRay(glm::vec3 o, glm::vec3 d, float t_far) {
  RTCRayHit query{};
  query.ray.org_x = o.x, query.ray.org_y = o.y, query.ray.org_z = o.z;
  query.ray.dir_x = d.x, query.ray.dir_y = d.y, query.ray.dir_z = d.z;
  query.ray.tnear = 0.0f;
  query.ray.tfar = t_far;
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  return query;
}

}  // namespace

RayScene::RayScene(const TriangleMesh& mesh) : device_(rtcNewDevice(nullptr)) {
  if (!device_) throw std::runtime_error("Embree: cannot create device");
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(uint32_t), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    release();
    throw std::runtime_error("Embree: cannot allocate geometry buffers");
  }
  std::copy_n(&mesh.positions[0].x, 3 * mesh.positions.size(), vertices);
  std::copy_n(&mesh.triangles[0].x, 3 * mesh.triangles.size(), indices);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (const RTCError error = rtcGetDeviceError(device_); error != RTC_ERROR_NONE) {
    release();
    throw std::runtime_error("Embree: scene build failed (error " + std::to_string(error) + ")");
  }
}

RayScene::~RayScene() { release(); }

void RayScene::release() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
  scene_ = nullptr;
  device_ = nullptr;
}

CrossingCollector::CrossingCollector() : context{}, crossings(&storage) {
  rtcInitIntersectContext(&context);
  context.filter = collectCrossing;
}

const std::vector<Crossing>& allCrossings(const RayScene& scene, CrossingCollector& collector, glm::vec3 o,
                                          glm::vec3 d, float t_far) {
  collector.storage.clear();
  RTCRayHit query = makeRay(o, d, t_far);
  rtcIntersect1(scene.scene(), &collector.context, &query);
  std::sort(collector.storage.begin(), collector.storage.end(),
            [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
  return collector.storage;
}

float firstHit(const RayScene& scene, glm::vec3 o, glm::vec3 d, float t_far) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query = makeRay(o, d, t_far);
  rtcIntersect1(scene.scene(), &context, &query);
  return query.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0f : query.ray.tfar;
}

void surfaceEvents(const std::vector<Crossing>& crossings, const std::vector<glm::vec3>& face_normal, glm::vec3 d,
                   float t_epsilon, std::vector<SurfaceEvent>& out) {
  out.clear();
  for (size_t begin = 0; begin < crossings.size();) {
    // The group: every crossing within t_epsilon of the first (sorted by t, so contiguous).
    size_t end = begin;
    int sum = 0;
    const Crossing* first_entry = nullptr;
    const Crossing* first_exit = nullptr;
    for (; end < crossings.size() && crossings[end].t - crossings[begin].t <= t_epsilon; ++end) {
      const float facing = glm::dot(face_normal[crossings[end].prim], d);
      if (facing < 0.0f) {
        --sum;
        if (!first_entry) first_entry = &crossings[end];
      } else if (facing > 0.0f) {
        ++sum;
        if (!first_exit) first_exit = &crossings[end];
      }
    }
    if (sum < 0) out.push_back({first_entry, -1});
    else if (sum > 0) out.push_back({first_exit, +1});
    begin = end;
  }
}

int originWinding(const std::vector<SurfaceEvent>& events) {
  int balance = 0;
  for (const SurfaceEvent& e : events) balance += e.side;
  return std::max(balance, 0);
}

void intervalsAlong(const std::vector<SurfaceEvent>& events, int initial_winding, RayIntervals& out) {
  out.intervals.clear();
  out.stray = 0;
  int winding = initial_winding;
  const Crossing* entry = nullptr;
  for (const SurfaceEvent& e : events) {
    if (e.side < 0) {
      if (winding++ == 0) entry = e.crossing;
      continue;
    }
    if (winding == 0) {
      ++out.stray;
      continue;
    }
    if (--winding > 0) continue;
    out.intervals.push_back({entry, e.crossing});
    entry = nullptr;
  }
  if (winding > 0) ++out.stray;
}

void intervalsByWindingNumber(const std::vector<SurfaceEvent>& events, const WindingNumber& winding, glm::vec3 o,
                              glm::vec3 d, float t_far, bool from_inside, std::vector<Crossing>& caps,
                              RayIntervals& out) {
  constexpr int kCapBisections = 12;  // a 4096th of the stretch: below a half-float depth step
  out.intervals.clear();
  out.stray = 0;
  caps.clear();
  caps.reserve(2 * events.size() + 2);  // pointers into it must stay valid
  const size_t n = events.size();
  // Stretch k runs from event k-1 (or t = 0) to event k (or t_far).
  const auto start = [&](size_t k) { return k == 0 ? 0.0f : events[k - 1].crossing->t; };
  const auto end = [&](size_t k) { return k == n ? t_far : events[k].crossing->t; };
  const auto inside = [&](float t) { return winding.at(o + t * d) > 0.5f; };
  // Where the winding number crosses 1/2 on [t_in, t_out] (inside at t_in, outside at t_out).
  const auto cap = [&](float t_in, float t_out, const Crossing& nearest) {
    for (int k = 0; k < kCapBisections; ++k) {
      const float mid = 0.5f * (t_in + t_out);
      (inside(mid) ? t_in : t_out) = mid;
    }
    caps.push_back({0.5f * (t_in + t_out), nearest.prim, nearest.u, nearest.v});
    return &caps.back();
  };
  const Crossing* entry = nullptr;
  bool open = false;
  for (size_t k = 0; k <= n; ++k) {
    const float a = start(k), b = end(k);
    const bool in = inside(0.5f * (a + b));
    if (in && !open) {
      open = true;
      if (k > 0) entry = events[k - 1].crossing;
      else if (from_inside && inside(0.0f)) entry = nullptr;
      else if (n > 0) entry = cap(0.5f * (a + b), a, *events[0].crossing);
      else open = false;  // no surface on the whole ray: nothing to draw
    }
    if (!in && open) {
      out.intervals.push_back({entry, events[k - 1].crossing});
      open = false;
    }
  }
  if (open) out.intervals.push_back({entry, cap(0.5f * (start(n) + t_far), t_far, *events[n - 1].crossing)});
}

void castIntervals(const RayScene& scene, CrossingCollector& collector, const std::vector<glm::vec3>& face_normal,
                   const BakeRay& ray, RayIntervals& out) {
  thread_local std::vector<SurfaceEvent> events;
  const float t_epsilon = 1e-5f * ray.t_far;
  auto cast = [&](glm::vec3 origin) {
    const std::vector<Crossing>& crossings = allCrossings(scene, collector, origin, ray.direction, ray.t_far);
    surfaceEvents(crossings, face_normal, ray.direction, t_epsilon, events);
    intervalsAlong(events, ray.inside_from_winding ? originWinding(events) : 0, out);
  };
  cast(ray.origin);
  if (out.stray == 0) return;
  for (int k = 0; k < ray.nudge_count; ++k) {
    cast(ray.origin + ray.nudge[k]);
    if (out.stray == 0) return;
  }
  // Unbalanced from every origin: an open mesh really has a hole here; keep the unnudged cast, or
  // let the winding number decide what is inside.
  if (ray.nudge_count > 0) cast(ray.origin);
  if (ray.winding) {
    thread_local std::vector<Crossing> caps;
    intervalsByWindingNumber(events, *ray.winding, ray.origin, ray.direction, ray.t_far, ray.inside_from_winding,
                             caps, out);
  }
}

}  // namespace boxcast
