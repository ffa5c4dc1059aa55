#include "core/mesh_writer.h"

#include <cstdio>
#include <memory>

#include "core/input_error.h"

namespace boxcast {

void writeObj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!file) throw InputError(path, "cannot open for writing");
  // %.9g round-trips every float exactly, so a written and re-read mesh bakes identically.
  for (const glm::vec3& p : mesh.positions) std::fprintf(file.get(), "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
  for (const glm::uvec3& t : mesh.triangles)
    std::fprintf(file.get(), "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);  // OBJ indices are 1-based
  if (std::ferror(file.get()) || std::fflush(file.get()) != 0) throw InputError(path, "write failed");
}

}  // namespace boxcast
