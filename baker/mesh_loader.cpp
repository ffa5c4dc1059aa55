// Mesh loading through OpenMesh, with the checks that keep bad input from reaching the baker: every
// problem becomes one InputError line naming the file.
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
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <vector>
#include <cstdlib>
#include <sstream>
#include <map>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "baker/obj_materials.h"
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
  // face handle just added; recorded per polygon, since OpenMesh's faces may differ from the file's.
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec3uc& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]) / 255.0f);
  }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec4uc& c) override {
    record(face, glm::vec3(c[0], c[1], c[2]) / 255.0f);
  }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec3f& c) override { record(face, glm::vec3(c[0], c[1], c[2])); }
  void set_color(OpenMesh::FaceHandle face, const OpenMesh::Vec4f& c) override { record(face, glm::vec3(c[0], c[1], c[2])); }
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
// Colour rides along: OpenMesh's vertex colours (PLY, OFF, OBJ "v x y z r g b") and, for OBJ, the
// per-corner material colours and uvs of `surface` (same polygon order as the importer's).
TriangleMesh toTriangleMesh(const OmMesh& om, const RecordingImporter& importer, bool vertex_colors,
                            const std::optional<ObjSurface>& surface) {
  TriangleMesh mesh;
  const bool corners = surface && surface->corner_colors.size() == importer.polygons.size();
  const bool uvs = corners && surface->texture;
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
    const bool sized = corners && surface->corner_colors[f].size() == polygon.size();
    const std::optional<glm::vec3> face_color = f < importer.face_colors.size() ? importer.face_colors[f] : std::nullopt;
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const uint32_t a = polygon[0], b = polygon[k], c = polygon[k + 1];
      if (a == b || b == c || a == c) continue;
      mesh.triangles.emplace_back(use(a), use(b), use(c));
      const size_t fan[3] = {0, k, k + 1};
      for (size_t corner : fan) {
        // A face's own colour wins over its vertices' (a file with both means faces to be flat).
        if (face_color) mesh.corner_colors.push_back(*face_color);
        else if (vertex_colors) mesh.corner_colors.push_back(vertexColor(polygon[corner]));
        else if (face_colors) mesh.corner_colors.push_back(glm::vec3(kDefaultAlbedo));
        else if (corners && surface->has_colour) mesh.corner_colors.push_back(sized ? surface->corner_colors[f][corner] : glm::vec3(kDefaultAlbedo));
        if (uvs) mesh.corner_uvs.push_back(sized ? surface->corner_uvs[f][corner] : glm::vec2(0.0f));
      }
    }
  }
  if (uvs) mesh.albedo_texture = surface->texture;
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

// OBJ vertex colours ("v x y z r g b") must lie in [0,1]: OpenMesh scales them by 255 into a byte,
// and a larger value is undefined behaviour inside it (found by the mesh-loader fuzzer).
void checkObjVertexColours(const std::filesystem::path& path) {
  std::ifstream in(path);
  size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || (line.compare(start, 2, "v ") != 0 && line.compare(start, 2, "v\t") != 0))
      continue;
    std::istringstream fields(line.substr(start + 2));
    std::vector<double> values;
    for (std::string field; fields >> field;) {
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (end == field.c_str()) break;
      values.push_back(v);
    }
    if (values.size() < 6) continue;
    for (size_t c = 3; c < 6; ++c)
      if (!(values[c] >= 0.0 && values[c] <= 1.0))
        throw InputError(path, "line " + std::to_string(line_number) +
                                   ": vertex colour outside [0, 1]");
  }
}

// Element counts a file's header declares (PLY "element NAME N", OFF's "V F E" line), and for
// ASCII files the data lines that follow (one element per line). OpenMesh's OFF reader keeps
// "reading" faces past the end of a truncated file, so the lines are counted here. -1: unknown
// (no header, binary data, or unreadable).
struct DeclaredCounts {
  long long vertices = -1, faces = -1;
  long long elements = -1;    // all elements the header declares
  long long data_lines = -1;  // non-empty lines after the header (ASCII only)
};

long long countDataLines(std::istream& in) {
  long long lines = 0;
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(" \t\r");
    lines += start != std::string::npos && line[start] != '#';
  }
  return lines;
}

