// What colours a mesh's surface: its materials (a base colour times an optional albedo texture) and
// the sRGB transfer functions between the colours files store and the linear light they are
// multiplied and filtered in. The baker, the ray tracer and the GPU's `--mode mesh` all read colour
// through these, so that the impostor and its references show the same texel.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace boxcast {

// IEC 61966-2-1: an 8-bit file's value (scaled to [0,1]) to linear light, and back.
float srgbToLinear(float encoded);
float linearToSrgb(float linear);
glm::vec3 srgbToLinear(glm::vec3 encoded);
glm::vec3 linearToSrgb(glm::vec3 linear);

// How texture coordinates outside [0,1] wrap, per axis: Vulkan's sampler address modes (glTF's
// sampler wrapS/wrapT, assimp's aiTextureMapMode), applied to texel indices as the Vulkan
// specification applies them.
enum class TextureWrap : uint8_t { repeat, clamp_to_edge, mirrored_repeat };

// An albedo texture as its file stores it: 8-bit sRGB RGBA, row 0 the image's top row. The GPU
// uploads these bytes as an sRGB image, which decodes before it filters; sampleLinear does the same.
struct AlbedoImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba8;  // 4 bytes per texel, rgba8[4 * (y * width + x) + c]

  // Bilinear in linear light at texture coordinate uv, with v = 0 the image's bottom row (OBJ's,
  // and glTF's once assimp has flipped it): t = 1 - v addresses rows from the top, as the GPU's
  // sampler does.
  glm::vec3 sampleLinear(glm::vec2 uv, TextureWrap wrap_u, TextureWrap wrap_v) const;
};

struct SurfaceMaterial {
  std::string name;                           // as the file calls it (reports, warnings)
  glm::vec3 base_color{1.0f};                 // linear RGB factor (glTF baseColorFactor, a diffuse colour)
  std::shared_ptr<const AlbedoImage> texture;  // optional, multiplied with base_color
  int uv_set = 0;                             // which of the source's UV sets the texture reads (report only:
                                              // the importer keeps that set's coordinates as the corner uvs)
  TextureWrap wrap_u = TextureWrap::repeat, wrap_v = TextureWrap::repeat;
};

}  // namespace boxcast
