// What a ray that leaves the scene sees: the scene's environment (docs/COMMANDS.md, "Scene files"), a
// procedural sky by default, an equirectangular image or six cube faces (EXR, HDR, PNG, read with
// OpenImageIO through core/image_codec.h). Camera rays that miss see the scene's background instead, as
// `render --mode mesh` does; reflected and refracted rays see this.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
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

// Six square faces of one size, +x, -x, +y, -y, +z, -z, each seen from the centre as a Vulkan (and
// OpenGL) cube map lays it out: on face +x, u runs along -z and v (down the image) along -y, and so
// on. Bilinear within a face, clamped at its edges.
class CubeFacesEnvironment : public Environment {
 public:
  // Throws InputError naming the face's file when one is missing, unreadable, not square or not
  // the size of the first.
  explicit CubeFacesEnvironment(const std::array<std::filesystem::path, 6>& faces);
  CubeFacesEnvironment(int size, std::array<std::vector<glm::vec3>, 6> faces);
  glm::vec3 radiance(glm::vec3 d) const override;

 private:
  int size_ = 0;
  std::array<std::vector<glm::vec3>, 6> faces_;  // faces_[f][y * size_ + x], row 0 at the top
};

struct SceneEnvironment;
// The scene's environment: the procedural sky, its image or its six faces.
std::unique_ptr<Environment> makeEnvironment(const SceneEnvironment& environment);

}  // namespace boxcast
