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
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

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
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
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
    const std::optional<glm::vec3> face_color =
        f < importer.face_colors.size() ? importer.face_colors[f] : std::nullopt;
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const uint32_t a = polygon[0], b = polygon[k], c = polygon[k + 1];
      if (a == b || b == c || a == c) continue;
      mesh.triangles.emplace_back(use(a), use(b), use(c));
      const size_t fan[3] = {0, k, k + 1};
      for (size_t corner : fan) {
        // A face's own colour wins over its vertices' (a file with both means faces to be flat).
        if (face_color)
          mesh.corner_colors.push_back(*face_color);
        else if (vertex_colors)
          mesh.corner_colors.push_back(vertexColor(polygon[corner]));
        else if (face_colors)
          mesh.corner_colors.push_back(glm::vec3(kDefaultAlbedo));
        else if (corners && surface->has_colour)
          mesh.corner_colors.push_back(sized ? surface->corner_colors[f][corner]
                                             : glm::vec3(kDefaultAlbedo));
        if (uvs)
          mesh.corner_uvs.push_back(sized ? surface->corner_uvs[f][corner] : glm::vec2(0.0f));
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

// ---- OBJ pre-checks
// ------------------------------------------------------------------------------ OpenMesh's OBJ
// reader trusts its input: a face corner without a vertex index trips an assert (the CI fuzz
// finding assert_obj_face_corner_without_vertex_index), an index it cannot read leaves a stale or
// uninitialised value in use, a vertex line it cannot read is skipped (shifting every later index),
// and a colour above 1 is undefined behaviour in its colour cast. So every line it acts on is
// checked first, split the way it splits them. ("l" and "p" lines it ignores: so do we.)

// Element counts so far: OBJ indices count from 1, and a negative one counts back from the latest
// element of its kind.
struct ObjCounts {
  long long positions = 0, texcoords = 0, normals = 0;
};

// An OBJ line as OpenMesh splits it: trimmed of " \t\r\n"; empty lines, comments and lines starting
// with other white space are skipped (false); the keyword is the first word.
bool splitObjLine(const std::string& line, std::string& keyword, std::string& rest) {
  const size_t first = line.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || line[first] == '#') return false;
  const size_t last = line.find_last_not_of(" \t\r\n");
  std::istringstream words(line.substr(first, last - first + 1));
  if (std::isspace(static_cast<unsigned char>(line[first])) || !(words >> keyword)) return false;
  rest.clear();  // getline leaves it as it was when nothing follows the keyword
  std::getline(words, rest);
  return true;
}

// What is wrong with one index of a face corner ("" if nothing): a whole number, not 0, that names
// an element already defined (1..count, or -count..-1 counting back).
std::string objIndexProblem(const std::string& index, long long count, const std::string& element) {
  const size_t digits = index.size() - (index[0] == '-');
  if (digits == 0 || digits > 12 ||
      index.find_first_not_of("0123456789", index[0] == '-') != std::string::npos)
    return element + " index '" + index.substr(0, 20) + "' is not a whole number";
  const long long value = std::stoll(index);
  if (value == 0) return element + " index 0 (OBJ counts from 1)";
  if (value > count || value < -count)
    return element + " index " + index + " is beyond the " + element + " count (" +
           std::to_string(count) + " so far)";
  return "";
}

// What is wrong with a face corner: "v", "v/vt", "v//vn" or "v/vt/vn" ("" if nothing).
std::string objCornerProblem(const std::string& corner, const ObjCounts& counts) {
  std::vector<std::string> parts;
  for (size_t from = 0;;) {
    const size_t slash = corner.find('/', from);
    parts.push_back(corner.substr(from, slash - from));
    if (slash == std::string::npos) break;
    from = slash + 1;
  }
  if (parts.size() > 3) return "more than three '/'-separated indices";
  if (parts[0].empty()) return "no vertex index";
  std::string problem = objIndexProblem(parts[0], counts.positions, "vertex");
  if (problem.empty() && parts.size() > 1 && !parts[1].empty())
    problem = objIndexProblem(parts[1], counts.texcoords, "texture coordinate");
  if (problem.empty() && parts.size() > 2)
    problem = parts[2].empty() ? "empty normal index"
                               : objIndexProblem(parts[2], counts.normals, "normal");
  return problem;
}

