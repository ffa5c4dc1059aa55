// The bake report's reprojection check: the baked volume ray-cast on the CPU through the shared
// shader code (raycast.h, cube_raycast.h) with the runtime's default search, its screen bound
// included, against the mesh ray-cast with Embree, in the perspective views the accuracy tests
// render (the 6 axis and 8 diagonal directions, 1.4 diagonals away, 45 degrees): the report
// measures what the renderer draws.
#pragma once

#include "core/accuracy_bar.h"
#include "core/box.h"
#include "core/cube_layers.h"
#include "core/pack.h"
#include "core/triangle_mesh.h"

namespace boxcast {

class RayScene;  // baker/ray_scene.h

struct ReprojectionCheck {
  int view_count = 0;
  double silhouette_iou = 1.0;       // the worst view's pixels hit by both / pixels hit by either
  double pooled_iou = 1.0;           // the same over all views' pixels together
  double hole_fraction = 0.0;        // the worst view's holes / mesh pixels (core/coverage.h)
  double phantom_fraction = 0.0;     // the worst view's phantoms / mesh pixels
  double median_depth_error = 0.0;   // |t_baked - t_mesh| / box diagonal over pixels hit by both
  double p99_depth_error = 0.0;
  // The worst view's mean colour error in 8-bit levels over pixels hit by both away from either
  // silhouette (core/coverage.h, sharedInterior): the baked albedo
  // and normal where the search lands (bilinear, in the layer the shader reads) against the mesh's
  // own (TriangleMesh::albedoAt, its corner normals) at its hit, both lit as the runtime's default
  // light lights them (Blinn-Phong, shading.h).
  double color_error = 0.0;
};

inline constexpr int kReportPixels = 256;  // per side of each view

// The accuracy bar (kIouBar, kHoleBar, kDepthErrorBar) is core/accuracy_bar.h's.
bool meetsAccuracyBar(const ReprojectionCheck& check);

// The mesh's side of the check, cast once and shared by every representation and re-bake: per view
// (viewDirections order) and pixel (row-major), the first hit's distance from the eye, < 0: none,
// and the mesh's lit colour there.
struct ReportViews {
  Box box;
  int pixels = kReportPixels;
  std::vector<std::vector<float>> mesh_t;
  std::vector<std::vector<glm::vec3>> mesh_color;
};
ReportViews reportViews(const TriangleMesh& mesh, const Box& box, int pixels = kReportPixels);
ReportViews reportViews(const RayScene& mesh_rays, const TriangleMesh& mesh, const Box& box,
                        int pixels = kReportPixels);
ReprojectionCheck checkPlanar(const ReportViews& views, const PlanarLayers& layers);
ReprojectionCheck checkCube(const ReportViews& views, const CubeLayers& cube);

ReprojectionCheck checkPlanar(const TriangleMesh& mesh, const PlanarLayers& layers, const Box& box,
                              int pixels = kReportPixels);
ReprojectionCheck checkCube(const TriangleMesh& mesh, const CubeLayers& cube, const Box& box,
                            int pixels = kReportPixels);

// For a representation short of the bar, one warning line saying by how much and what would fix it
// (more layers where the layers lost surface, else a finer bake); empty when it meets the bar.
// `layers` and `resolution` are what the representation was baked with.
// `open_edges`: the source's boundary edges (an open mesh's holes are in its images, not the bake's).
std::string shortfallWarning(const std::string& pack, const RepresentationReport& report, int layers, int resolution,
                             size_t open_edges);

// "closed", or "open, N boundary edges: inside by the generalized winding number".
std::string surfaceDescription(uint64_t boundary_edges);

// One line per representation, as `bake` prints it.
std::string formatReport(const std::vector<RepresentationReport>& report);

}  // namespace boxcast
