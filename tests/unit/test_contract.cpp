// Preconditions stay checked in Release (core/contract.h): a broken one throws, naming itself,
// instead of reading past a buffer.
#include "core/contract.h"
#include "core/coverage.h"

#include <gtest/gtest.h>

namespace boxcast {
namespace {

TEST(Contract, ABrokenPreconditionThrowsNamingItsConditionAndPlace) {
  const std::vector<uint8_t> four(4, 1), three(3, 1);
  try {
    sharedInterior(four, three, 2, 2);  // 2 x 2 pixels, but the second mask has 3
    FAIL() << "a mask of the wrong size was read";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("core/coverage.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("precondition failed: a.size() == size_t(w) * size_t(h)"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(sharedInterior(four, four, 2, 2));
}

}  // namespace
}  // namespace boxcast
