#include "cli_common.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/input_error.h"
#include "runtime/vk_check.h"
#include "runtime/vk_context.h"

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

int exitStatusOf(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e)) return 2;
  if (dynamic_cast<const VulkanError*>(&e)) return 3;
  return 1;
}

std::string errorLine(const std::exception& e) {
  return std::string("boxcast: ") + (dynamic_cast<const VulkanError*>(&e) ? "Vulkan: " : "") + e.what();
}

int worseExitStatus(int a, int b) {
  auto rank = [](int status) { return status == 0 ? 0 : status == 2 ? 1 : status == 1 ? 2 : 3; };
  return rank(a) >= rank(b) ? a : b;
}

std::string buildFolder() {
  std::error_code ec;
  auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().parent_path().string();  // build/tools/boxcast -> build/
}

}  // namespace boxcast::cli
