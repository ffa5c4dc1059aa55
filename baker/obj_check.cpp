// OBJ pre-checks. OpenMesh's OBJ reader trusts its input: a face corner without a vertex index
// trips an assert (the CI fuzz finding assert_obj_face_corner_without_vertex_index), an index it
// cannot read leaves a stale or uninitialised value in use, a vertex line it cannot read is skipped
// (shifting every later index), and a colour above 1 is undefined behaviour in its colour cast. So
// every line it acts on is checked first, split the way it splits them. ("l" and "p" lines it
// ignores: so do we.)
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "baker/format_checks.h"
#include "core/input_error.h"

namespace boxcast {
namespace {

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

}  // namespace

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

}  // namespace boxcast
