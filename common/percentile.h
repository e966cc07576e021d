// Nearest-rank percentiles of timing samples: the one definition the plant's loop statistics and
// the benchmark's OS and middleware floors share, so that their figures compare.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace armloop {

// The nearest-rank p-quantile (0 < p <= 1; 1 is the maximum) of [first, last), 0 if empty.
// Copies into `scratch` (no allocation when its capacity suffices) and partially sorts it.
inline double nearest_rank(const double* first, const double* last, double p,
                           std::vector<double>& scratch) {
  if (first >= last) return 0.0;
  scratch.assign(first, last);
  const auto n = scratch.size();
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(n)));
  const auto nth = scratch.begin() +
                   static_cast<std::ptrdiff_t>(std::min(std::max<std::size_t>(rank, 1), n) - 1);
  std::nth_element(scratch.begin(), nth, scratch.end());
  return *nth;
}

}  // namespace armloop
