// Runtime::Impl - the state behind uav::Runtime (internal to the library).
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "uav/runtime.hpp"

#ifdef UAV_HAVE_OPENCL
#include "cl/device_context.hpp"
#endif

namespace uav {

struct Runtime::Impl {
  Backend backend = Backend::Fallback;
  bool strict = false;
  bool sync = false;
  std::string device_name = "CPU fallback";
  std::string platform_name;
  std::string reason;
  FaultInjection faults;
  /// The kernel and SIMD variants the environment forces (read once, when the Runtime is
  /// made): UAV_SAD_LAYOUT ("bands", "columns"), UAV_MATCH_VARIANT ("tiled", "vector"),
  /// UAV_MATCH_SIMD=baseline. Empty / false: each op's own choice.
  std::string sad_layout, match_variant;
  bool match_simd_baseline = false;
  /// "GPU" or "CPU" (UAV_OPENCL_PROFILE / RuntimeOptions::opencl_profile): the device type
  /// every kernel is configured for. Empty: the device's own type.
  std::string kernel_profile;

  std::atomic<std::uint64_t> opencl_ops{0};
  std::atomic<std::uint64_t> fallback_ops{0};
  std::atomic<std::uint64_t> programs_built{0};
  std::atomic<std::uint64_t> program_build_failures{0};
  std::atomic<std::uint64_t> queues_dropped{0};
  std::atomic<std::uint64_t> build_us{0};

  std::mutex log_mutex;
  std::set<std::string> warned;
  std::function<void(const std::string&)> log;

  void emit(const std::string& message);

#ifdef UAV_HAVE_OPENCL
  std::shared_ptr<cl_detail::DeviceContext> cl;
#endif
};

}  // namespace uav
