// util::parallel_bands: bands cover the rows once, exceptions reach the caller, and a caller
// waiting for its own job's bands takes bands of a job another band posted meanwhile, and
// never those of another outer job (which could re-enter a band it is still inside).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel.hpp"

namespace uav {
namespace {

TEST(ParallelBands, EveryRowOnceAndErrorsReachTheCaller) {
  std::vector<std::atomic<int>> seen(97);
  util::parallel_bands(97, 7, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) seen[std::size_t(y)]++;
  });
  for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
  EXPECT_THROW(util::parallel_bands(4, 4,
                                    [](int y0, int) {
                                      if (y0 == 2) throw std::runtime_error("band 2");
                                    }),
               std::runtime_error);
}

// The caller's band 0 ends once band 1 has started on a worker. Band 1 posts a nested job
// whose first band (run by that worker) waits, at most 5 s, until its second band has run
// elsewhere: the outer caller, with no bands of its own left, must take it.
TEST(ParallelBands, WaitingCallerTakesANestedJobsBands) {
  if (util::parallel_threads() < 2) GTEST_SKIP() << "one thread: nothing runs beside the caller";
  std::atomic<bool> outer_started{false}, second_ran{false}, timed_out{false};
  auto wait_for = [](const std::atomic<bool>& flag) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!flag && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    return flag.load();
  };
  util::parallel_bands(2, 2, [&](int y0, int) {
    if (y0 == 0) {
      wait_for(outer_started);
      return;
    }
    outer_started = true;
    util::parallel_bands(2, 2, [&](int n0, int) {
      if (n0 == 1) {
        second_ran = true;
        return;
      }
      timed_out = !wait_for(second_ran);
    });
  });
  EXPECT_TRUE(second_ran);
  EXPECT_FALSE(timed_out) << "the nested job's second band waited for its first";
}

// Two threads each run jobs whose bands post nested jobs. A thread waiting for a nested job's
// band must never start a band of the other thread's job (or another band of its own outer
// job) meanwhile: it is still inside its outer band, whose thread-local scratch a second band
// of the same function would overwrite (a race ThreadSanitizer found in the stereo pipeline).
TEST(ParallelBands, WaitingCallerNeverReentersAnOuterBand) {
  if (util::parallel_threads() < 2) GTEST_SKIP() << "one thread: nothing runs beside the caller";
  static thread_local int inside = 0;  // outer bands this thread is in now
  std::atomic<int> reentered{0};
  auto outer_band = [&](int, int) {
    if (inside++ > 0) ++reentered;
    util::parallel_bands(
        2, 2, [](int, int) { std::this_thread::sleep_for(std::chrono::microseconds(100)); });
    --inside;
  };
  auto loop = [&] {
    for (int i = 0; i < 100; ++i) util::parallel_bands(4, 4, outer_band);
  };
  std::vector<std::thread> others;
  for (int t = 0; t < 3; ++t) others.emplace_back(loop);
  loop();
  for (auto& t : others) t.join();
  EXPECT_EQ(reentered.load(), 0) << "a waiting caller ran an outer band inside another";
}

}  // namespace
}  // namespace uav
