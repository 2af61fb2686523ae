// grid_candidates: points sorted by cell key, the 3 x 3 cells around each point looked up by
// binary search.
#include "mono/pixel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace uav::mono {

std::vector<std::vector<int>> grid_candidates(const std::vector<cv::Point2f>& px, double radius) {
  const double cell = radius + 1;
  const std::size_t n = px.size();
  std::vector<std::vector<int>> out(n);
  // Cell coordinates, offset to stay positive; points far outside any image (beyond +-2^30
  // cells) or not finite are left out.
  constexpr double kLimit = double(1 << 30);
  std::vector<std::pair<std::int64_t, int>> keyed;
  std::vector<std::int64_t> cx(n), cy(n);
  std::vector<char> placed(n, 0);
  auto key = [](std::int64_t x, std::int64_t y) { return (y << 32) | x; };
  for (std::size_t i = 0; i < n; ++i) {
    const double gx = std::floor(double(px[i].x) / cell), gy = std::floor(double(px[i].y) / cell);
    if (!(std::abs(gx) < kLimit && std::abs(gy) < kLimit)) continue;
    cx[i] = std::int64_t(gx) + (1 << 30);
    cy[i] = std::int64_t(gy) + (1 << 30);
    placed[i] = 1;
    keyed.emplace_back(key(cx[i], cy[i]), int(i));
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (!placed[i]) continue;
    std::vector<int>& c = out[i];
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const std::int64_t k = key(cx[i] + dx, cy[i] + dy);
        auto it = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(k, -1));
        for (; it != keyed.end() && it->first == k; ++it)
          if (it->second != int(i)) c.push_back(it->second);
      }
    std::sort(c.begin(), c.end());
  }
  return out;
}

}  // namespace uav::mono
