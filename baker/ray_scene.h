// A mesh as an Embree scene, and the two queries the baker needs: every surface crossing along a
// ray in one traversal (an intersection filter records each candidate and rejects it, so traversal
// runs to the end of the ray), and the first hit (the bake report's ground truth).
#pragma once

#include <embree3/rtcore.h>

#include <vector>

#include "core/triangle_mesh.h"

namespace boxcast {

struct Crossing {
  float t;
  uint32_t prim;
  float u, v;  // Embree barycentrics: p = (1-u-v) p0 + u p1 + v p2
  // On no mesh surface: an open mesh's cap over a hole, or the inner side of a surface shell
  // (intervalsByWindingNumber), shaded like the surface `prim` names. The runtime's search passes
  // through such a boundary (raycast.h, "Caps").
  bool cap = false;
};

// Robust mode: watertight at shared edges, so no ray slips through.
class RayScene {
 public:
  explicit RayScene(const TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RTCScene scene() const { return scene_; }

 private:
  void release();
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// Per-thread state of the all-crossings query (Embree hands the filter only the context pointer,
// so the context is the first member).
struct CrossingCollector {
  RTCIntersectContext context;
  std::vector<Crossing>* crossings;
  std::vector<Crossing> storage;

  CrossingCollector();
  CrossingCollector(const CrossingCollector&) = delete;
  CrossingCollector& operator=(const CrossingCollector&) = delete;
};

// Every crossing of o + t d for t in [0, t_far], sorted by t, into collector.storage.
const std::vector<Crossing>& allCrossings(const RayScene& scene, CrossingCollector& collector, glm::vec3 o,
                                          glm::vec3 d, float t_far);

// The nearest hit's t, or a negative value on a miss.
float firstHit(const RayScene& scene, glm::vec3 o, glm::vec3 d, float t_far);
// The nearest hit, with its triangle and barycentrics (t negative on a miss).
Crossing firstCrossing(const RayScene& scene, glm::vec3 o, glm::vec3 d, float t_far);

// Crossings closer than `t_epsilon` along the ray are one surface event. A ray through a shared
// edge or vertex gets one hit per triangle there (or Embree's watertight test picks only some), so
// counting each would open a second interval that never closes. A group counts as one entry or one
// exit by the sign of the sum of its facings; a sum of 0 (a silhouette edge: front and back face
// meet) is a graze. The bake passes 1e-5 of the ray length: far below a half-float depth step.
struct SurfaceEvent {
  const Crossing* crossing;  // the group's first crossing of the winning side
  int side;                  // -1 entry (face against the ray), +1 exit
};
void surfaceEvents(const std::vector<Crossing>& crossings, const std::vector<glm::vec3>& face_normal, glm::vec3 d,
                   float t_epsilon, std::vector<SurfaceEvent>& out);

// Intervals inside the mesh along a ray, from its surface events. The winding counter (entering
// where the face points against the ray) merges touching shells into one interval.
// `initial_winding` > 0 starts the ray inside (a cube-map centre inside the mesh); an exit with
// nothing open, or an entry never closed (an open mesh), is lost surface.
struct RayIntervals {
  struct Interval {
    const Crossing* entry;  // nullptr: the ray starts inside (t = 0)
    const Crossing* exit;
  };
  std::vector<Interval> intervals;
  int stray = 0;  // unmatched events
};
void intervalsAlong(const std::vector<SurfaceEvent>& events, int initial_winding, RayIntervals& out);

// Winding number of a ray's origin for a closed mesh: the ray ends outside, so every exit not
// matched by an entry before it was already open at the start (exits - entries, at least 0).
int originWinding(const std::vector<SurfaceEvent>& events);

// One bake ray: crossings -> events -> intervals, re-cast from slightly nudged origins when the
// events come out unbalanced (a crossing lost on an edge, or a ray skimming a seam), keeping the
// first balanced cast. `nudge[k]` are the tiny offsets tried, in order; `inside_from_winding`
// derives the initial winding from the events (cube map) instead of starting outside (planar).
// Returns the crossings behind `out` (valid until the collector's next cast).
class WindingNumber;
struct BakeRay {
  glm::vec3 origin, direction;
  float t_far;
  const glm::vec3* nudge;  // origin offsets, `nudge_count` of them
  int nudge_count;
  bool inside_from_winding;
  // An open mesh's winding number: a ray whose events stay unbalanced from every origin (it
  // passes a hole) takes its intervals from it (intervalsByWindingNumber). Null: closed meshes.
  const WindingNumber* winding = nullptr;
  // The thickness (along the ray) of the shell that surface outside the winding number's volume
  // gets (intervalsByWindingNumber): a couple of the bake's depth cells, so the search finds it.
  float surface_shell = 0.0f;
};
// That shell in depth cells (the bake's depth extent over its resolution): the texel search samples
// a ray at least once per cell, so two cells are found from any direction.
inline constexpr float kSurfaceShellCells = 2.0f;
// Intervals inside an open mesh along o + t d, t in [0, t_far], by the generalized winding number
// (winding_number.h): the stretch between two consecutive surface events (or the ray's ends) is
// inside when the winding number at its middle exceeds 1/2, and consecutive inside stretches make
// one interval. An interval that begins or ends where the ray has no surface (it crosses a hole)
// begins or ends where the winding number crosses 1/2, found by bisection: a cap over the hole, at
// a synthetic crossing in `caps` shaded like the nearest surface. `from_inside`: a ray that starts
// inside starts its first interval at t = 0 (entry null), as intervalsAlong's initial winding.
// Surface that no interval holds (a wall seen from inside through a hole, a thin part whose holes
// keep the winding number under 1/2 all through it) would vanish, though a renderer of the mesh
// shows it: with `shell` > 0 each such crossing gets an interval of its own, `shell` thick on the
// side the volume would be (behind an entry, in front of an exit).
void intervalsByWindingNumber(const std::vector<SurfaceEvent>& events, const WindingNumber& winding, glm::vec3 o,
                              glm::vec3 d, float t_far, bool from_inside, float shell, std::vector<Crossing>& caps,
                              RayIntervals& out);

void castIntervals(const RayScene& scene, CrossingCollector& collector, const std::vector<glm::vec3>& face_normal,
                   const BakeRay& ray, RayIntervals& out);

}  // namespace boxcast
