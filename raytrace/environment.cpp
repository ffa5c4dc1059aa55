#include "raytrace/environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/image_codec.h"
#include "core/input_error.h"
#include "sky.h"

namespace boxcast {

glm::vec3 ProceduralSky::radiance(glm::vec3 d) const { return shader::proceduralSkyRadiance(d); }

EquirectangularEnvironment::EquirectangularEnvironment(const std::filesystem::path& image) {
  if (!std::filesystem::is_regular_file(image))
    throw InputError(image, std::filesystem::exists(image) ? "the environment is not a file" : "no such environment image");
  const std::unique_ptr<ImageReader> reader = openImage(image, "cannot read the environment image");
  const ImageFormat& f = reader->format();
  if (f.width < 1 || f.height < 1 || f.channels < 1 || int64_t(f.width) * f.height > (int64_t(1) << 28))
    throw InputError(image, "the environment image has no pixels or more than 2^28");
  std::vector<float> pixels(size_t(f.width) * f.height * f.channels);
  readImagePixels(*reader, image, f.channels, pixels.data(), "cannot read the environment image");
  width_ = f.width;
  height_ = f.height;
  rgb_.resize(size_t(width_) * height_);
  for (size_t i = 0; i < rgb_.size(); ++i) {
    const float* p = &pixels[i * f.channels];
    // One or two channels are grey (and alpha); three or more are RGB(A).
    rgb_[i] = f.channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
  }
}

EquirectangularEnvironment::EquirectangularEnvironment(int width, int height, std::vector<glm::vec3> rgb)
    : width_(width), height_(height), rgb_(std::move(rgb)) {}

glm::vec3 EquirectangularEnvironment::radiance(glm::vec3 d) const {
  d = glm::normalize(d);
  const float pi = std::numbers::pi_v<float>;
  const float u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * pi);
  const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / pi;
  // Texel centres at (i + 0.5) / size.
  const float x = u * float(width_) - 0.5f, y = std::clamp(v * float(height_) - 0.5f, 0.0f, float(height_ - 1));
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  auto at = [&](int xi, int yi) {
    xi = ((xi % width_) + width_) % width_;
    yi = std::clamp(yi, 0, height_ - 1);
    return rgb_[size_t(yi) * width_ + xi];
  };
  const int xi = int(x0), yi = int(y0);
  return glm::mix(glm::mix(at(xi, yi), at(xi + 1, yi), fx), glm::mix(at(xi, yi + 1), at(xi + 1, yi + 1), fx), fy);
}

}  // namespace boxcast
