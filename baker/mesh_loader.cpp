// Mesh loading through OpenMesh, with the checks that keep bad input from reaching the baker: every
// problem becomes one InputError line naming the file. The checks of each format made before
// OpenMesh reads it are in format_checks.h ({obj,off,ply,stl}_check.cpp).
#include "baker/mesh_loader.h"

// GCC 12 reports -Wmaybe-uninitialized inside OpenMesh's colour properties (PropertyT<Vec3uc>::
// push_back(T()) inlined into the importer): a false positive in library code, not in ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// OpenMesh requires its IO header before the mesh kernel, so the readers register themselves.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "baker/asset_formats.h"
#include "baker/asset_import.h"
#include "baker/format_checks.h"
#include "baker/obj_materials.h"
#include "core/input_error.h"
#include "core/weld.h"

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

void checkFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw InputError(path, "no such file");
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(path, "not a regular file");
  const auto size = std::filesystem::file_size(path, error);
  if (error) throw InputError(path, "cannot read: " + error.message());
  if (size == 0) throw InputError(path, "empty file");
  if (!assetFormatOf(path))
    throw InputError(path, "unknown mesh format '" + lowerExtension(path) + "' (boxcast reads " + assetFormatList() + ")");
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
  OpenMesh::VertexHandle add_vertex() override {  // the PLY reader's: the point comes after
    ++vertices_read;
    return ImporterT<OmMesh>::add_vertex();
  }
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
    const OpenMesh::FaceHandle face = ImporterT<OmMesh>::add_face(indices);
    if (face.is_valid()) polygon_of_face_[face.idx()] = polygons.size() - 1;
    last_polygon_ = polygons.size() - 1;
    return face;
  }

  // Per-face colours (PLY face red/green/blue, OFF "3 a b c r g b"): the readers hand them to the
  // face handle just added; recorded per polygon, since OpenMesh's faces may differ from the
  // file's.
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec3uc& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]) / 255.0f);
  }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec4uc& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]) / 255.0f);
  }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec3f& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]));
  }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec4f& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]));
  }
  using ImporterT<OmMesh>::set_color;

  std::vector<std::vector<uint32_t>> polygons;
  std::vector<std::optional<glm::vec3>> face_colors;  // per polygon, where the file gave one
  size_t vertices_read = 0;  // by the reader; OpenMesh adds more when it splits non-manifold faces
  size_t faces_with_bad_index = 0;

 private:
  void record(OpenMesh::FaceHandle face, glm::vec3 color) {
    const auto found = face.is_valid() ? polygon_of_face_.find(face.idx()) : polygon_of_face_.end();
    const size_t polygon = found != polygon_of_face_.end() ? found->second : last_polygon_;
    if (polygon >= polygons.size()) return;
    face_colors.resize(polygons.size());
    face_colors[polygon] = glm::clamp(color, 0.0f, 1.0f);
  }

  OmMesh& mesh_;
  std::unordered_map<int, size_t> polygon_of_face_;
  size_t last_polygon_ = SIZE_MAX;
};