std::string objFaceProblem(const std::string& corners, const ObjCounts& counts) {
  std::istringstream words(corners);
  int n = 0;
  for (std::string corner; words >> corner; ++n)
    if (const std::string problem = objCornerProblem(corner, counts); !problem.empty())
      return "face corner '" + corner.substr(0, 40) + "': " + problem;
  // OpenMesh drops such a face without a word; nothing is dropped silently here.
  if (n < 3) return "face with " + std::to_string(n) + " corner(s), at least 3 needed";
  return "";
}

bool isUnitColour(float r, float g, float b) {
  return r >= 0.0f && r <= 1.0f && g >= 0.0f && g <= 1.0f && b >= 0.0f && b <= 1.0f;
}

// "v x y z [r g b]", read with the stream extraction OpenMesh uses, so that what passes here is
// what it reads: three finite numbers, and a colour (where one can be read) in [0, 1].
std::string objVertexProblem(const std::string& rest) {
  std::istringstream values(rest);
  float x, y, z, r, g, b;
  if (!(values >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    return "vertex is not three finite numbers (NaN or Inf?)";
  if (values >> r >> g >> b && !isUnitColour(r, g, b)) return "vertex colour outside [0, 1]";
  return "";
}

// "vc r g b" (a colour for the next vertex): OpenMesh casts it to bytes just the same.
std::string objVertexColourProblem(const std::string& rest) {
  std::istringstream values(rest);
  float r, g, b;
  if (values >> r >> g >> b && !isUnitColour(r, g, b)) return "vertex colour outside [0, 1]";
  return "";
}

// Checks every line OpenMesh's OBJ reader acts on; returns the element counts for the cross-check
// after the read.
ObjCounts checkObjLines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  ObjCounts counts;
  size_t line_number = 0;
  std::string keyword, rest;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (!splitObjLine(line, keyword, rest)) continue;
    std::string problem;
    if (keyword == "v") {
      problem = objVertexProblem(rest);
      ++counts.positions;
    } else if (keyword == "vt") {
      float u, v;
      std::istringstream values(rest);
      if (!(values >> u >> v))
        problem = "texture coordinate is not two numbers";  // OpenMesh gives up
      ++counts.texcoords;
    } else if (keyword == "vn") {
      ++counts.normals;
    } else if (keyword == "vc") {
      problem = objVertexColourProblem(rest);
    } else if (keyword == "f") {
      problem = objFaceProblem(rest, counts);
    }
    if (!problem.empty())
      throw InputError(path, "line " + std::to_string(line_number) + ": " + problem);
  }
  return counts;
}

// ---- OFF pre-checks
// ------------------------------------------------------------------------------ OpenMesh's OFF
// reader takes the first line as the header and reads the rest as a stream of numbers without ever
// checking that one was read: a count it misreads (a very long number, a '-', a '.', a comment)
// leaves it looping over a stale or huge count (the fuzz finding that hung it for more than 10 s)
// or adding faces from garbage. So the file is checked line by line first, in the layout OpenMesh
// assumes: one element per line, nothing else.

// "[ST][C][N]OFF [BINARY]": what follows each vertex's coordinates, and whether the data is binary.
struct OffHeader {
  bool texcoords = false, colours = false, normals = false, binary = false;
};

OffHeader parseOffHeader(const std::filesystem::path& path, std::string line) {
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  OffHeader header;
  size_t at = 0;
  const auto take = [&](const char* prefix) {
    const size_t n = std::strlen(prefix);
    if (line.compare(at, n, prefix) != 0) return false;
    at += n;
    return true;
  };
  header.texcoords = take("ST");
  header.colours = take("C");
  header.normals = take("N");
  if (take("4") || take("n"))
    throw InputError(path,
                     "cannot parse as off mesh: only 3-D vertices are supported (no 4OFF or nOFF)");
  if (!take("OFF"))
    throw InputError(path, "cannot parse as off mesh: the first line must be [ST][C][N]OFF");
  if (at < line.size() && (line[at] == ' ' || line[at] == '\t') &&
      line.compare(at + 1, std::string::npos, "BINARY") == 0)
    header.binary = true;
  else if (at != line.size())
    throw InputError(path,
                     "cannot parse as off mesh: the first line must hold only the OFF keyword "
                     "(the counts go on the next line)");
  return header;
}

