// run_branches: two branches on two threads, exceptions carried back to the caller.
#include "util/scheduler.hpp"

#include <algorithm>
#include <exception>
#include <thread>

#include "util/parallel.hpp"

namespace uav {

void run_branches(const std::function<void()>& a, const std::function<void()>& b, bool concurrent) {
  // Each branch gets its share of the cores, so the two do not oversubscribe the machine with
  // their inner threads (on 2 cores: one thread each). Sequential runs keep the same share, so
  // the two modes do the same work with the same per-branch threads and differ only in overlap.
  const int share = std::max(1, util::thread_budget() / 2);
  if (!concurrent) {
    util::ScopedThreadBudget budget(share);
    a();
    b();
    return;
  }
  std::exception_ptr ea, eb;
  std::thread t([&] {
    try {
      util::ScopedThreadBudget budget(share);
      a();
    } catch (...) {
      ea = std::current_exception();
    }
  });
  try {
    util::ScopedThreadBudget budget(share);
    b();
  } catch (...) {
    eb = std::current_exception();
  }
  t.join();
  if (ea) std::rethrow_exception(ea);
  if (eb) std::rethrow_exception(eb);
}

}  // namespace uav
