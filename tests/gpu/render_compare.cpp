#include "render_compare.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace boxcast::test {

std::vector<glm::vec3> fourteenViewDirections() {
  std::vector<glm::vec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < 8; ++i)
    dirs.push_back(glm::normalize(glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1)));
  return dirs;
}

Camera cameraFor(const Box& box, glm::vec3 direction) {
  Camera c;
  c.target = box.centre();
  c.eye = box.centre() + glm::normalize(direction) * (1.4f * box.diagonal());
  c.fov_y_degrees = 45.0f;
  c.near_plane = 0.002f * box.diagonal();
  return c;
}

ViewComparison compareViews(const ColorImage& impostor, const std::vector<float>& impostor_depth,
                            const ColorImage& mesh, const std::vector<float>& mesh_depth) {
  ViewComparison r;
  size_t both = 0, either = 0;
  std::vector<double> errors;
  for (size_t p = 0; p < mesh_depth.size(); ++p) {
    const bool a = impostor.rgba[p * 4 + 3] > 0;
    const bool b = mesh.rgba[p * 4 + 3] > 0;
    both += a && b;
    either += a || b;
    r.mesh_pixels += b;
    if (a && b) errors.push_back(std::abs(double(impostor_depth[p]) - double(mesh_depth[p])));
  }
  r.iou = either ? double(both) / double(either) : 1.0;
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    r.median_depth_error = errors[errors.size() / 2];
  }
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