// Fans the recorded polygons into triangles and keeps only the vertices they use, so stray points
// cannot inflate the box. Polygons that repeat a vertex lose only their degenerate triangles.
// Colour rides along: OpenMesh's vertex colours (PLY, OFF, OBJ "v x y z r g b") and, for OBJ, each
// face's own material of `surface` (same polygon order as the importer's): its Kd, or its texture
// read at the face's uvs.
TriangleMesh toTriangleMesh(const OmMesh& om, const RecordingImporter& importer, bool vertex_colors,
                            const std::optional<ObjSurface>& surface) {
  TriangleMesh mesh;
  const bool faces = surface && surface->face_materials.size() == importer.polygons.size();
  const bool textured = faces && surface->textured();
  const bool material_colours = faces && (surface->has_colour || textured);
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
  auto vertexColor = [&](uint32_t vertex) {
    const auto c = om.color(OpenMesh::VertexHandle(static_cast<int>(vertex)));
    return glm::vec3(c[0], c[1], c[2]) / 255.0f;
  };
  const bool face_colors = !importer.face_colors.empty();
  for (size_t f = 0; f < importer.polygons.size(); ++f) {
    const std::vector<uint32_t>& polygon = importer.polygons[f];
    const bool sized = faces && surface->corner_uvs[f].size() == polygon.size();
    const std::optional<glm::vec3> face_color =
        f < importer.face_colors.size() ? importer.face_colors[f] : std::nullopt;
    const uint32_t material = faces ? surface->face_materials[f] : 0;
    // A texture replaces Kd (as MTL readers take it): its faces' corners stay white.
    const glm::vec3 material_colour = !faces                                   ? glm::vec3(kDefaultAlbedo)
                                      : surface->materials[material].texture ? glm::vec3(1.0f)
                                                                             : surface->face_colors[f];
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const uint32_t a = polygon[0], b = polygon[k], c = polygon[k + 1];
      if (a == b || b == c || a == c) continue;
      mesh.triangles.emplace_back(use(a), use(b), use(c));
      if (textured) mesh.triangle_materials.push_back(material);
      const size_t fan[3] = {0, k, k + 1};
      for (size_t corner : fan) {
        // A face's own colour wins over its vertices' (a file with both means faces to be flat).
        if (face_color)
          mesh.corner_colors.push_back(*face_color);
        else if (vertex_colors)
          mesh.corner_colors.push_back(vertexColor(polygon[corner]));
        else if (face_colors)
          mesh.corner_colors.push_back(glm::vec3(kDefaultAlbedo));
        else if (material_colours)
          mesh.corner_colors.push_back(material_colour);
        if (textured)
          mesh.corner_uvs.push_back(sized ? surface->corner_uvs[f][corner] : glm::vec2(0.0f));
      }
    }
  }
  if (textured) mesh.materials = surface->materials;
  return mesh;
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

std::function<void(const std::string&)>& warningHandler() {
  static std::function<void(const std::string&)> handler;
  return handler;
}

void warn(const std::string& line) {
  if (warningHandler())
    warningHandler()(line);
  else
    std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace

void setMeshWarningHandler(std::function<void(const std::string&)> handler) {
  warningHandler() = std::move(handler);
}

void warnAboutMesh(const std::string& line) { warn(line); }

namespace {

// The volume a closed surface encloses, by the divergence theorem: negative when it is wound
// clockwise seen from outside.
double signedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  const glm::dvec3 origin(mesh.positions.empty() ? glm::vec3(0.0f) : mesh.positions[0]);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = glm::dvec3(mesh.positions[t.x]) - origin, b = glm::dvec3(mesh.positions[t.y]) - origin,
                     c = glm::dvec3(mesh.positions[t.z]) - origin;
    volume += glm::dot(a, glm::cross(b, c));
  }
  return volume / 6.0;
}

}  // namespace

TriangleMesh finishMesh(const std::filesystem::path& path, TriangleMesh mesh, bool warnings) {
  checkGeometry(path, mesh);
  // Exporters split vertices at seams (and assimp keeps every mesh's own): welded first, a surface
  // closed in fact is closed to the topology check.
  weldCoincidentPositions(mesh);
  const size_t open = boundaryEdgeCount(mesh);
  // A closed surface wound clockwise (an exporter that winds the other way; assimp turns a DirectX
  // file's clockwise faces as it mirrors its left-handed axes) encloses a negative volume: the bake would take its inside for its outside and draw nothing. Turned, with a word.
  if (open == 0 && signedVolume(mesh) < 0.0) {
    // Corners 1 and 2 of every triangle trade places, and their per-corner data with them (the
    // normals are computed below, from the turned faces).
    auto turn = [&](auto& corners) {
      if (corners.size() == 3 * mesh.triangles.size())
        for (size_t t = 0; t < mesh.triangles.size(); ++t) std::swap(corners[3 * t + 1], corners[3 * t + 2]);
    };
    for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
    turn(mesh.corner_colors);
    turn(mesh.corner_uvs);
    if (warnings) warn("boxcast: WARNING: " + path.string() + ": closed but inside out (its faces wound clockwise); turned");
  }
  if (open > 0 && warnings)
    warn("boxcast: WARNING: " + path.string() + ": open mesh (" + std::to_string(open) +
         " boundary edges); inside by the generalized winding number, its holes capped and seen through");
  computeCornerNormals(mesh);
  return mesh;
}