// Non-blank lines with their numbers ('\r' stripped).
class NumberedLines {
 public:
  explicit NumberedLines(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t\r\n\v\f") != std::string::npos) return true;
    }
    return false;
  }
  size_t number() const { return number_; }

 private:
  std::istream& in_;
  size_t number_ = 1;  // the header line has been read
};

std::vector<std::string> wordsOf(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// A count or index as OFF writes it: digits only (OpenMesh reads unsigned numbers, so "-1" would
// become 4294967295), at most 12 of them.
std::optional<unsigned long long> offNumber(const std::string& word) {
  if (word.empty() || word.size() > 12 || word.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return std::stoull(word);
}

// How OpenMesh's getColorType reads what follows a vertex's coordinates: the number of
// space-separated items (trimmed; tabs do not separate), less two texture coordinates; 3 or 4 items
// are a colour, floats if the first item has a '.'. Mirrored so that the colour it will read is the
// one checked.
int offColourType(std::string rest, bool texcoords) {
  if (rest.empty()) return 0;
  const size_t first = rest.find_first_not_of(" \t\r\n\v\f");
  rest = first == std::string::npos
             ? ""
             : rest.substr(first, rest.find_last_not_of(" \t\r\n\v\f") - first + 1);
  int count = static_cast<int>(std::count(rest.begin(), rest.end(), ' ')) + !rest.empty() -
              (texcoords ? 2 : 0);
  if ((count == 3 || count == 4) && rest.substr(0, rest.find(' ')).find('.') != std::string::npos)
    count += 2;
  return count;
}

// A vertex colour OpenMesh will read from `rest`: all of it, as bytes (0..255) or as floats in
// [0, 1] (which it casts to bytes: undefined behaviour outside).
std::string offVertexColourProblem(const std::string& rest, bool texcoords) {
  const int type = offColourType(rest, texcoords);
  if (type == 0) return "";
  if (type < 3 || type > 6)
    return texcoords
               ? "expected 3 or 4 colour values and 2 texture coordinates after the coordinates"
               : "expected 3 or 4 colour values after the coordinates";
  std::istringstream values(rest);
  const int n = type == 3 || type == 5 ? 3 : 4;
  for (int c = 0; c < n; ++c) {
    if (type >= 5) {
      float value;
      if (!(values >> value) || !(value >= 0.0f && value <= 1.0f))
        return "vertex colour outside [0, 1] (or not a number)";
    } else {
      int value;
      if (!(values >> value) || value < 0 || value > 255)
        return "vertex colour outside 0..255 (or not a whole number)";
    }
  }
  return "";
}

// "x y z [nx ny nz] [colour] [u v]": finite numbers that end where a word ends (OpenMesh would
// stop inside "1.5x" and misread everything after).
std::string offVertexProblem(const std::string& line, const OffHeader& header) {
  std::istringstream values(line);
  const int numbers = header.normals ? 6 : 3;
  for (int k = 0; k < numbers; ++k) {
    float value;
    if (!(values >> value) || !std::isfinite(value) ||
        (values.peek() != EOF && !std::isspace(values.peek())))
      return header.normals ? "vertex is not six finite numbers (coordinates and normal)"
                            : "vertex is not three finite numbers (NaN or Inf?)";
  }
  if (!header.colours) return "";
  std::string rest;
  std::getline(values, rest);
  return offVertexColourProblem(rest, header.texcoords);
}

// "n i1 .. in [colour]": at least 3 vertex indices, each below the vertex count; a colour only
// where the header says faces have one (else OpenMesh takes it for the next face).
std::string offFaceProblem(const std::string& line, const OffHeader& header,
                           unsigned long long vertices) {
  const std::vector<std::string> words = wordsOf(line);
  const std::optional<unsigned long long> n = offNumber(words[0]);
  if (!n) return "face vertex count '" + words[0].substr(0, 20) + "' is not a whole number";
  if (*n < 3) return "face with " + words[0] + " vertices, at least 3 needed";
  if (words.size() - 1 < *n) return "face lists fewer than its " + words[0] + " vertex indices";
  for (size_t k = 1; k <= *n; ++k) {
    const std::optional<unsigned long long> index = offNumber(words[k]);
    if (!index) return "face vertex index '" + words[k].substr(0, 20) + "' is not a whole number";
    if (*index >= vertices)
      return "face vertex index " + words[k] + " is beyond the vertex count (" +
             std::to_string(vertices) + ")";
  }
  if (words.size() - 1 > *n && !header.colours)
    return "face lists more than its " + words[0] +
           " vertex indices (face colours need a COFF header)";
  return "";
}

void checkOffAscii(const std::filesystem::path& path, const OffHeader& header, std::istream& in) {
  NumberedLines lines(in);
  std::string line;
  const auto fail = [&](const std::string& problem) {
    throw InputError(path, "line " + std::to_string(lines.number()) + ": " + problem);
  };
  const auto nextElement = [&] {
    if (!lines.next(line)) return false;
    if (line.find_first_not_of(" \t") != std::string::npos &&
        line[line.find_first_not_of(" \t")] == '#')
      fail("comments are not supported inside OFF data");
    return true;
  };
  if (!nextElement())
    throw InputError(path, "cannot parse as off mesh: no vertex, face and edge counts");
  const std::vector<std::string> counts = wordsOf(line);
  std::optional<unsigned long long> vertices, faces;
  if (counts.size() == 3 && offNumber(counts[2]))
    vertices = offNumber(counts[0]), faces = offNumber(counts[1]);
  if (!vertices || !faces) fail("expected the vertex, face and edge counts (three whole numbers)");
  const auto claims = [&](unsigned long long found) {
    throw InputError(path, "header claims " + std::to_string(*vertices) + " vertices and " +
                               std::to_string(*faces) + " faces, the file holds only " +
                               std::to_string(found) + " element lines");
  };
  for (unsigned long long v = 0; v < *vertices; ++v) {
    if (!nextElement()) claims(v);
    if (const std::string problem = offVertexProblem(line, header); !problem.empty()) fail(problem);
  }
  for (unsigned long long f = 0; f < *faces; ++f) {
    if (!nextElement()) claims(*vertices + f);
    if (const std::string problem = offFaceProblem(line, header, *vertices); !problem.empty())
      fail(problem);
  }
}

// Binary OFF: little-endian uint32 counts, float vertices (then a normal, three int colour values
// and two texture coordinates where the header says), faces as a uint32 count and that many
// uint32 indices. Checked against the file's size so that no count makes OpenMesh loop or reserve
// beyond it.
void checkOffBinary(const std::filesystem::path& path, const OffHeader& header, std::istream& in) {
  const auto u32 = [&](uint32_t& value) {
    return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), 4));
  };
  uint32_t vertices = 0, faces = 0, edges = 0;
  if (!u32(vertices) || !u32(faces) || !u32(edges))
    throw InputError(path, "binary OFF: truncated counts");
  const size_t words_per_vertex =
      3 + (header.normals ? 3 : 0) + (header.colours ? 3 : 0) + (header.texcoords ? 2 : 0);
  const auto size = std::filesystem::file_size(path);
  if (4ull * words_per_vertex * vertices + 16ull * faces > size)
    throw InputError(path, "binary OFF header claims " + std::to_string(vertices) +
                               " vertices and " + std::to_string(faces) +
                               " faces, more than the file can hold");
  for (uint32_t v = 0; v < vertices; ++v)
    for (size_t w = 0; w < words_per_vertex; ++w) {
      float value;
      if (!in.read(reinterpret_cast<char*>(&value), 4))
        throw InputError(path, "binary OFF: truncated vertices");
      if (w < 3 && !std::isfinite(value))
        throw InputError(path, "vertex with NaN or infinite coordinates");
    }
  for (uint32_t f = 0; f < faces; ++f) {
    uint32_t n = 0;
    if (!u32(n)) throw InputError(path, "binary OFF: truncated faces");
    if (n < 3 || 4ull * n > size)
      throw InputError(path, "binary OFF: face " + std::to_string(f) + " with " +
                                 std::to_string(n) + " vertices");
    for (uint32_t k = 0; k < n; ++k) {
      uint32_t index = 0;
      if (!u32(index)) throw InputError(path, "binary OFF: truncated faces");
      if (index >= vertices)
        throw InputError(path, "binary OFF: face " + std::to_string(f) + " vertex index " +
                                   std::to_string(index) + " is beyond the vertex count (" +
                                   std::to_string(vertices) + ")");
    }
  }
}

