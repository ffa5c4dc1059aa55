// The median every bench and statistic reports, in one place: for an empty sample (a bench given
// zero frames, a measurement that timed nothing) it is NaN, printed as such, never a read past
// the end of the vector.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace boxcast {

// The upper median (the middle one of an odd count, the higher of the two middle ones of an even
// count), so it is always one of the measured values.
inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace boxcast
