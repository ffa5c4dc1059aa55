#include "cli_common.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/input_error.h"

namespace boxcast::cli {

glm::vec3 parseVec3(const std::string& flag, const std::string& text) {
  glm::vec3 v;
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  in >> v.x >> comma1 >> v.y >> comma2 >> v.z;
  if (!in || comma1 != ',' || comma2 != ',' || !(in >> std::ws).eof() || !std::isfinite(v.x) ||
      !std::isfinite(v.y) || !std::isfinite(v.z))
    throw InputError(flag, "expected three numbers X,Y,Z, got '" + text + "'");
  return v;
}

std::string buildFolder() {
  std::error_code ec;
  auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().parent_path().string();  // build/tools/boxcast -> build/
}

}  // namespace boxcast::cli
