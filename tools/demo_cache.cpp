#include "demo_cache.h"

#include <cstdio>

namespace boxcast::cli {

Pack cachedDemoPack(const TriangleMesh& mesh, const std::string& source, const std::filesystem::path& dir,
                    const BakeSettings& settings) {
  if (std::optional<Pack> cached = cachedPackFromMesh(mesh, source, dir, settings)) return std::move(*cached);
  std::printf("baking %s into %s\n", source.c_str(), dir.string().c_str());
  return bakePackFromMesh(mesh, source, dir, settings);
}

}  // namespace boxcast::cli
