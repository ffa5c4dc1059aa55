// PLY pre-checks. OpenMesh's PLY reader reads the header word by word and the ASCII data value by
// value from one stream, checking it for bad() but never for fail(): a word it cannot read as a
// number fails the stream and leaves it looping (over the header for ever, or over a face's 4
// billion corners when "-9" wraps to an unsigned count); binary lists it sizes from the file.
// Malformed property lines crash it. (Fuzz findings hang_ply_header_without_end_header,
// hang_ply_format_version_not_a_number, hang_ply_face_count_negative, segv_ply_reader_can_u_read.)
// So the header is parsed here and the data walked value by value as OpenMesh will read it, before
// it is handed over.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "baker/format_checks.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

// True when OpenMesh's stream extraction reads all of `word` as a float.
bool readsAsFloat(const std::string& word) {
  std::istringstream in(word);
  float value;
  return (in >> value) && in.get() == EOF;
}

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

}  // namespace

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

}  // namespace boxcast
