// mono::clusters (the merge's density clustering, its near pairs kept as lists) against its
// definition written as plain pair loops, on random points with dense and sparse parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mono/point_clusters.hpp"

namespace uav {
namespace {

bool near(const MonoPoint& a, const MonoPoint& b, double px, double ratio) {
  const cv::Point2f d = a.pixel - b.pixel;
  const double hi = std::max(a.point.z, b.point.z), lo = std::min(a.point.z, b.point.z);
  return double(d.x * d.x + d.y * d.y) <= px * px && hi <= lo * (1.0 + ratio);
}

// The definition: core points have at least `core` near others; core pairs i < j are united
// in that order; a non-core point takes the label of its first core neighbour by index.
std::vector<int> reference(const std::vector<MonoPoint>& pts, double px, double ratio, int core) {
  const std::size_t n = pts.size();
  std::vector<int> count(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) count[i] += j != i && near(pts[i], pts[j], px, ratio);
  auto is_core = [&](std::size_t i) { return count[i] >= core; };
  std::vector<int> label = mono::groups_of_pairs(n, [&](const auto& unite) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (is_core(i) && is_core(j) && near(pts[i], pts[j], px, ratio)) unite(i, j);
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (is_core(i)) continue;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && is_core(j) && near(pts[i], pts[j], px, ratio)) {
        label[i] = label[j];
        break;
      }
  }
  return label;
}

TEST(MonoPointClusters, MatchesTheirDefinitionOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int grouped = 0, split = 0;  // cases with some points grouped, with more than one group
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<MonoPoint> pts;
    const int n = 40 + 150 * trial;  // also counts that are not a multiple of 8
    for (int i = 0; i < n; ++i) {
      // Half in three dense blobs at their own depths, half spread over the image and depths.
      const bool blob = i % 2 == 0;
      const int b = i % 3;
      const float x = blob ? 100.0f + 200.0f * b + 60.0f * u(rng) : 640.0f * u(rng);
      const float y = blob ? 150.0f + 50.0f * b + 60.0f * u(rng) : 480.0f * u(rng);
      const double z = blob ? 2.0 + 3.0 * b + 0.1 * u(rng) : 1.0 + 20.0 * u(rng);
      pts.push_back({cv::Point2f(x, y), cv::Point3d(0, 0, z), true});
    }
    for (int core : {1, 3, 6}) {
      const std::vector<int> got = mono::clusters(pts, 30.0, 0.1, core);
      const std::vector<int> want = reference(pts, 30.0, 0.1, core);
      ASSERT_EQ(got, want) << "trial " << trial << ", core " << core;
      std::vector<int> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      const long groups = long(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
      grouped += groups < n;
      split += groups > 1;
    }
  }
  EXPECT_GE(grouped, 12);  // not a trivial case: most of the 18 group points
  EXPECT_EQ(split, 18);
}

}  // namespace
}  // namespace uav
