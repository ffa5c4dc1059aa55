#include "mesh_lods.h"

#include <algorithm>

#include <meshoptimizer.h>

namespace boxcast::cli {

std::vector<MeshLod> simplifiedLods(const TriangleMesh& full, std::span<const float> ratios) {
  std::vector<MeshLod> lods{{full, 0.0f}};
  std::vector<uint32_t> indices;
  indices.reserve(full.triangles.size() * 3);
  for (const glm::uvec3& t : full.triangles) indices.insert(indices.end(), {t.x, t.y, t.z});
  const float scale = meshopt_simplifyScale(&full.positions[0].x, full.positions.size(), sizeof(glm::vec3));
  for (float ratio : ratios) {
    std::vector<uint32_t> out(indices.size());
    float error = 0.0f;
    const size_t target = size_t(double(indices.size() / 3) * ratio) * 3;
    out.resize(meshopt_simplify(out.data(), indices.data(), indices.size(), &full.positions[0].x,
                                full.positions.size(), sizeof(glm::vec3), target, 1.0f, 0, &error));
    MeshLod lod;
    lod.mesh.positions = full.positions;
    for (size_t i = 0; i + 2 < out.size(); i += 3) lod.mesh.triangles.push_back({out[i], out[i + 1], out[i + 2]});
    computeCornerNormals(lod.mesh);
    lod.error_model = std::max(error * scale, lods.back().error_model);
    lods.push_back(std::move(lod));
  }
  return lods;
}

}  // namespace boxcast::cli