void checkOff(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const OffHeader header = parseOffHeader(path, first);
  if (header.binary)
    checkOffBinary(path, header, in);
  else
    checkOffAscii(path, header, in);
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

// A header that claims more elements than the file has lines for (ASCII) is named as such.
void checkDeclaredLines(const std::filesystem::path& path, const DeclaredCounts& declared) {
  if (declared.data_lines >= 0 && declared.data_lines < declared.elements)
    throw InputError(path, "header claims " + std::to_string(declared.vertices) + " vertices and " +
                               std::to_string(declared.faces) + " faces, the file holds only " +
                               std::to_string(declared.data_lines) + " element lines");
}

// True when OpenMesh's stream extraction reads all of `word` as a float.
bool readsAsFloat(const std::string& word) {
  std::istringstream in(word);
  float value;
  return (in >> value) && in.get() == EOF;
}

// ---- PLY pre-checks
// ------------------------------------------------------------------------------ OpenMesh's PLY
// reader reads the header word by word and the ASCII data value by value from one stream, checking
// it for bad() but never for fail(): a word it cannot read as a number fails the stream and leaves
// it looping (over the header for ever, or over a face's 4 billion corners when
// "-9" wraps to an unsigned count); binary lists it sizes from the file. Malformed property lines
// crash it. (Fuzz findings hang_ply_header_without_end_header,
// hang_ply_format_version_not_a_number, hang_ply_face_count_negative, segv_ply_reader_can_u_read.)
// So the header is parsed here and the data walked value by value as OpenMesh will read it, before
// it is handed over.

struct PlyProperty {
  std::string name, type;  // for a list, `type` is its entries' type
  std::string count_type;  // lists only
  bool list = false;
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  bool binary = false, big_endian = false;
  std::vector<PlyElement> elements;
  size_t data_offset = 0;      // the byte after the end_header line
  size_t openmesh_offset = 0;  // where OpenMesh's reader starts reading binary data
  size_t data_line = 0;        // the number of the end_header line
};

const std::array<std::string, 16> kPlyTypes = {
    "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
    "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};

bool isPlyType(const std::string& type) {
  return std::find(kPlyTypes.begin(), kPlyTypes.end(), type) != kPlyTypes.end();
}
bool isPlyFloat(const std::string& type) {
  return type == "float" || type == "float32" || type == "double" || type == "float64";
}

size_t plyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "double" || type == "float64") return 8;
  return 4;
}

