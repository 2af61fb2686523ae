// run_tasks: tasks claimed in order by two runners that hand their threads over as they end.
#include "util/scheduler.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "util/parallel.hpp"

namespace uav {

void run_tasks(const std::vector<std::function<void()>>& tasks, bool concurrent) {
  const int total = util::thread_budget();
  std::vector<std::exception_ptr> errors(tasks.size());
  auto run = [&](std::size_t i) {
    try {
      tasks[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  if (!concurrent || tasks.size() < 2) {
    // A runner's share throughout: the two modes do the same work with the same threads per
    // task.
    util::ScopedThreadBudget budget(std::max(1, total / 2));
    for (std::size_t i = 0; i < tasks.size(); ++i) run(i);
  } else {
    util::SharedThreadBudget shared(total, 2);
    std::atomic<std::size_t> next{0};
    auto runner = [&] {
      {
        util::ScopedThreadBudget budget(shared);
        for (std::size_t i = next++; i < tasks.size(); i = next++) run(i);
      }
      shared.leave();
    };
    std::thread t(runner);
    runner();
    t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void run_branches(const std::function<void()>& a, const std::function<void()>& b, bool concurrent) {
  run_tasks({a, b}, concurrent);
}

}  // namespace uav
