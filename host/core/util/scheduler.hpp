// Runs independent branches of a pipeline concurrently and joins them.
#pragma once
#include <functional>

namespace uav {

/// Runs `a` on a new thread and `b` on the calling thread (so two branches use two cores; on
/// OpenCL each op call takes its own command queue, so the branches also overlap on the
/// device), each under a util::ScopedThreadBudget of half the cores (so their CPU ops run
/// single-threaded on a 2-core machine instead of fighting over it), waits for both, and rethrows
/// the first exception (a's first). With `concurrent` false runs a then b on the calling
/// thread under the same per-branch budget (the same work with the same threads per branch,
/// so concurrent / sequential measures the overlap alone).
void run_branches(const std::function<void()>& a, const std::function<void()>& b, bool concurrent);

}  // namespace uav
