// Benchmark helpers: the standard sizes, runtimes per backend, and registration.
#pragma once
#include <benchmark/benchmark.h>

#include <functional>
#include <opencv2/core.hpp>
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

}  // namespace uav::bench