TriangleMesh loadMesh(const std::filesystem::path& path, bool strict) {
  std::shared_ptr<AssetScene> reading;
  return loadMesh(path, strict, reading);
}

TriangleMesh loadMesh(const std::filesystem::path& path, bool strict, std::shared_ptr<AssetScene>& reading) {
  reading.reset();
  checkFile(path);
  if (assetFormatOf(path)->reader == AssetReader::assimp) {
    reading = std::make_shared<AssetScene>(path, strict);
    return finishMesh(path, importAsset(*reading));
  }
  const std::optional<ObjCounts> obj_counts = checkBeforeOpenMesh(path);
  silenceOpenMesh();
  OmMesh om;
  RecordingImporter importer(om);
  om.request_vertex_colors();
  om.request_face_colors();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
  // Face colours from PLY only: OBJ material colours come from readObjSurface (per face, with
  // textures); OpenMesh 9's OFF reader misreads face lines that carry colours (they come out as
  // bad indices, an error here), so OFF face colours are not supported.
  if (lowerExtension(path) == ".ply") options += OpenMesh::IO::Options::FaceColor;
  const bool parsed = OpenMesh::IO::IOManager().read(path.string(), importer, options);
  // A header that claims more than the file holds is named as such, parsed or not (OpenMesh reads
  // what is there of a truncated OFF without complaint).
  const DeclaredCounts declared = declaredCounts(path);
  const size_t faces_read = importer.polygons.size() + importer.faces_with_bad_index;
  checkDeclaredLines(path, declared);
  if ((declared.vertices >= 0 &&
       static_cast<long long>(importer.vertices_read) < declared.vertices) ||
      (declared.faces >= 0 && static_cast<long long>(faces_read) < declared.faces))
    throw InputError(path, "header claims " + std::to_string(declared.vertices) + " vertices and " +
                               std::to_string(declared.faces) + " faces, the file holds " +
                               std::to_string(importer.vertices_read) + " and " +
                               std::to_string(faces_read));
  if (!parsed)
    throw InputError(path, "cannot parse as " + lowerExtension(path).substr(1) + " mesh");
  // The pre-check reads vertex lines as OpenMesh does, so the counts agree; should they ever not,
  // every later index would be shifted.
  if (obj_counts && static_cast<size_t>(obj_counts->positions) != importer.vertices_read)
    throw InputError(path, "vertex line(s) that are not three finite numbers (NaN or Inf?)");
  if (importer.faces_with_bad_index > 0)
    throw InputError(path, std::to_string(importer.faces_with_bad_index) +
                               " face(s) with a vertex index beyond the vertex count");
  // Colour comes after the geometry checks' inputs are known good; an OBJ that names a texture it
  // cannot read is an error (naming the texture), one that is missing a warning unless strict.
  const std::optional<ObjSurface> surface =
      lowerExtension(path) == ".obj" ? readObjSurface(path, strict) : std::nullopt;
  return finishMesh(path, toTriangleMesh(om, importer, options.vertex_has_color(), surface));
}

std::vector<std::filesystem::path> meshDependencies(const std::filesystem::path& path) {
  const AssetFormat* format = assetFormatOf(path);
  if (format && format->reader == AssetReader::assimp) return assetDependencies(path);
  if (lowerExtension(path) == ".obj") return objDependencies(path);
  return {};
}

}  // namespace boxcast
