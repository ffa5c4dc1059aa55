#include "demo_scenes/procedural_meshes.h"

#include <charconv>

#include "core/input_error.h"
#include "demo_scenes/asteroid.h"
#include "demo_scenes/creatures.h"
#include "demo_scenes/shapes.h"

namespace boxcast {

std::optional<TriangleMesh> proceduralMesh(const std::string& source) {
  const std::string prefix = kProceduralPrefix;
  if (source.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string name = source.substr(prefix.size());
  if (name == "sphere") return makeSphere(1.0f, 96);
  if (name == "cube") return makeCube(1.0f);
  if (name == "torus") return makeTorus(1.0f, 0.4f, 96, 48);
  if (name == "fish_slender") return makeFish(0);
  if (name == "fish_deep") return makeFish(1);
  if (name == "bird") return makeBird();
  if (name.rfind("asteroid:", 0) == 0) {
    const std::string digits = name.substr(9);
    int kind = -1;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), kind);
    if (error == std::errc() && end == digits.data() + digits.size() && kind >= 0 && kind < 1000000)
      return makeAsteroid(uint32_t(kind + 1), 4);
  }
  throw InputError(source, "unknown procedural mesh (known: sphere, cube, torus, asteroid:K, fish_slender, "
                           "fish_deep, bird)");
}

}  // namespace boxcast
