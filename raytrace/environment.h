// What a ray that leaves the scene sees: the scene's environment (README "Scene files"), a
// procedural sky by default or an equirectangular image (EXR, HDR, PNG, read with OpenImageIO
// through core/image_codec.h). Camera rays that miss see the scene's background instead, as
// `render --mode mesh` does; reflected and refracted rays see this.
#pragma once

#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

class Environment {
 public:
  virtual ~Environment() = default;
  // Radiance arriving from unit direction `d` (world; +y is up).
  virtual glm::vec3 radiance(glm::vec3 d) const = 0;
};

// A horizon-to-zenith blue above, a darker ground below, continuous at the horizon.
class ProceduralSky : public Environment {
 public:
  glm::vec3 radiance(glm::vec3 d) const override;
};

// An equirectangular image: longitude along x (u = 0.5 + atan2(d.x, -d.z) / 2 pi, so -z is the
// middle column), latitude down y (v = acos(d.y) / pi, the zenith on the top row); bilinear,
// wrapping around in longitude.
class EquirectangularEnvironment : public Environment {
 public:
  // Throws InputError naming the file when it is missing or cannot be read as an image.
  explicit EquirectangularEnvironment(const std::filesystem::path& image);
  EquirectangularEnvironment(int width, int height, std::vector<glm::vec3> rgb);
  glm::vec3 radiance(glm::vec3 d) const override;

 private:
  int width_ = 0, height_ = 0;
  std::vector<glm::vec3> rgb_;  // rgb_[y * width_ + x], row 0 at the top
};

}  // namespace boxcast
