// Benchmark helpers (see bench_support.hpp).
#include "bench_support.hpp"

#include <fstream>
#include <memory>
#include <sstream>

#include "support/test_support.hpp"

namespace uav::bench {

std::string& current_backend_name() {
  static std::string name;
  return name;
}

const std::string& current_backend() {
  return current_backend_name();
}

const std::vector<cv::Size>& standard_sizes() {
  static const std::vector<cv::Size> s{{320, 240}, {640, 480}, {752, 480}};
  return s;
}

Runtime* runtime_for(benchmark::State& state, const std::string& backend) {
  if (backend.rfind("fallback", 0) == 0) {
    state.SetLabel("CPU fallback");
    return &testkit::fallback_runtime();
  }
  std::string why;
  Runtime* rt = testkit::opencl_runtime(&why);
  if (!rt) {
    state.SkipWithError(("no OpenCL device: " + why).c_str());
    return nullptr;
  }
  state.SetLabel(rt->device_name());
  return rt;
}

std::optional<CpuTimes> cpu_times() {
  std::ifstream in("/proc/stat");
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind("cpu ", 0) != 0) return std::nullopt;
  std::istringstream fields(line.substr(4));
  // user nice system idle iowait irq softirq steal (guest times are inside user and nice)
  CpuTimes t;
  double v = 0;
  for (int i = 0; i < 8 && fields >> v; ++i) {
    t.total += v;
    if (i == 7) t.steal = v;
  }
  return t;
}

void report_steal(benchmark::State& state, const std::optional<CpuTimes>& start) {
  const std::optional<CpuTimes> end = cpu_times();
  if (!start || !end || end->total <= start->total) return;
  state.counters["steal_pct"] = 100 * (end->steal - start->steal) / (end->total - start->total);
}

void register_op(const std::string& op, MakeStep make, const std::vector<std::string>& backends,
                 const std::vector<cv::Size>& sizes) {
  for (const auto& b : backends)
    for (const auto& s : sizes) {
      const std::string name =
          op + "/" + b + "/" + std::to_string(s.width) + "x" + std::to_string(s.height);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [b, s, make](benchmark::State& state) {
                                     Runtime* rt = nullptr;
                                     current_backend_name() = b;
                                     if (b.rfind("opencv", 0) != 0) {
                                       rt = runtime_for(state, b);
                                       if (!rt) return;
                                     } else {
                                       state.SetLabel("OpenCV " CV_VERSION);
                                     }
                                     Step step = make(s, rt);
                                     step();  // warm-up: builds OpenCL programs, allocates
                                     const std::optional<CpuTimes> start = cpu_times();
                                     for (auto _ : state) step();
                                     report_steal(state, start);
                                     state.SetItemsProcessed(state.iterations() * s.area());
                                   })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
}

}  // namespace uav::bench
