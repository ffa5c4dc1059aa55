#include "raytrace/environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/image_codec.h"
#include "core/input_error.h"
#include "scene/scene.h"
#include "sky.h"

namespace boxcast {

glm::vec3 ProceduralSky::radiance(glm::vec3 d) const { return shader::proceduralSkyRadiance(d); }

namespace {

// An environment image's pixels as RGB (one or two channels are grey, and alpha; three or more
// are RGB(A)), row 0 at the top.
std::vector<glm::vec3> readEnvironmentImage(const std::filesystem::path& image, int& width, int& height) {
  if (!std::filesystem::is_regular_file(image))
    throw InputError(image, std::filesystem::exists(image) ? "the environment is not a file" : "no such environment image");
  const std::unique_ptr<ImageReader> reader = openImage(image, "cannot read the environment image");
  const ImageFormat& f = reader->format();
  if (f.width < 1 || f.height < 1 || f.channels < 1 || int64_t(f.width) * f.height > (int64_t(1) << 28))
    throw InputError(image, "the environment image has no pixels or more than 2^28");
  std::vector<float> pixels(size_t(f.width) * f.height * f.channels);
  readImagePixels(*reader, image, f.channels, pixels.data(), "cannot read the environment image");
  width = f.width;
  height = f.height;
  std::vector<glm::vec3> rgb(size_t(width) * height);
  for (size_t i = 0; i < rgb.size(); ++i) {
    const float* p = &pixels[i * f.channels];
    rgb[i] = f.channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
  }
  return rgb;
}

}  // namespace

EquirectangularEnvironment::EquirectangularEnvironment(const std::filesystem::path& image)
    : rgb_(readEnvironmentImage(image, width_, height_)) {}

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

CubeFacesEnvironment::CubeFacesEnvironment(const std::array<std::filesystem::path, 6>& faces) {
  for (size_t f = 0; f < 6; ++f) {
    int width = 0, height = 0;
    faces_[f] = readEnvironmentImage(faces[f], width, height);
    if (width != height) throw InputError(faces[f], "a cube face must be square, this one is " + std::to_string(width) +
                                                        "x" + std::to_string(height));
    if (f > 0 && width != size_)
      throw InputError(faces[f], "every cube face must be " + std::to_string(size_) + " pixels like the first, this one is " +
                                     std::to_string(width));
    size_ = width;
  }
}

CubeFacesEnvironment::CubeFacesEnvironment(int size, std::array<std::vector<glm::vec3>, 6> faces)
    : size_(size), faces_(std::move(faces)) {}

glm::vec3 CubeFacesEnvironment::radiance(glm::vec3 d) const {
  // The major axis picks the face; (sc, tc) / |ma| spans [-1, 1] on it (the Vulkan specification's
  // cube map face selection table).
  const glm::vec3 a = glm::abs(d);
  int face;
  float sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0.0f ? 0 : 1, ma = a.x, sc = d.x >= 0.0f ? -d.z : d.z, tc = -d.y;
  } else if (a.y >= a.z) {
    face = d.y >= 0.0f ? 2 : 3, ma = a.y, sc = d.x, tc = d.y >= 0.0f ? d.z : -d.z;
  } else {
    face = d.z >= 0.0f ? 4 : 5, ma = a.z, sc = d.z >= 0.0f ? d.x : -d.x, tc = -d.y;
  }
  if (!(ma > 0.0f)) return glm::vec3(0.0f);  // no direction
  const float u = 0.5f * (sc / ma + 1.0f), v = 0.5f * (tc / ma + 1.0f);
  const float last = float(size_ - 1);
  const float x = std::clamp(u * float(size_) - 0.5f, 0.0f, last), y = std::clamp(v * float(size_) - 0.5f, 0.0f, last);
  const int x0 = int(x), y0 = int(y), x1 = std::min(x0 + 1, size_ - 1), y1 = std::min(y0 + 1, size_ - 1);
  const float fx = x - float(x0), fy = y - float(y0);
  const std::vector<glm::vec3>& p = faces_[size_t(face)];
  const auto at = [&](int xi, int yi) { return p[size_t(yi) * size_t(size_) + size_t(xi)]; };
  return glm::mix(glm::mix(at(x0, y0), at(x1, y0), fx), glm::mix(at(x0, y1), at(x1, y1), fx), fy);
}

std::unique_ptr<Environment> makeEnvironment(const SceneEnvironment& environment) {
  if (!environment.image.empty()) return std::make_unique<EquirectangularEnvironment>(environment.image);
  if (environment.faces.size() == 6) {
    std::array<std::filesystem::path, 6> faces;
    for (size_t f = 0; f < 6; ++f) faces[f] = environment.faces[f];
    return std::make_unique<CubeFacesEnvironment>(faces);
  }
  return std::make_unique<ProceduralSky>();
}

}  // namespace boxcast
