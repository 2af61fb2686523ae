// uav::Runtime - chooses the backend (OpenCL device or CPU fallback) that every operation runs on.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace uav {

namespace detail {
struct RuntimeAccess;  // the operations' access to a Runtime's state (internal)
}  // namespace detail

/// Which implementation the operations use.
/// Auto: first OpenCL GPU/accelerator, else an OpenCL CPU device, else the CPU fallback.
enum class Backend { Auto, OpenCL, Fallback };

/// "auto", "opencl" or "fallback".
const char* to_string(Backend b) noexcept;
/// Parses "auto" | "opencl" | "fallback" (case-insensitive); throws Error{InvalidArgument}.
Backend parse_backend(const std::string& text);

/// How to construct a Runtime.
struct RuntimeOptions {
  Backend backend = Backend::Auto;
  /// Strict: an operation that would fall back to the CPU (unsupported configuration or an
  /// OpenCL failure) throws instead. Tests use it so that an OpenCL test can never silently
  /// turn into a CPU-against-CPU test.
  bool strict = false;
  /// Case-insensitive substring of the OpenCL device (or platform) name; empty = any.
  std::string device;
  /// Read the environment, once, when the Runtime is made: UAV_BACKEND=auto|opencl|fallback
  /// (used when `backend` is Auto), UAV_OPENCL_DEVICE=<substring> (used when `device` is
  /// empty), UAV_CL_SYNC=1 (synchronous launches), UAV_AUTO_CPU_OPENCL=1, UAV_OPENCL_PROFILE,
  /// and the kernel and SIMD variants UAV_SAD_LAYOUT, UAV_MATCH_VARIANT, UAV_MATCH_SIMD (the
  /// README's table). Explicit fields win over the environment.
  bool use_env = true;
  /// Let Auto pick an OpenCL CPU device (e.g. PoCL) when there is no GPU. Off by default:
  /// on a CPU-only machine the fallback is faster than PoCL (see bench/README.md).
  /// UAV_AUTO_CPU_OPENCL=1 turns it on.
  bool auto_allows_cpu_opencl = false;

  /// "gpu" or "cpu": configure every kernel as for that kind of device (vector width, unaligned
  /// vectors, sad_disparity layout, work-group shapes, the tiled matcher), whatever the device
  /// reports, so that CI can run the GPU configuration on PoCL. Empty: the device's own type;
  /// UAV_OPENCL_PROFILE=gpu|cpu sets it (read once, when the Runtime is made). Results are the
  /// same bit for bit either way; only speed differs.
  std::string opencl_profile;
};

/// One OpenCL device as the ICD loader reports it.
struct DeviceInfo {
  std::string platform;
  std::string name;
  std::string type;  ///< "GPU", "CPU", "accelerator" or "other"
  unsigned compute_units = 0;
  std::string opencl_c_version;
  std::uint64_t global_mem_bytes = 0;
};

/// Counters; safe to read at any time.
struct RuntimeStats {
  std::uint64_t opencl_ops = 0;    ///< operations that ran on the OpenCL device
  std::uint64_t fallback_ops = 0;  ///< operations that ran on the CPU fallback
  std::uint64_t programs_built = 0;
  /// Program builds that failed. Each (device, sources, options) is tried once per process: a
  /// failure is remembered and the op runs on the fallback from then on (strict: throws).
  std::uint64_t program_build_failures = 0;
  /// Command queues released after a command on them failed, instead of going back to the pool.
  std::uint64_t queues_dropped = 0;
  double program_build_ms = 0;  ///< OpenCL program build time, kept apart from run time
};

/// Lists every OpenCL device of every platform. Empty when there is no ICD or no platform.
/// `problem` (if given) receives why the list is empty.
std::vector<DeviceInfo> list_opencl_devices(std::string* problem = nullptr);

/// The backend choice, shared by every operation call.
///
/// Thread safety: a Runtime may be shared by any number of threads; every member function is
/// safe to call concurrently. Each operation call takes its own command queue from a pool, so
/// concurrent calls run concurrently on the device. cv::Mat outputs are not shared: two
/// threads must not write the same output image. Detectors built on a Runtime (stereo, mono)
/// are single-threaded objects: use one per thread, all on the same Runtime.
class Runtime {
 public:
  /// Resolves the backend now. Throws Error{Unsupported} when OpenCL was asked for (option or
  /// UAV_BACKEND) and no device matches, naming what was searched for and what exists.
  explicit Runtime(RuntimeOptions options = {});
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  /// The backend in use: OpenCL or Fallback (never Auto).
  Backend backend() const noexcept;
  bool use_opencl() const noexcept { return backend() == Backend::OpenCL; }
  bool strict() const noexcept;
  /// OpenCL launches wait for completion (UAV_CL_SYNC=1), for debugging.
  bool synchronous() const noexcept;
  /// e.g. "opencl (pthread-skylake on Portable Computing Language)" or "fallback (CPU)".
  std::string describe() const;
  /// OpenCL device name, or "CPU fallback".
  std::string device_name() const;
  /// The device type the kernels are configured for ("GPU", "CPU", ...: the device's own, or
  /// the one opencl_profile / UAV_OPENCL_PROFILE asks for); empty on the fallback.
  std::string kernel_profile() const;
  /// Why this backend was chosen (one line).
  std::string reason() const;

  /// Prints `message` to the log once per distinct key (thread-safe).
  void warn_once(const std::string& key, const std::string& message);
  RuntimeStats stats() const noexcept;

  /// Where notices and warnings go (default: stderr, prefixed "uavision: "). Thread-safe.
  void set_log(std::function<void(const std::string&)> sink);

  struct Impl;  ///< the state behind it (internal to the library)

 private:
  friend struct detail::RuntimeAccess;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uav
