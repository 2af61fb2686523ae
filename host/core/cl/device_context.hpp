// Process-wide OpenCL state for one device: context, program cache, command-queue pool.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cl/cl_api.hpp"
#include "kernel_sources.hpp"
#include "uav/runtime.hpp"

namespace uav::cl_detail {

/// Reads the name, type, compute units and OpenCL C version of a device.
DeviceInfo describe_device(const cl::Device& device);

/// Every device of every platform; `problem` receives why the list is empty, if it is.
std::vector<cl::Device> all_devices(std::string* problem);

/// A built program and what building it cost (0 when it came from the cache). `error` is
/// set when the program failed to build: now (`attempted`, `build_ms` = the failed attempt)
/// or in an earlier call (remembered, not retried).
struct BuiltProgram {
  cl::Program program;
  double build_ms = 0;
  bool attempted = false;
  std::string error;
};

/// One per device per process, shared by every Runtime that picked that device, so that each
/// program is built once per process. All members are thread-safe.
class DeviceContext {
 public:
  /// The context of `device`, created on first use.
  static std::shared_ptr<DeviceContext> of(const cl::Device& device);

  const cl::Context& context() const { return context_; }
  const cl::Device& device() const { return device_; }
  const DeviceInfo& info() const { return info_; }
  /// CL_DEVICE_SINGLE_FP_CONFIG has CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT: programs built with
  /// -cl-fp32-correctly-rounded-divide-sqrt divide like IEEE 754 (and like the fallback).
  bool correctly_rounded_divide() const { return correctly_rounded_divide_; }

  /// The program made of `sources` (concatenated in order) built with `options`. Cached by
  /// (device, SHA-1 of every source, options), failures too: a program that failed to build
  /// is never built again in this process; every later call gets the same `error` (the
  /// clBuildProgram failure with its build log) at once.
  BuiltProgram program(const std::vector<const kernels::KernelSource*>& sources,
                       const std::string& options);

  /// A command queue of this device's own (a pool: one per concurrent user).
  cl::CommandQueue acquire_queue();
  /// Gives a queue back to the pool. A queue on which a command failed is not given back:
  /// the caller drops it (its handle is released) and the pool makes a fresh one when needed.
  void release_queue(cl::CommandQueue queue);

 private:
  explicit DeviceContext(const cl::Device& device);

  struct ProgramEntry {
    std::mutex build_mutex;
    bool built = false;
    std::string error;  ///< non-empty: the build failed; not retried
    cl::Program program;
  };

  cl::Device device_;
  cl::Context context_;
  DeviceInfo info_;
  bool correctly_rounded_divide_ = false;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<ProgramEntry>> programs_;
  std::vector<cl::CommandQueue> free_queues_;
};

}  // namespace uav::cl_detail
