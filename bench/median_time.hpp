// Interleaved median wall times for the evaluation tools (uav_eval_middlebury, uav_eval_sgm).
#pragma once
#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace uav::bench {

/// Median wall time of each of `fns` over `runs` rounds, in milliseconds, after one warm-up
/// round; the functions take turns so that a change of machine load hits all of them alike.
inline std::vector<double> median_ms(int runs, const std::vector<std::function<void()>>& fns) {
  std::vector<std::vector<double>> t(fns.size());
  for (const auto& f : fns) f();
  for (int i = 0; i < runs; ++i)
    for (std::size_t k = 0; k < fns.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      fns[k]();
      t[k].push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  std::vector<double> med;
  for (auto& v : t) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    med.push_back(v[v.size() / 2]);
  }
  return med;
}

}  // namespace uav::bench
