// Mesh file (or in-memory mesh) -> bake -> pack folder, with the manifest that lets the runtime
// and later bakes tell which source and settings a pack came from.
#include "baker/bake_pack.h"

#include <fstream>
#include <iterator>

#include "baker/mesh_loader.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

std::string axisName(int axis) { return std::string(1, "xyz"[axis]); }

Pack bakePack(const TriangleMesh& mesh, const std::string& source_name, const std::string& source_hash,
              const std::filesystem::path& pack_dir, const PlanarBakeSettings& settings) {
  PlanarBakeResult bake = bakePlanar(mesh, settings);
  Pack pack;
  PackManifest& m = pack.manifest;
  m.source_mesh = source_name;
  m.source_hash = source_hash;
  // The hash covers the settings as requested, so "were these settings baked already?" can be
  // answered without baking; the text also records the axis that auto chose.
  const std::string canonical = settings.canonical();
  m.settings_hash = fnv1a64Hex(canonical.data(), canonical.size());
  m.settings = canonical + " chosen_axis=" + axisName(bake.layers.axis);
  m.box = bake.box;
  m.lost_surface_fraction = bake.lost_surface_fraction;
  m.max_depth_complexity = bake.max_depth_complexity;
  pack.planar = std::move(bake.layers);
  writePack(pack_dir, pack);
  return pack;
}

}  // namespace

Pack bakePackFromFile(const std::filesystem::path& mesh_path, const std::filesystem::path& pack_dir,
                      const PlanarBakeSettings& settings) {
  const TriangleMesh mesh = loadMesh(mesh_path);  // validates first: a bad mesh writes nothing
  std::ifstream in(mesh_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw InputError(mesh_path, "cannot read");
  // Absolute, so `render --mode mesh` finds the source from any working folder.
  const std::string source = std::filesystem::absolute(mesh_path).lexically_normal().string();
  return bakePack(mesh, source, fnv1a64Hex(bytes.data(), bytes.size()), pack_dir, settings);
}

Pack bakePackFromMesh(const TriangleMesh& mesh, const std::string& source_name,
                      const std::filesystem::path& pack_dir, const PlanarBakeSettings& settings) {
  // Hash of positions then triangles: the same procedural mesh always gets the same hash.
  std::string bytes(reinterpret_cast<const char*>(mesh.positions.data()), mesh.positions.size() * sizeof(glm::vec3));
  bytes.append(reinterpret_cast<const char*>(mesh.triangles.data()), mesh.triangles.size() * sizeof(glm::uvec3));
  return bakePack(mesh, source_name, fnv1a64Hex(bytes.data(), bytes.size()), pack_dir, settings);
}

}  // namespace boxcast