DeclaredCounts declaredCounts(const std::filesystem::path& path) {
  DeclaredCounts counts;
  std::ifstream in(path, std::ios::binary);
  const std::string ext = lowerExtension(path);
  std::string line;
  if (ext == ".ply") {
    bool ascii = false;
    long long elements = 0;
    for (int n = 0; n < 1000 && std::getline(in, line) && line.rfind("end_header", 0) != 0; ++n) {
      ascii |= line.rfind("format ascii", 0) == 0;
      char element[32];
      long long count = 0;
      if (std::sscanf(line.c_str(), "element %31s %lld", element, &count) != 2) continue;
      count = std::clamp(count, 0LL, 1LL << 40);  // no overflow below; no file holds more
      elements += count;
      if (std::strcmp(element, "vertex") == 0) counts.vertices = count;
      if (std::strcmp(element, "face") == 0) counts.faces = count;
    }
    counts.elements = elements;
    if (ascii) counts.data_lines = countDataLines(in);
  } else if (ext == ".off") {
    // "[ST][C][N][4][n]OFF", then V F E (comments after '#'); binary OFF is left to OpenMesh.
    std::vector<long long> numbers;
    bool keyword = false;
    for (int n = 0; n < 1000 && numbers.size() < 2 && std::getline(in, line); ++n) {
      std::istringstream words(line.substr(0, line.find('#')));
      for (std::string word; numbers.size() < 3 && words >> word;) {
        if (!keyword && word.find("OFF") != std::string::npos) {
          keyword = true;
          continue;
        }
        if (word == "BINARY") return counts;
        char* end = nullptr;
        const long long value = std::strtoll(word.c_str(), &end, 10);
        if (*end != '\0') return counts;
        // Clamped so that adding counts cannot overflow; no file holds 2^40 elements anyway.
        numbers.push_back(std::clamp(value, 0LL, 1LL << 40));
      }
    }
    if (numbers.size() < 2) return counts;
    counts.vertices = numbers[0], counts.faces = numbers[1];
    counts.elements = numbers[0] + numbers[1];
    counts.data_lines = countDataLines(in);
  }
  return counts;
}

// OpenMesh's PLY reader loops forever on a header that never reaches "end_header" and crashes on
// malformed property lines (fuzz findings hang_ply_header_without_end_header and
// segv_ply_reader_can_u_read), so the header is checked line by line before it is handed over:
// only format / comment / obj_info / element NAME COUNT / property TYPE NAME / property list
// TYPE TYPE NAME lines with known types, and element counts the file's size could hold.
void checkPlyHeader(const std::filesystem::path& path) {
  static const std::array<std::string, 16> kTypes = {"char",  "uchar", "short",  "ushort", "int",   "uint",
                                                     "float", "double", "int8",  "uint8",  "int16", "uint16",
                                                     "int32", "uint32", "float32", "float64"};
  const auto known = [](const std::string& type) { return std::find(kTypes.begin(), kTypes.end(), type) != kTypes.end(); };
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ply") throw InputError(path, "cannot parse as ply mesh: the first line must be 'ply'");
  const auto size = std::filesystem::file_size(path);
  unsigned long long elements = 0;
  bool in_element = false, format = false;
  for (int n = 2; n < 10000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    const auto bad = [&] {
      throw InputError(path, "cannot parse as ply mesh: header line " + std::to_string(n) + " '" +
                                 line.substr(0, 60) + "' is not valid PLY");
    };
    if (w.empty()) bad();
    if (w[0] == "end_header") {
      if (!format) bad();
      return;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")) bad();
      format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3 || w[2].find_first_not_of("0123456789") != std::string::npos || w[2].size() > 12) bad();
      elements += std::stoull(w[2]);
      // Every element takes at least a byte: a count the file cannot hold is a lie.
      if (elements > size) throw InputError(path, "header claims " + w[2] + " " + w[1] + " elements, more than the file can hold");
      in_element = true;
    } else if (w[0] == "property") {
      const bool list = w.size() == 5 && w[1] == "list" && known(w[2]) && known(w[3]);
      if (!in_element || (!list && (w.size() != 3 || !known(w[1])))) bad();
    } else {
      bad();
    }
  }
  throw InputError(path, "cannot parse as ply mesh: the header has no 'end_header' line");
}

