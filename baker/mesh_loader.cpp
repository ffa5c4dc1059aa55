// Mesh loading through OpenMesh, with the checks that keep bad input from reaching the baker: every
// problem becomes one InputError line naming the file.
#include "baker/mesh_loader.h"

// OpenMesh requires its IO header before the mesh kernel, so the readers register themselves.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>

#include "core/input_error.h"

namespace boxcast {
namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// OpenMesh reports to its own streams (e.g. "complex edge" on non-manifold models); our
// diagnostics are the InputErrors, so its chatter is switched off once.
void silenceOpenMesh() {
  static std::once_flag once;
  std::call_once(once, [] {
    omerr().disable();
    omlog().disable();
    omout().disable();
  });
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void checkFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw InputError(path, "no such file");
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(path, "not a regular file");
  const auto size = std::filesystem::file_size(path, error);
  if (error) throw InputError(path, "cannot read: " + error.message());
  if (size == 0) throw InputError(path, "empty file");
  constexpr std::array kKnown = {".obj", ".ply", ".off", ".stl"};
  const std::string ext = lowerExtension(path);
  if (std::find(kKnown.begin(), kKnown.end(), ext) == kKnown.end())
    throw InputError(path, "unknown mesh format '" + ext + "' (expected .obj, .ply, .off or .stl)");
}

// OpenMesh's own importer skips faces it cannot use (an index past the vertex count, a
// non-manifold fan) without telling the caller. This one still builds the OpenMesh mesh, because
// the readers expect it, but also records every polygon as the file states it, so that nothing is
// dropped silently: bad indices become an error and non-manifold faces are kept.
class RecordingImporter : public OpenMesh::IO::ImporterT<OmMesh> {
 public:
  explicit RecordingImporter(OmMesh& mesh) : ImporterT<OmMesh>(mesh), mesh_(mesh) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& point) override {
    ++vertices_read;
    return ImporterT<OmMesh>::add_vertex(point);
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& point) override {
    ++vertices_read;
    return ImporterT<OmMesh>::add_vertex(point);
  }
  using ImporterT<OmMesh>::add_vertex;
  using ImporterT<OmMesh>::add_face;

  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    std::vector<uint32_t> polygon;
    for (const OpenMesh::VertexHandle vertex : indices) {
      if (!mesh_.is_valid_handle(vertex)) {
        ++faces_with_bad_index;
        return OpenMesh::FaceHandle();
      }
      polygon.push_back(static_cast<uint32_t>(vertex.idx()));
    }
    polygons.push_back(std::move(polygon));
    return ImporterT<OmMesh>::add_face(indices);
  }

  std::vector<std::vector<uint32_t>> polygons;
  size_t vertices_read = 0;  // by the reader; OpenMesh adds more when it splits non-manifold faces
  size_t faces_with_bad_index = 0;

 private:
  OmMesh& mesh_;
};

// Fans the recorded polygons into triangles and keeps only the vertices they use, so stray points
// cannot inflate the box. Polygons that repeat a vertex lose only their degenerate triangles.
TriangleMesh toTriangleMesh(const OmMesh& om, const RecordingImporter& importer) {
  TriangleMesh mesh;
  std::vector<uint32_t> remap(om.n_vertices(), UINT32_MAX);
  auto use = [&](uint32_t vertex) {
    uint32_t& index = remap[vertex];
    if (index == UINT32_MAX) {
      index = static_cast<uint32_t>(mesh.positions.size());
      const auto& p = om.point(OpenMesh::VertexHandle(static_cast<int>(vertex)));
      mesh.positions.emplace_back(p[0], p[1], p[2]);
    }
    return index;
  };
  for (const std::vector<uint32_t>& polygon : importer.polygons)
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const uint32_t a = polygon[0], b = polygon[k], c = polygon[k + 1];
      if (a == b || b == c || a == c) continue;
      mesh.triangles.emplace_back(use(a), use(b), use(c));
    }
  return mesh;
}

// OpenMesh's STL reader merges equal points through an ordered map, and NaN compares equal to
// everything there, so a NaN vertex silently becomes another vertex. Binary STL (84-byte header,
// 50 bytes per triangle) is scanned for non-finite coordinates before OpenMesh sees it.
bool binaryStlHasNonFinite(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return false;
  uint32_t count;
  std::memcpy(&count, header + 80, 4);
  if (std::filesystem::file_size(path) != 84 + 50ull * count) return false;  // ASCII STL
  char facet[50];
  for (uint32_t t = 0; t < count && in.read(facet, sizeof facet); ++t)
    for (int c = 3; c < 12; ++c) {  // skip the stored normal: only the vertices matter
      float value;
      std::memcpy(&value, facet + 4 * c, 4);
      if (!std::isfinite(value)) return true;
    }
  return false;
}

size_t countObjVertexLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  size_t count = 0;
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(" \t");
    if (start != std::string::npos && line.compare(start, 2, "v ") == 0) ++count;
    else if (start != std::string::npos && line.compare(start, 2, "v\t") == 0) ++count;
  }
  return count;
}

void checkGeometry(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw InputError(path, "no triangles (points or lines only?)");
  for (const glm::vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(path, "vertex with NaN or infinite coordinates");
  const glm::vec3 extent = mesh.bounds().size();
  const float largest = std::max({extent.x, extent.y, extent.z});
  if (largest <= 0.0f) throw InputError(path, "zero extent (all vertices coincide)");
  // Relative, so float noise on a flat mesh still counts as flat.
  const float flat = largest * 1e-6f;
  if (extent.x <= flat || extent.y <= flat || extent.z <= flat)
    throw InputError(path, "zero volume (the mesh is flat along one axis)");
}

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& path) {
  checkFile(path);
  if (lowerExtension(path) == ".stl" && binaryStlHasNonFinite(path))
    throw InputError(path, "vertex with NaN or infinite coordinates");
  silenceOpenMesh();
  OmMesh om;
  RecordingImporter importer(om);
  OpenMesh::IO::Options options;
  if (!OpenMesh::IO::IOManager().read(path.string(), importer, options))
    throw InputError(path, "cannot parse as " + lowerExtension(path).substr(1) + " mesh");
  // OpenMesh's OBJ reader skips a "v" line it cannot parse ("v nan 0 0"), which would shift every
  // later index; catch that here so the message names the real problem.
  if (lowerExtension(path) == ".obj" && countObjVertexLines(path) != importer.vertices_read)
    throw InputError(path, "vertex line(s) that are not three finite numbers (NaN or Inf?)");
  if (importer.faces_with_bad_index > 0)
    throw InputError(path, std::to_string(importer.faces_with_bad_index) +
                               " face(s) with a vertex index beyond the vertex count");
  TriangleMesh mesh = toTriangleMesh(om, importer);
  checkGeometry(path, mesh);
  computeCornerNormals(mesh);
  return mesh;
}

}  // namespace boxcast
