#include "contact_sheet.h"

#include <algorithm>
#include <cstdio>

#include "bitmap_font.h"
#include "runtime/image_metrics.h"

namespace boxcast::cli {
namespace {

constexpr uint8_t kWhite[4] = {235, 235, 235, 255};

// Copies a view (opaque) into the sheet at (x, y).
void blit(ColorImage& sheet, const ColorImage& view, int x, int y) {
  for (uint32_t j = 0; j < view.height; ++j)
    std::copy_n(&view.rgba[size_t(j) * view.width * 4], size_t(view.width) * 4,
                &sheet.rgba[(size_t(y + int(j)) * sheet.width + size_t(x)) * 4]);
}

}  // namespace

// Grey where both cover is flat, so the colours read the same in a view lit from behind.
ColorImage differenceImage(const ColorImage& impostor, const ColorImage& mesh) {
  ColorImage out{impostor.width, impostor.height, std::vector<uint8_t>(impostor.rgba.size())};
  for (size_t p = 0; p < size_t(impostor.width) * impostor.height; ++p) {
    const bool a = impostor.rgba[4 * p + 3] > 0, b = mesh.rgba[4 * p + 3] > 0;
    const uint8_t* colour = a && b ? kCoveredColour : b ? kMissingColour : a ? kPhantomColour : kSheetBackground;
    std::copy(colour, colour + 4, &out.rgba[4 * p]);
  }
  return out;
}

ColorImage onBackground(const ColorImage& image) {
  ColorImage out = image;
  for (size_t p = 0; p < size_t(image.width) * image.height; ++p) {
    uint8_t* px = &out.rgba[4 * p];
    if (px[3] == 0) std::copy(kSheetBackground, kSheetBackground + 4, px);
    px[3] = 255;
  }
  return out;
}

ViewPair renderViewPair(Renderer& renderer, const Camera& camera, uint32_t pack, uint32_t pack_count,
                        uint32_t mesh_index, glm::vec3 mesh_tint) {
  VisibleSet one;
  one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
  for (uint32_t k = 0; k <= pack_count; ++k) one.pack_offsets.push_back(k > pack ? 1 : 0);
  FrameInput frame;
  frame.camera = camera;
  frame.impostors = &one;
  renderer.render(frame);
  ViewPair pair;
  pair.impostor = renderer.readColor();
  const std::vector<float> impostor_depth = renderer.readViewDepth();
  FrameInput truth;
  truth.camera = camera;
  truth.meshes = {{mesh_index, glm::mat4(1.0f), mesh_tint}};
  renderer.render(truth);
  pair.mesh = renderer.readColor();
  const ImageComparison c = compareImages(pair.impostor, impostor_depth, pair.mesh, renderer.readViewDepth());
  pair.iou = c.iou;
  pair.color_error = c.mean_color_error;
  return pair;
}

std::string directionLabel(glm::vec3 d) {
  std::string label;
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) > 1e-6f) label += std::string(d[a] > 0 ? "+" : "-") + "XYZ"[a];
  return label;
}

ContactSheet renderContactSheet(VulkanContext& ctx, const Pack& pack, const TriangleMesh& mesh,
                                Representation representation, const std::string& title) {
  ContactSheet sheet;
  sheet.image = {uint32_t(kSheetWidth), uint32_t(kSheetHeight), {}};
  sheet.image.rgba.resize(size_t(kSheetWidth) * kSheetHeight * 4);
  for (size_t p = 0; p < size_t(kSheetWidth) * kSheetHeight; ++p)
    std::copy(kSheetBackground, kSheetBackground + 4, &sheet.image.rgba[4 * p]);
  Renderer renderer(ctx, kSheetImage, kSheetImage);
  sheet.drew_cube = renderer.pack(renderer.addPack(pack, glm::vec3(1.0f), representation)).cube;
  const uint32_t mesh_index = renderer.addMesh(mesh);
  const std::vector<glm::vec3> views = fourteenViewDirections();
  for (size_t k = 0; k < views.size(); ++k) {
    const ViewPair pair = renderViewPair(renderer, cameraFor(pack.manifest.box, views[k]), 0, 1, mesh_index,
                                         groundTruthTint(mesh));
    const double iou = pair.iou;
    sheet.iou.push_back(iou);
    sheet.color_error.push_back(pair.color_error);
    char label[64];
    std::snprintf(label, sizeof label, "%s  IOU %.4f  COLOUR %.1f", directionLabel(views[k]).c_str(), iou,
                  pair.color_error);
    sheet.labels.push_back(label);
    const int x = sheetCellX(int(k)), y = sheetCellY(int(k));
    drawText(sheet.image.rgba, sheet.image.width, sheet.image.height, x + 2, y + 3, label, kWhite);
    blit(sheet.image, onBackground(pair.impostor), x, y + kSheetLabel);
    blit(sheet.image, onBackground(pair.mesh), x + kSheetImage, y + kSheetLabel);
    blit(sheet.image, differenceImage(pair.impostor, pair.mesh), x + 2 * kSheetImage, y + kSheetLabel);
  }
  char head[320];
  std::snprintf(head, sizeof head,
                "%s  %s  WORST IOU %.4f  WORST COLOUR %.1f LEVELS   IMPOSTOR / MESH / DIFFERENCE (RED: MISSING, GREEN: "
                "EXTRA)",
                title.c_str(), sheet.drew_cube ? "CUBE" : "PLANAR", *std::min_element(sheet.iou.begin(), sheet.iou.end()),
                *std::max_element(sheet.color_error.begin(), sheet.color_error.end()));
  drawText(sheet.image.rgba, sheet.image.width, sheet.image.height, kSheetMargin, 6, head, kWhite);
  return sheet;
}

}  // namespace boxcast::cli
