#include "runtime/image_metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/coverage.h"

namespace boxcast {

ImageComparison compareImages(const ColorImage& impostor, std::span<const float> impostor_depth,
                              const ColorImage& mesh, std::span<const float> mesh_depth,
                              bool keep_errors) {
  assert(impostor.rgba.size() == mesh.rgba.size() && impostor_depth.size() == mesh_depth.size());
  assert(impostor.rgba.size() == 4 * mesh_depth.size());
  ImageComparison r;
  std::vector<float> errors;
  for (size_t p = 0; p < mesh_depth.size(); ++p) {
    const bool a = impostor.rgba[p * 4 + 3] > 0;
    const bool b = mesh.rgba[p * 4 + 3] > 0;
    r.impostor_pixels += a;
    r.mesh_pixels += b;
    r.both_pixels += a && b;
    if (!(a || b)) continue;
    ++r.either_pixels;
    for (int c = 0; c < 3; ++c) {
      const double d = double(impostor.rgba[p * 4 + c]) - double(mesh.rgba[p * 4 + c]);
      r.color_squared_error += d * d;
    }
    r.color_samples += 3;
    if (a && b) errors.push_back(std::abs(impostor_depth[p] - mesh_depth[p]));
  }
  if (size_t(mesh.width) * size_t(mesh.height) == mesh_depth.size()) {
    std::vector<uint8_t> truth(mesh_depth.size()), test(mesh_depth.size());
    for (size_t p = 0; p < mesh_depth.size(); ++p) {
      truth[p] = mesh.rgba[p * 4 + 3] > 0;
      test[p] = impostor.rgba[p * 4 + 3] > 0;
    }
    const CoverageDiff d = coverageDiff(truth, test, int(mesh.width), int(mesh.height));
    r.holes = d.holes;
    r.phantoms = d.phantoms;
    const std::vector<uint8_t> inside = sharedInterior(truth, test, int(mesh.width), int(mesh.height));
    double colour = 0.0;
    size_t pixels = 0;
    for (size_t p = 0; p < inside.size(); ++p) {
      if (!inside[p]) continue;
      ++pixels;
      for (int c = 0; c < 3; ++c) colour += std::abs(double(impostor.rgba[p * 4 + c]) - double(mesh.rgba[p * 4 + c]));
    }
    r.mean_color_error = pixels ? colour / (3.0 * double(pixels)) : 0.0;
  }
  r.hole_fraction = r.mesh_pixels ? double(r.holes) / double(r.mesh_pixels) : 0.0;
  r.phantom_fraction = r.mesh_pixels ? double(r.phantoms) / double(r.mesh_pixels) : 0.0;
  r.iou = r.either_pixels ? double(r.both_pixels) / double(r.either_pixels) : 1.0;
  r.psnr = r.color_samples ? psnrFromMse(r.color_squared_error / double(r.color_samples))
                           : std::numeric_limits<double>::infinity();
  if (keep_errors) r.depth_errors = errors;
  r.median_depth_error = quantile(errors, 0.5);
  r.p99_depth_error = quantile(errors, 0.99);
  return r;
}

double quantile(std::vector<float>& values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, size_t(q * double(values.size())));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

double psnrFromMse(double mse) {
  if (mse <= 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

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

}  // namespace boxcast