// OpenMesh starts binary data 12 bytes ("\nend_header\n", 14 with "\r\n") after the end of the last
// word it read before "end_header" (a comment's line it reads whole). Mirrored so that a header
// where that is not where the data starts can be refused instead of misread.
size_t openMeshBinaryOffset(const std::string& bytes, size_t stream_pos) {
  const bool crlf =
      stream_pos + 1 < bytes.size() && bytes[stream_pos] == '\r' && bytes[stream_pos + 1] == '\n';
  return stream_pos + (crlf ? 14 : 12);
}

// The header, checked line by line: "format TYPE VERSION" right after "ply" (OpenMesh takes those
// three words whatever they are), then only comment / obj_info / element NAME COUNT / property
// TYPE NAME / property list TYPE TYPE NAME lines with known types, element counts the file's size
// could hold, and "end_header" alone.
PlyHeader readPlyHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PlyHeader header;
  size_t at = 0;
  const auto nextLine = [&](std::string& line) {
    if (at >= bytes.size()) return false;
    const size_t end = std::min(bytes.find('\n', at), bytes.size());
    line = bytes.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  std::string line;
  nextLine(line);
  if (line != "ply")
    throw InputError(path, "cannot parse as ply mesh: the first line must be 'ply'");
  unsigned long long elements = 0;
  bool format = false;
  size_t stream_pos = 0;  // where OpenMesh's header stream stands before the word "end_header"
  for (int n = 2; n < 10000; ++n) {
    const size_t line_start = at;
    if (!nextLine(line)) break;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    const auto bad = [&] {
      throw InputError(path, "cannot parse as ply mesh: header line " + std::to_string(n) + " '" +
                                 line.substr(0, 60) + "' is not valid PLY");
    };
    if (w.empty()) bad();
    if (w[0] == "end_header") {
      if (!format || w.size() != 1) bad();
      header.data_offset = std::min(at, bytes.size());
      header.openmesh_offset = openMeshBinaryOffset(bytes, stream_pos);
      header.data_line = static_cast<size_t>(n);
      return header;
    }
    if ((n == 2) != (w[0] == "format")) bad();
    stream_pos = line_start + line.find_last_not_of(" \t\r\v\f") + 1;
    if (w[0] == "comment") {
      stream_pos = std::min(at, bytes.size());  // OpenMesh reads the rest of the line
      continue;
    }
    if (w[0] == "obj_info") {
      // OpenMesh skips only the word "obj_info" and reads the others as header words.
      for (const std::string& word : w)
        if (word == "element" || word == "property" || word == "end_header" || word == "comment" ||
            word == "format")
          bad();
      continue;
    }
    if (w[0] == "format") {
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian") ||
          !readsAsFloat(w[2]))
        bad();
      header.binary = w[1] != "ascii";
      header.big_endian = w[1] == "binary_big_endian";
      format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3 || w[2].find_first_not_of("0123456789") != std::string::npos ||
          w[2].size() > 12)
        bad();
      for (const PlyElement& e : header.elements)
        if (e.name == w[1] && (w[1] == "vertex" || w[1] == "face"))
          bad();  // OpenMesh would mix their counts
      elements += std::stoull(w[2]);
      // Every element takes at least a byte: a count the file cannot hold is a lie.
      if (elements > bytes.size())
        throw InputError(
            path, "header claims " + w[2] + " " + w[1] + " elements, more than the file can hold");
      header.elements.push_back({w[1], std::stoull(w[2]), {}});
    } else if (w[0] == "property") {
      PlyProperty property;
      property.list = w.size() == 5 && w[1] == "list" && isPlyType(w[2]) && isPlyType(w[3]);
      if (header.elements.empty() || (!property.list && (w.size() != 3 || !isPlyType(w[1])))) bad();
      property.name = w.back();
      property.type = property.list ? w[3] : w[1];
      property.count_type = property.list ? w[2] : "";
      std::vector<PlyProperty>& properties = header.elements.back().properties;
      // OpenMesh drops the face properties declared before vertex_indices, then misreads their
      // values.
      if (header.elements.back().name == "face" && !properties.empty() &&
          (property.name == "vertex_indices" || property.name == "vertex_index"))
        bad();
      properties.push_back(property);
    } else {
      bad();
    }
  }
  throw InputError(path, "cannot parse as ply mesh: the header has no 'end_header' line");
}

