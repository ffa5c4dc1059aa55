// The contact sheet (`inspect PACK --sheet SHEET.png`): the 14 standard views (runtime/
// image_metrics.h), each as the impostor, the mesh, and their difference (red where the mesh shows
// and the impostor does not, green for the reverse), labelled with the direction and the view's
// silhouette IoU. The picture a person looks at instead of reading the report's numbers.
#pragma once

#include <string>
#include <vector>

#include "core/pack.h"
#include "core/triangle_mesh.h"
#include "runtime/gpu_assets.h"
#include "runtime/renderer.h"
#include "runtime/vk_context.h"

namespace boxcast::cli {

// The layout: a title strip, then 7 rows of 2 cells; a cell is a label strip over three square
// images (impostor, mesh, difference), with margins between cells.
inline constexpr int kSheetImage = 160, kSheetLabel = 14, kSheetMargin = 8, kSheetTitle = 22, kSheetColumns = 2,
                     kSheetRows = 7;
inline constexpr int kSheetCellWidth = 3 * kSheetImage, kSheetCellHeight = kSheetLabel + kSheetImage;
inline constexpr int kSheetWidth = kSheetMargin + kSheetColumns * (kSheetCellWidth + kSheetMargin);
inline constexpr int kSheetHeight = kSheetTitle + kSheetRows * (kSheetCellHeight + kSheetMargin);
// The difference image's colours.
inline constexpr uint8_t kMissingColour[4] = {230, 40, 40, 255};  // the mesh shows, the impostor does not
inline constexpr uint8_t kPhantomColour[4] = {40, 210, 60, 255};  // the impostor shows, the mesh does not
inline constexpr uint8_t kCoveredColour[4] = {110, 110, 118, 255};  // both show
inline constexpr uint8_t kSheetBackground[4] = {28, 28, 32, 255};

// The top-left corner of view k's cell (its label strip).
inline int sheetCellX(int k) { return kSheetMargin + (k % kSheetColumns) * (kSheetCellWidth + kSheetMargin); }
inline int sheetCellY(int k) { return kSheetTitle + (k / kSheetColumns) * (kSheetCellHeight + kSheetMargin); }

struct ContactSheet {
  ColorImage image;           // kSheetWidth x kSheetHeight
  std::vector<double> iou;    // per view, fourteenViewDirections order
  std::vector<double> color_error;  // per view: mean levels where both show the object (image_metrics.h)
  std::vector<std::string> labels;
  bool drew_cube = false;
};

// Red where only the mesh covers, green where only the impostor does, grey where both, the sheet's
// background where neither (`boxcast view` shows the same).
ColorImage differenceImage(const ColorImage& impostor, const ColorImage& mesh);
// `image` with its uncovered pixels (alpha 0) in the sheet's background, opaque.
ColorImage onBackground(const ColorImage& image);

// One view of a pack against its mesh: pack `pack` of the renderer's `pack_count` as one unrotated
// instance at the origin, then mesh `mesh_index` there times `mesh_tint` (groundTruthTint), both seen by
// `camera` and read back, and the silhouette IoU between them (runtime/image_metrics.h).
struct ViewPair {
  ColorImage impostor, mesh;
  double iou = 1.0;
  double color_error = 0.0;  // ImageComparison::mean_color_error
};
ViewPair renderViewPair(Renderer& renderer, const Camera& camera, uint32_t pack, uint32_t pack_count,
                        uint32_t mesh_index, glm::vec3 mesh_tint);

// "+X", "-Y", "+X-Y+Z": a view direction as its label names it.
std::string directionLabel(glm::vec3 direction);

ContactSheet renderContactSheet(VulkanContext& ctx, const Pack& pack, const TriangleMesh& mesh,
                                Representation representation, const std::string& title);

}  // namespace boxcast::cli
