// Benchmark helpers: the standard sizes, runtimes per backend, and registration.
#pragma once
#include <benchmark/benchmark.h>

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uav/runtime.hpp"

namespace uav::bench {

/// 320x240, 640x480, 752x480 (EuRoC's camera).
const std::vector<cv::Size>& standard_sizes();

/// Strict runtime of `backend` ("opencl" or "fallback"); nullptr (and the state skipped with
/// the reason) when there is no OpenCL device. Sets the label to the device name.
Runtime* runtime_for(benchmark::State& state, const std::string& backend);

/// The backend whose step `make` is building now ("opencl", "fallback", "opencv", or another
/// "opencv_..." reference: those get no runtime).
const std::string& current_backend();
std::string& current_backend_name();

/// Registers <op>/{opencl,fallback,opencv}/<WxH> for every standard size. `make` builds the
/// per-size body: given the size and a runtime (nullptr for opencv), returns the step to time.
using Step = std::function<void()>;
using MakeStep = std::function<Step(cv::Size, Runtime*)>;
void register_op(const std::string& op, MakeStep make,
                 const std::vector<std::string>& backends = {"opencl", "fallback", "opencv"},
                 const std::vector<cv::Size>& sizes = standard_sizes());

/// The machine's CPU time so far, from the first line of /proc/stat (clock ticks): all of it
/// and the part a hypervisor took for other guests (steal). nullopt where there is no such file.
struct CpuTimes {
  double total = 0, steal = 0;
};
std::optional<CpuTimes> cpu_times();

/// Sets the counter `steal_pct`: the share (%) of the machine's CPU time since `start` that the
/// hypervisor took (as top's %st). On a shared VM a run with a high share is slower for reasons
/// outside the code: compare binaries only in runs where it is low.
void report_steal(benchmark::State& state, const std::optional<CpuTimes>& start);

}  // namespace uav::bench
