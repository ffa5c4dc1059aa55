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

Crossing firstCrossing(const RayScene& scene, glm::vec3 o, glm::vec3 d, float t_far) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query = makeRay(o, d, t_far);
  rtcIntersect1(scene.scene(), &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return Crossing{-1.0f, 0, 0.0f, 0.0f};
  return Crossing{query.ray.tfar, query.hit.primID, query.hit.u, query.hit.v};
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

namespace {

float entryT(const RayIntervals::Interval& i) { return i.entry ? i.entry->t : 0.0f; }

// Samples of the winding number per stretch between two events: a stretch can pass a hole (the
// ray leaves the body where its wall is missing, and goes on through the gap to the next part),
// and one sample at its middle made the whole stretch inside or outside (a sheet across the gap
// between an elephant's trunk and its head in the cube map).
constexpr int kStretchSamples = 8;

// Surface the winding number left outside every interval (intervalsByWindingNumber says when) gets
// a shell `shell` thick on its inner side (behind an entry, in front of an exit), shortened to half
// the free stretch to its neighbours, so the ray still shows it. Keeps the intervals in order.
void addSurfaceShells(const std::vector<SurfaceEvent>& events, float shell, float t_far, std::vector<Crossing>& caps,
                      RayIntervals& out) {
  const size_t volume_intervals = out.intervals.size();
  for (size_t k = 0; k < events.size(); ++k) {
    const float t = events[k].crossing->t;
    // Room on either side: up to the ray's ends, or half way to the neighbouring surface or interval.
    float before = k == 0 ? t : 0.5f * (t - events[k - 1].crossing->t);
    float after = k + 1 == events.size() ? t_far - t : 0.5f * (events[k + 1].crossing->t - t);
    bool covered = false;
    for (size_t i = 0; i < volume_intervals && !covered; ++i) {
      const float a = entryT(out.intervals[i]), b = out.intervals[i].exit->t;
      covered = a <= t && t <= b;
      if (b < t) before = std::min(before, 0.5f * (t - b));
      if (a > t) after = std::min(after, 0.5f * (a - t));
    }
    if (covered) continue;
    const Crossing& c = *events[k].crossing;
    if (events[k].side < 0) {
      caps.push_back({t + std::min(shell, after), c.prim, c.u, c.v, true});
      out.intervals.push_back({&c, &caps.back()});
    } else {
      caps.push_back({t - std::min(shell, before), c.prim, c.u, c.v, true});
      out.intervals.push_back({&caps.back(), &c});
    }
  }
  std::sort(out.intervals.begin(), out.intervals.end(),
            [](const RayIntervals::Interval& a, const RayIntervals::Interval& b) { return entryT(a) < entryT(b); });
}

}  // namespace

void intervalsByWindingNumber(const std::vector<SurfaceEvent>& events, const WindingNumber& winding, glm::vec3 o,
                              glm::vec3 d, float t_far, bool from_inside, float shell, std::vector<Crossing>& caps,
                              RayIntervals& out) {
  constexpr int kCapBisections = 12;  // a 4096th of the stretch: below a half-float depth step
  out.intervals.clear();
  out.stray = 0;
  caps.clear();
  const size_t n = events.size();
  if (n == 0) return;  // no surface on the whole ray: nothing to draw
  // Pointers into `caps` must stay valid: a cap per sample step, a shell per event at most.
  caps.reserve((n + 1) * (kStretchSamples + 1) + n);
  // Stretch k runs from event k-1 (or t = 0) to event k (or t_far).
  const auto start = [&](size_t k) { return k == 0 ? 0.0f : events[k - 1].crossing->t; };
  const auto end = [&](size_t k) { return k == n ? t_far : events[k].crossing->t; };
  const auto inside = [&](float t) { return winding.at(o + t * d) > 0.5f; };
  // Where the winding number crosses 1/2 between t_in (inside) and t_out (outside), shaded like the
  // stretch's nearer event.
  const auto cap = [&](float t_in, float t_out, size_t stretch) {
    for (int k = 0; k < kCapBisections; ++k) {
      const float mid = 0.5f * (t_in + t_out);
      (inside(mid) ? t_in : t_out) = mid;
    }
    const float t = 0.5f * (t_in + t_out);
    const Crossing* nearest = stretch == n || (stretch > 0 && t - start(stretch) < end(stretch) - t)
                                  ? events[stretch - 1].crossing
                                  : events[stretch].crossing;
    caps.push_back({t, nearest->prim, nearest->u, nearest->v, true});
    return &caps.back();
  };
  const Crossing* entry = nullptr;
  bool open = false;
  float previous_t = 0.0f;  // the sample before, across stretches
  for (size_t k = 0; k <= n; ++k) {
    const float a = start(k), b = end(k);
    // Samples at the middles of kStretchSamples equal parts of [a, b].
    for (int i = 0; i < kStretchSamples; ++i) {
      const float t = a + (static_cast<float>(i) + 0.5f) / kStretchSamples * (b - a);
      const bool in = inside(t);
      if (in && !open) {
        open = true;
        if (i > 0) entry = cap(t, previous_t, k);
        else if (k > 0) entry = events[k - 1].crossing;
        else if (from_inside && inside(0.0f)) entry = nullptr;
        else entry = cap(t, a, k);
      } else if (!in && open) {
        out.intervals.push_back({entry, i > 0 ? cap(previous_t, t, k) : events[k - 1].crossing});
        open = false;
      }
      previous_t = t;
    }
  }
  if (open) out.intervals.push_back({entry, cap(previous_t, t_far, n)});
  if (shell > 0.0f) addSurfaceShells(events, shell, t_far, caps, out);
}

namespace {

// Whether a balanced cast's intervals agree with an open mesh's winding number: each stretch between
// events (and the ray's two ends) inside an interval iff the winding number says so, at the
// kStretchSamples points intervalsByWindingNumber samples it at. Balance alone is not enough where
// the ray's inside is derived from its events (cube map): a ray from the centre that leaves the body
// through its wall and a trunk through a hole in the trunk's near side counts two exits, so it
// starts "inside twice" and fills the gap between them. Nor is one sample per stretch: a ray that
// leaves the body through a hole and enters a leg through another crosses the gap between them in
// the middle of one balanced stretch, which filled the gap (phantom bands between an elephant's leg
// and its belly, drawn where the mesh shows the background).
bool agreesWithWindingNumber(const std::vector<SurfaceEvent>& events, const RayIntervals& found,
                             const WindingNumber& winding, glm::vec3 o, glm::vec3 d, float t_far) {
  if (events.empty()) return true;  // no surface: nothing to draw, whatever the volume (as below)
  size_t interval = 0;
  for (size_t k = 0; k <= events.size(); ++k) {
    const float a = k == 0 ? 0.0f : events[k - 1].crossing->t, b = k == events.size() ? t_far : events[k].crossing->t;
    const float mid = 0.5f * (a + b);
    while (interval < found.intervals.size() && found.intervals[interval].exit->t < mid) ++interval;
    const bool in_interval = interval < found.intervals.size() && entryT(found.intervals[interval]) <= mid;
    for (int i = 0; i < kStretchSamples; ++i) {
      const float t = a + (static_cast<float>(i) + 0.5f) / kStretchSamples * (b - a);
      if (in_interval != (winding.at(o + t * d) > 0.5f)) return false;
    }
  }
  return true;
}

}  // namespace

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
  bool balanced = out.stray == 0, at_origin = true;
  for (int k = 0; !balanced && k < ray.nudge_count; ++k) {
    cast(ray.origin + ray.nudge[k]);
    balanced = out.stray == 0;
    at_origin = false;
  }
  // Balanced, and on an open mesh also what its winding number says: kept. (A cast at odds with
  // the winding number is not re-cast nudged: it passes a hole, which a thousandth of a texel
  // does not change.)
  if (balanced && (!ray.winding || agreesWithWindingNumber(events, out, *ray.winding, ray.origin, ray.direction,
                                                           ray.t_far)))
    return;
  // Unbalanced from every origin, or at odds with the winding number: an open mesh really has a
  // hole here; keep the unnudged cast, or let the winding number decide what is inside.
  if (!at_origin) cast(ray.origin);
  if (ray.winding) {
    thread_local std::vector<Crossing> caps;
    intervalsByWindingNumber(events, *ray.winding, ray.origin, ray.direction, ray.t_far, ray.inside_from_winding,
                             ray.surface_shell, caps, out);
  }
}

}  // namespace boxcast
