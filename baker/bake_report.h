// The bake report's reprojection check: the baked volume ray-cast on the CPU through the shared
// shader code (raycast.h, cube_raycast.h) against the mesh ray-cast with Embree, in orthographic
// views from the 6 axis and 8 diagonal directions.
#pragma once

#include "core/box.h"
#include "core/cube_layers.h"
#include "core/pack.h"
#include "core/triangle_mesh.h"

namespace boxcast {

struct ReprojectionCheck {
  int view_count = 0;
  double silhouette_iou = 1.0;       // pixels hit by both / pixels hit by either
  double median_depth_error = 0.0;   // |t_baked - t_mesh| / box diagonal over pixels hit by both
  double p99_depth_error = 0.0;
};

inline constexpr int kReportPixels = 64;  // per side of each view

ReprojectionCheck checkPlanar(const TriangleMesh& mesh, const PlanarLayers& layers, const Box& box,
                              int pixels = kReportPixels);
ReprojectionCheck checkCube(const TriangleMesh& mesh, const CubeLayers& cube, const Box& box,
                            int pixels = kReportPixels);

// One line per representation, as `bake` prints it.
std::string formatReport(const std::vector<RepresentationReport>& report);

}  // namespace boxcast
