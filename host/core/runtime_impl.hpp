// Runtime::Impl - the state behind uav::Runtime, and what the operations (ops/, cl/) and the
// tests reach of it: detail::RuntimeAccess, note_fallback / note_opencl, the fault hooks.
// Internal to the library; the targets that may include it get UAV_HAVE_OPENCL with it.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "uav/error.hpp"
#include "uav/runtime.hpp"

#ifdef UAV_HAVE_OPENCL
#include "cl/device_context.hpp"
#endif

namespace uav {

namespace detail {

/// Test hooks that make the OpenCL layer fail on purpose (tests/test_device_faults.cpp).
struct FaultInjection {
  std::string extra_build_options;  ///< appended to every program build (e.g. "-DBROKEN=(")
  bool fail_enqueue = false;        ///< every kernel enqueue fails with CL_OUT_OF_RESOURCES
};

}  // namespace detail

struct Runtime::Impl {
  Backend backend = Backend::Fallback;
  bool strict = false;
  bool sync = false;
  std::string device_name = "CPU fallback";
  std::string platform_name;
  std::string reason;
  detail::FaultInjection faults;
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

namespace detail {

struct RuntimeAccess {
  static Runtime::Impl& impl(const Runtime& rt) noexcept { return *rt.impl_; }
};

/// An operation is about to run on the fallback. A strict OpenCL runtime throws
/// Error{Unsupported} naming the operation instead.
inline void note_fallback(Runtime& rt, const char* op,
                          const std::string& why = "unsupported configuration") {
  Runtime::Impl& s = RuntimeAccess::impl(rt);
  if (s.backend == Backend::OpenCL && s.strict)
    throw Error(ErrorCode::Unsupported, std::string(op) + ": strict OpenCL runtime refuses " +
                                            "to fall back to the CPU (" + why + ")");
  s.fallback_ops.fetch_add(1, std::memory_order_relaxed);
}

/// An operation ran on OpenCL.
inline void note_opencl(Runtime& rt) noexcept {
  RuntimeAccess::impl(rt).opencl_ops.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace detail

}  // namespace uav
