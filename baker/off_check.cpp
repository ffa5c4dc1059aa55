// OFF pre-checks. OpenMesh's OFF reader takes the first line as the header and reads the rest as a
// stream of numbers without ever checking that one was read: a count it misreads (a very long
// number, a '-', a '.', a comment) leaves it looping over a stale or huge count (the fuzz finding
// that hung it for more than 10 s) or adding faces from garbage. So the file is checked line by
// line first, in the layout OpenMesh assumes: one element per line, nothing else.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "baker/format_checks.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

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

}  // namespace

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

}  // namespace boxcast