// A binary STL states its triangle count; a file shorter than it says is truncated (OpenMesh
// would read what is there, or fall back to ASCII and fail with no word on why).
void checkStlSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header) || std::string(header, 5) == "solid") return;
  uint32_t count;
  std::memcpy(&count, header + 80, 4);
  const auto size = std::filesystem::file_size(path);
  if (size < 84 + 50ull * count)
    throw InputError(path, "binary STL header claims " + std::to_string(count) + " triangles, the file holds " +
                               std::to_string((size - 84) / 50));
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

// An edge used by one triangle only is a hole: the inside test of the bake assumes a closed surface.
size_t boundaryEdges(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  size_t open = 0;
  for (const auto& [edge, count] : edges) open += count == 1;
  return open;
}

std::function<void(const std::string&)>& warningHandler() {
  static std::function<void(const std::string&)> handler;
  return handler;
}

void warn(const std::string& line) {
  if (warningHandler()) warningHandler()(line);
  else std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace

void setMeshWarningHandler(std::function<void(const std::string&)> handler) { warningHandler() = std::move(handler); }

TriangleMesh loadMesh(const std::filesystem::path& path) {
  checkFile(path);
  if (lowerExtension(path) == ".stl") checkStlSize(path);
  if (lowerExtension(path) == ".ply") checkPlyHeader(path);
  if (lowerExtension(path) == ".stl" && binaryStlHasNonFinite(path))
    throw InputError(path, "vertex with NaN or infinite coordinates");
  silenceOpenMesh();
  OmMesh om;
  RecordingImporter importer(om);
  om.request_vertex_colors();
  om.request_face_colors();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
  // Face colours from PLY only: OBJ material colours come from readObjSurface (per corner, with
  // textures); OpenMesh 9's OFF reader misreads face lines that carry colours (they come out as
  // bad indices, an error here), so OFF face colours are not supported.
  if (lowerExtension(path) == ".ply") options += OpenMesh::IO::Options::FaceColor;
  if (lowerExtension(path) == ".obj") checkObjVertexColours(path);
  const bool parsed = OpenMesh::IO::IOManager().read(path.string(), importer, options);
  // A header that claims more than the file holds is named as such, parsed or not (OpenMesh reads
  // what is there of a truncated OFF without complaint).
  const DeclaredCounts declared = declaredCounts(path);
  const size_t faces_read = importer.polygons.size() + importer.faces_with_bad_index;
  if (declared.data_lines >= 0 && declared.data_lines < declared.elements)
    throw InputError(path, "header claims " + std::to_string(declared.vertices) + " vertices and " +
                               std::to_string(declared.faces) + " faces, the file holds only " +
                               std::to_string(declared.data_lines) + " element lines");
  if ((declared.vertices >= 0 && static_cast<long long>(importer.vertices_read) < declared.vertices) ||
      (declared.faces >= 0 && static_cast<long long>(faces_read) < declared.faces))
    throw InputError(path, "header claims " + std::to_string(declared.vertices) + " vertices and " +
                               std::to_string(declared.faces) + " faces, the file holds " +
                               std::to_string(importer.vertices_read) + " and " + std::to_string(faces_read));
  if (!parsed) throw InputError(path, "cannot parse as " + lowerExtension(path).substr(1) + " mesh");
  // OpenMesh's OBJ reader skips a "v" line it cannot parse ("v nan 0 0"), which would shift every
  // later index; catch that here so the message names the real problem.
  if (lowerExtension(path) == ".obj" && countObjVertexLines(path) != importer.vertices_read)
    throw InputError(path, "vertex line(s) that are not three finite numbers (NaN or Inf?)");
  if (importer.faces_with_bad_index > 0)
    throw InputError(path, std::to_string(importer.faces_with_bad_index) +
                               " face(s) with a vertex index beyond the vertex count");
  // Colour comes after the geometry checks' inputs are known good; an OBJ that names a texture it
  // cannot read is an error (naming the texture).
  const std::optional<ObjSurface> surface = lowerExtension(path) == ".obj" ? readObjSurface(path) : std::nullopt;
  TriangleMesh mesh = toTriangleMesh(om, importer, options.vertex_has_color(), surface);
  checkGeometry(path, mesh);
  if (const size_t open = boundaryEdges(mesh); open > 0)
    warn("boxcast: WARNING: " + path.string() + ": open mesh (" + std::to_string(open) +
         " boundary edges); inside/outside may be wrong where rays pass through the holes");
  computeCornerNormals(mesh);
  return mesh;
}

}  // namespace boxcast
