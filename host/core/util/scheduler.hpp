// Runs independent branches of a pipeline concurrently and joins them.
#pragma once
#include <functional>
#include <vector>

namespace uav {

/// Runs `tasks` on two runners, a new thread and the calling thread (on OpenCL each op call
/// takes its own command queue, so the runners also overlap on the device). Each runner
/// takes the next task not yet started, in the order given (put the longest first), and
/// works under a util::ScopedThreadBudget of a util::SharedThreadBudget: half the cores
/// while both run (so their CPU ops run single-threaded on a 2-core machine instead of
/// fighting over it), all of them for the CPU ops the last runner starts once the other has
/// no task left. Every task runs, also after another has thrown; then the exception of the
/// earliest task that threw is rethrown. With `concurrent` false runs the tasks in order on
/// the calling thread under half the budget throughout (the same work with the same threads per
/// task, so concurrent / sequential measures the overlap and the hand-over of threads).
void run_tasks(const std::vector<std::function<void()>>& tasks, bool concurrent);

/// run_tasks({a, b}, concurrent): two branches.
void run_branches(const std::function<void()>& a, const std::function<void()>& b, bool concurrent);

}  // namespace uav
