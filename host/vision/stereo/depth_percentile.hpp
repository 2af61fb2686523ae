// The q-quantile of a set of depths by partial sort: the band obstacles' statistics and the
// edge surfaces' verdict read the same index rule.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace uav::stereo {

/// Index of the q-quantile among n sorted values (nearest rank, q in [0, 1]; n > 0).
inline std::size_t percentile_index(std::size_t n, double q) {
  return std::min(n - 1, std::size_t(q * double(n - 1) + 0.5));
}

/// The q-quantile of `v` (0 when empty); `v` is reordered, partitioned at that index.
inline double percentile(std::vector<float>& v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = percentile_index(v.size(), q);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

}  // namespace uav::stereo
