#include "core/accuracy_bar.h"

namespace boxcast {

const RepresentationReport* reportFor(const std::vector<RepresentationReport>& report,
                                      const std::string& representation) {
  for (const RepresentationReport& r : report)
    if (r.representation == representation) return &r;
  return nullptr;
}

bool meetsAccuracyBar(const RepresentationReport& r) {
  return r.view_count == 0 ||
         (r.silhouette_iou >= kIouBar && r.hole_fraction <= kHoleBar && r.median_depth_error <= kDepthErrorBar);
}

bool meetsColorBar(const RepresentationReport& r) { return r.view_count == 0 || r.color_error <= kColorErrorBar; }

std::string automaticRepresentation(const std::vector<RepresentationReport>& report, bool has_planar, bool has_cube) {
  if (!has_cube) return "planar";
  if (!has_planar) return "cube";
  const RepresentationReport* planar = reportFor(report, "planar");
  const RepresentationReport* cube = reportFor(report, "cube");
  if (!planar || !cube || planar->view_count == 0 || cube->view_count == 0) return "planar";
  const bool planar_meets = meetsAccuracyBar(*planar), cube_meets = meetsAccuracyBar(*cube);
  if (planar_meets != cube_meets) return cube_meets ? "cube" : "planar";
  const bool planar_colour = meetsColorBar(*planar), cube_colour = meetsColorBar(*cube);
  if (planar_colour != cube_colour) return cube_colour ? "cube" : "planar";
  const double iou = cube->silhouette_iou - planar->silhouette_iou;
  if (iou > kRepresentationTie) return "cube";
  if (iou < -kRepresentationTie) return "planar";
  return cube->hole_fraction < planar->hole_fraction - kRepresentationTie ? "cube" : "planar";
}

}  // namespace boxcast
