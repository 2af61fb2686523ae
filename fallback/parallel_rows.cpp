// parallel_rows: contiguous row bands on std::threads (see parallel_rows.hpp).
#include "parallel_rows.hpp"

#include "util/parallel.hpp"

#include <algorithm>
#include <thread>
#include <vector>

namespace uav::fallback {

namespace {
constexpr double kWorkPerThread = 1e6;
}

void parallel_rows(int rows, double work, const std::function<void(int, int)>& fn) {
  const int hw = util::thread_budget();
  const int n = std::clamp(int(work / kWorkPerThread), 1, std::min(hw, std::max(rows, 1)));
  if (n == 1) {
    fn(0, rows);
    return;
  }
  std::vector<std::thread> threads;
  threads.reserve(n - 1);
  for (int t = 1; t < n; ++t)
    threads.emplace_back([&fn, rows, n, t] { fn(rows * t / n, rows * (t + 1) / n); });
  fn(0, rows / n);
  for (auto& th : threads) th.join();
}

}  // namespace uav::fallback
