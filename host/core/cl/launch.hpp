// Launch: one operation's use of the OpenCL device (queue, programs, buffers, kernel runs).
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "cl/cl_api.hpp"
#include "runtime_impl.hpp"

namespace uav::cl_detail {

/// Scoped use of the runtime's device by one operation call: takes a command queue from the
/// pool and gives it back, unless the op failed (an exception leaves the scope, or the final
/// clFinish fails): that queue is released, not reused. Translates OpenCL failures into
/// Error{OpenCL} naming the op.
class Launch {
 public:
  Launch(Runtime& rt, const char* op);
  ~Launch();
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;

  /// Kernel `name` from the program built of `sources` with `options` (plus the runtime's
  /// injected faults). Build time goes to the runtime's build counters. A program that
  /// failed to build throws Error{OpenCL} with the build log, now and (without rebuilding) on
  /// every later call: run_op then takes the fallback, or a strict runtime reports it.
  cl::Kernel kernel(const std::vector<const kernels::KernelSource*>& sources,
                    const std::string& options, const char* name);

  /// Device buffer holding `m` densely (row pitch = cols * elemSize), uploaded from any stride.
  cl::Buffer upload(const cv::Mat& m);
  /// Uninitialised device buffer of `bytes`.
  cl::Buffer alloc(std::size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE);
  /// Copies a dense device image into `dst` (already allocated; any stride). Blocking.
  void download(const cl::Buffer& buf, cv::Mat& dst);

  /// Enqueues `k` over `global` (rounded up to multiples of `local`), waits if UAV_CL_SYNC.
  void run(cl::Kernel& k, cl::NDRange global, cl::NDRange local = cl::NullRange);
  void finish();

  const DeviceInfo& device() const { return ctx_->info(); }
  /// The device can build programs with -cl-fp32-correctly-rounded-divide-sqrt.
  bool correctly_rounded_divide() const { return ctx_->correctly_rounded_divide(); }
  /// The device's context, for buffers made another way (e.g. CL_MEM_COPY_HOST_PTR).
  const cl::Context& context() const { return ctx_->context(); }
  /// The device type the kernels are configured for: the device's own ("GPU", "CPU", ...),
  /// or the runtime's UAV_OPENCL_PROFILE ("GPU" / "CPU") when set. Every launcher choice that
  /// depends on the kind of device (vector width, unaligned vectors, layouts, work-group
  /// shapes, tiled variants) asks this, never DeviceInfo::type.
  const std::string& device_type() const;
  /// Pixels per work-item along x for kernels written with a -DVEC option: 16 on CPU devices
  /// (PoCL vectorises explicit vectors far better than implicit loops), 4 elsewhere.
  int vector_width() const { return device_type() == "CPU" ? 16 : 4; }
  cl::CommandQueue& queue() { return queue_; }
  const char* op() const { return op_; }
  /// The Runtime this op runs on (its environment choices: Runtime::Impl).
  const Runtime::Impl& runtime() const { return rt_; }

 private:
  Runtime::Impl& rt_;
  DeviceContext* ctx_;
  cl::CommandQueue queue_;
  const char* op_;
  int exceptions_at_start_;
  bool build_failed_ = false;
};

/// Sets kernel arguments 0, 1, 2, ... from `args` in order.
template <class... Args>
void set_args(cl::Kernel& k, const Args&... args) {
  cl_uint i = 0;
  (k.setArg(i++, args), ...);
}

/// Rounds `n` up to a multiple of `m`.
inline std::size_t round_up(std::size_t n, std::size_t m) {
  return (n + m - 1) / m * m;
}

[[noreturn]] void throw_cl_error(const char* op, const char* call, cl_int code);

/// Runs `body` (which uses a Launch) and turns cl::Error into Error{OpenCL, "<op>: <call>
/// failed: <CL error name>"}.
template <class Body>
auto guarded(const char* op, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const cl::Error& e) {
    throw_cl_error(op, e.what(), e.err());
  }
}

}  // namespace uav::cl_detail
