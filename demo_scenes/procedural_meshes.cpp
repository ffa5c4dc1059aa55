#include "demo_scenes/procedural_meshes.h"

#include <charconv>

#include "core/input_error.h"
#include "demo_scenes/asteroid.h"
#include "demo_scenes/creatures.h"
#include "demo_scenes/crystal.h"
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
  // NAME:K, a seeded kind K in 0..999999.
  const auto kindOf = [&](const std::string& family) {
    if (name.rfind(family + ":", 0) != 0) return -1;
    const std::string digits = name.substr(family.size() + 1);
    int kind = -1;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), kind);
    return error == std::errc() && end == digits.data() + digits.size() && kind >= 0 && kind < 1000000 ? kind : -1;
  };
  if (const int kind = kindOf("asteroid"); kind >= 0) return makeAsteroid(uint32_t(kind + 1), 4);
  if (const int kind = kindOf("crystal"); kind >= 0) return makeCrystal(uint32_t(kind));
  throw InputError(source, "unknown procedural mesh (known: sphere, cube, torus, asteroid:K, crystal:K, "
                           "fish_slender, fish_deep, bird)");
}

}  // namespace boxcast