// The values of an ASCII PLY: whitespace-separated words, read with the extraction OpenMesh uses.
class PlyAsciiValues {
 public:
  PlyAsciiValues(const std::filesystem::path& path, size_t offset, size_t line)
      : in_(path, std::ios::binary), line_number_(line) {
    in_.seekg(static_cast<std::streamoff>(offset));
  }
  double real(const PlyProperty& property) {
    const std::string& w = word(property);
    if (!readsAsFloat(w))
      fail("value '" + w.substr(0, 20) + "' of '" + property.name + "' is not a number");
    return std::stod(w);
  }
  long long integer(const PlyProperty& property) {
    const std::string& w = word(property);
    const size_t sign = !w.empty() && w[0] == '-';
    if (w.size() == sign || w.size() > 12 ||
        w.find_first_not_of("0123456789", sign) != std::string::npos)
      fail("value '" + w.substr(0, 20) + "' of '" + property.name + "' is not a whole number");
    return std::stoll(w);
  }
  void skip(const PlyProperty& property, unsigned long long n) {
    for (unsigned long long k = 0; k < n; ++k) word(property);
  }
  [[noreturn]] void fail(const std::string& problem) {
    throw std::invalid_argument("line " + std::to_string(line_number_) + ": " + problem);
  }

 private:
  const std::string& word(const PlyProperty& property) {
    static const char* kSpace = " \t\r\n\v\f";
    for (at_ = line_.find_first_not_of(kSpace, at_); at_ == std::string::npos;
         at_ = line_.find_first_not_of(kSpace)) {
      if (!std::getline(in_, line_))
        fail("the file ends inside a value of '" + property.name + "'");
      ++line_number_;
    }
    const size_t end = std::min(line_.find_first_of(kSpace, at_), line_.size());
    word_ = line_.substr(at_, end - at_);
    at_ = end;
    return word_;
  }

