#include "core/coverage.h"

#include "core/contract.h"

namespace boxcast {
namespace {

bool interior(const std::vector<uint8_t>& mask, int x, int y, int w, int h) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h || !mask[size_t(ny) * size_t(w) + size_t(nx)]) return false;
    }
  return true;
}

}  // namespace

std::vector<uint8_t> sharedInterior(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int w, int h) {
  BC_REQUIRE(a.size() == size_t(w) * size_t(h) && b.size() == a.size());
  std::vector<uint8_t> out(a.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[size_t(y) * size_t(w) + size_t(x)] = interior(a, x, y, w, h) && interior(b, x, y, w, h);
  return out;
}

CoverageDiff coverageDiff(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& test, int w, int h) {
  BC_REQUIRE(truth.size() == size_t(w) * size_t(h) && test.size() == truth.size());
  CoverageDiff d;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * size_t(w) + size_t(x);
      if (truth[p] && !test[p] && interior(truth, x, y, w, h)) ++d.holes;
      if (test[p] && !truth[p] && interior(test, x, y, w, h)) ++d.phantoms;
    }
  return d;
}

}  // namespace boxcast
