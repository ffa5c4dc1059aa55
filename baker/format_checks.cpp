// What the format pre-checks share: the extension that picks them, the element counts a header
// declares (PLY and ASCII OFF) against the lines the file holds, and the dispatch by format.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "baker/format_checks.h"
#include "core/input_error.h"

namespace boxcast {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

long long countDataLines(std::istream& in) {
  long long lines = 0;
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(" \t\r");
    lines += start != std::string::npos && line[start] != '#';
  }
  return lines;
}

}  // namespace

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

void checkDeclaredLines(const std::filesystem::path& path, const DeclaredCounts& declared) {
  if (declared.data_lines >= 0 && declared.data_lines < declared.elements)
    throw InputError(path, "header claims " + std::to_string(declared.vertices) + " vertices and " +
                               std::to_string(declared.faces) + " faces, the file holds only " +
                               std::to_string(declared.data_lines) + " element lines");
}

std::optional<ObjCounts> checkBeforeOpenMesh(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".stl") checkStl(path);
  if (ext == ".ply") checkPly(path);
  if (ext == ".off") checkOff(path);
  if (ext == ".obj") return checkObjLines(path);
  return std::nullopt;
}

}  // namespace boxcast
