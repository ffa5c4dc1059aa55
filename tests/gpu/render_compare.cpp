#include "render_compare.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace boxcast::test {

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth) {
  const ImageComparison c = compareImages(impostor, impostor_depth, mesh, mesh_depth);
  ViewComparison r;
  r.iou = c.iou;
  r.median_depth_error = c.median_depth_error;
  r.p99_depth_error = c.p99_depth_error;
  r.psnr = c.psnr;
  r.mesh_pixels = c.mesh_pixels;
  return r;
}

VisibleSet oneInstanceAtOrigin() {
  VisibleSet one;
  one.instances.push_back({glm::vec4(0.0f), glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 0)});
  one.pack_offsets = {0, 1};
  return one;
}

std::filesystem::path scratchFolder(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("boxcast_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace boxcast::test