  std::ifstream in_;
  std::string line_, word_;
  size_t at_ = std::string::npos;
  size_t line_number_;
};

// The values of a binary PLY, with the types OpenMesh can read at each place (it reads nothing at
// all for a type it does not expect there, and misreads everything after).
class PlyBinaryValues {
 public:
  PlyBinaryValues(const std::filesystem::path& path, size_t offset, bool big_endian)
      : big_endian_(big_endian) {
    std::ifstream in(path, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    at_ = offset;
  }
  double real(const PlyProperty& property) {
    if (!isPlyFloat(property.type))
      fail("'" + property.name + "' must be float or double, not " + property.type);
    if (plyTypeSize(property.type) == 4) {
      float value;
      read(property, &value, 4);
      return value;
    }
    double value;
    read(property, &value, 8);
    return value;
  }
  long long integer(const PlyProperty& property) { return integerOf(property, property.type); }
  long long count(const PlyProperty& property) { return integerOf(property, property.count_type); }
  void skip(const PlyProperty& property, unsigned long long n) {
    if (n > (bytes_.size() - std::min(at_, bytes_.size())) / plyTypeSize(property.type))
      fail("the file ends inside the values of '" + property.name + "'");
    at_ += n * plyTypeSize(property.type);
  }
  [[noreturn]] void fail(const std::string& problem) {
    throw std::invalid_argument("binary data at byte " + std::to_string(at_) + ": " + problem);
  }

 private:
  long long integerOf(const PlyProperty& property, const std::string& type) {
    if (isPlyFloat(type)) fail("'" + property.name + "' must be an integer type, not " + type);
    const size_t size = plyTypeSize(type);
    unsigned char raw[4] = {0, 0, 0, 0};
    read(property, raw, size);
    uint64_t value = 0;
    for (size_t k = 0; k < size; ++k) value |= uint64_t(raw[k]) << (8 * k);
    const bool is_signed = type[0] != 'u';
    if (is_signed && (value >> (8 * size - 1)))
      return static_cast<long long>(value) - (1LL << (8 * size));
    return static_cast<long long>(value);
  }
  void read(const PlyProperty& property, void* out, size_t size) {
    if (at_ + size > bytes_.size()) fail("the file ends inside a value of '" + property.name + "'");
    std::memcpy(out, bytes_.data() + at_, size);
    if (big_endian_)
      std::reverse(static_cast<unsigned char*>(out), static_cast<unsigned char*>(out) + size);
    at_ += size;
  }

  std::vector<char> bytes_;
  size_t at_ = 0;
  bool big_endian_;
};

bool isPlyColour(const std::string& name, bool vertex) {
  return name == "red" || name == "green" || name == "blue" || name == "alpha" ||
         (vertex && (name == "diffuse_red" || name == "diffuse_green" || name == "diffuse_blue"));
}

bool isPlyVertexReal(const std::string& name) {
  static const std::array<std::string, 10> kNames = {"x",  "y", "z", "nx", "ny",
                                                     "nz", "u", "s", "v",  "t"};
  return std::find(kNames.begin(), kNames.end(), name) != kNames.end();
}

// A count OpenMesh reads as unsigned: a negative one would wrap to billions.
template <typename Values>
unsigned long long plyListCount(Values& values, const PlyProperty& property) {
  long long n;
  if constexpr (std::is_same_v<Values, PlyBinaryValues>)
    n = values.count(property);
  else
    n = values.integer(property);
  if (n < 0)
    values.fail("list '" + property.name + "' has a negative entry count (" + std::to_string(n) +
                ")");
  return static_cast<unsigned long long>(n);
}

// One value (or list) of a vertex or face, as OpenMesh reads it there.
template <typename Values>
void walkPlyProperty(Values& values, const PlyElement& element, const PlyProperty& p,
                     unsigned long long vertices) {
  const bool vertex = element.name == "vertex", face = element.name == "face";
  if (face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
    const unsigned long long n = plyListCount(values, p);
    if (n < 3) values.fail("face with " + std::to_string(n) + " vertices, at least 3 needed");
    for (unsigned long long k = 0; k < n; ++k)
      if (const long long index = values.integer(p);
          index < 0 || static_cast<unsigned long long>(index) >= vertices)
        values.fail("face vertex index " + std::to_string(index) + " is beyond the vertex count (" +
                    std::to_string(vertices) + ")");
  } else if (face && p.list && p.name == "texcoord") {
    values.skip(p, plyListCount(values, p));
  } else if (p.list) {
    // OpenMesh skips a list it does not know as if it were one value.
    values.fail("list property '" + p.name + "' of element '" + element.name +
                "' is not supported");
  } else if ((vertex || face) && isPlyColour(p.name, vertex)) {
    // Float colours are scaled by 255 and cast (undefined behaviour far outside [0, 1]).
    if (p.type == "float" || p.type == "float32") {
      if (const double c = values.real(p); !(c >= 0.0 && c <= 1.0))
        values.fail("colour '" + p.name + "' outside [0, 1]");
    } else if (const long long c = values.integer(p); c < 0 || c > 255) {
      values.fail("colour '" + p.name + "' outside 0..255");
    }
  } else if (vertex && isPlyVertexReal(p.name)) {
    if (!std::isfinite(values.real(p))) values.fail("'" + p.name + "' is not a finite number");
  } else if (face && p.name == "texnumber") {
    values.integer(p);
  } else {
    values.skip(p, 1);
  }
}

// Walks the elements in header order up to the faces, where OpenMesh stops.
template <typename Values>
void walkPlyData(const PlyHeader& header, Values& values) {
  unsigned long long vertices = 0;
  for (const PlyElement& e : header.elements) vertices += e.name == "vertex" ? e.count : 0;
  for (const PlyElement& e : header.elements) {
    for (unsigned long long i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) walkPlyProperty(values, e, p, vertices);
    if (e.name == "face") return;
  }
}

void checkPly(const std::filesystem::path& path) {
  const PlyHeader header = readPlyHeader(path);
  checkDeclaredLines(
      path, declaredCounts(path));  // a short file gets that message, not one about its last value
  if (header.binary && header.openmesh_offset != header.data_offset)
    throw InputError(
        path,
        "cannot parse as ply mesh: the line before end_header must end with its last word and "
        "not be a comment (OpenMesh would read the binary data from the wrong place)");
  try {
    if (header.binary) {
      PlyBinaryValues values(path, header.data_offset, header.big_endian);
      walkPlyData(header, values);
    } else {
      PlyAsciiValues values(path, header.data_offset, header.data_line);
      walkPlyData(header, values);
    }
  } catch (const std::invalid_argument& where_and_problem) {  // the walkers' own, turned into ours
    throw InputError(path, where_and_problem.what());
  }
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
    throw InputError(path, "binary STL header claims " + std::to_string(count) +
                               " triangles, the file holds " + std::to_string((size - 84) / 50));
}

// Everything checked before OpenMesh reads the file: its readers trust their input (see the
// sections above). Returns an OBJ's element counts, for the cross-check after the read.
std::optional<ObjCounts> checkBeforeOpenMesh(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".stl") {
    checkStlSize(path);
    if (binaryStlHasNonFinite(path))
      throw InputError(path, "vertex with NaN or infinite coordinates");
  }
  if (ext == ".ply") checkPly(path);
  if (ext == ".off") checkOff(path);
  if (ext == ".obj") return checkObjLines(path);
  return std::nullopt;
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

// An edge used by one triangle only is a hole: the inside test of the bake assumes a closed
// surface.
size_t boundaryEdges(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  size_t open = 0;
  for (const auto& [edge, count] : edges) open += count == 1;
  return open;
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

TriangleMesh loadMesh(const std::filesystem::path& path) {
  checkFile(path);
  const std::optional<ObjCounts> obj_counts = checkBeforeOpenMesh(path);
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
  // cannot read is an error (naming the texture).
  const std::optional<ObjSurface> surface =
      lowerExtension(path) == ".obj" ? readObjSurface(path) : std::nullopt;
  TriangleMesh mesh = toTriangleMesh(om, importer, options.vertex_has_color(), surface);
  checkGeometry(path, mesh);
  if (const size_t open = boundaryEdges(mesh); open > 0)
    warn("boxcast: WARNING: " + path.string() + ": open mesh (" + std::to_string(open) +
         " boundary edges); inside/outside may be wrong where rays pass through the holes");
  computeCornerNormals(mesh);
  return mesh;
}

}  // namespace boxcast
