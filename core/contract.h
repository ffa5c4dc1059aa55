// Preconditions that stay checked in every build type. A broken one is a bug in the caller, not
// bad input (that is InputError's), so it throws std::logic_error: the command exits 1 with the
// condition and its place, instead of reading or writing past a buffer as it would once a Release
// build had compiled an assert away.
#pragma once

#include <stdexcept>
#include <string>

namespace boxcast {

[[noreturn]] inline void contractFailed(const char* condition, const char* file, int line) {
  throw std::logic_error(std::string(file) + ":" + std::to_string(line) + ": precondition failed: " + condition);
}

}  // namespace boxcast

#define BC_REQUIRE(condition) \
  ((condition) ? void(0) : ::boxcast::contractFailed(#condition, __FILE__, __LINE__))
