// uav::Runtime: resolves Auto/OpenCL/Fallback (options, then environment) and keeps counters.
#include "uav/runtime.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iostream>

#include "runtime_impl.hpp"
#include "uav/error.hpp"

namespace uav {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v && *v) ? v : nullptr;
}

// "gpu" | "cpu" (any case) -> "GPU" | "CPU"; "" -> "" (the device's own type).
std::string parse_profile(const std::string& text) {
  const std::string t = lower(text);
  if (t.empty()) return "";
  if (t == "gpu" || t == "cpu") return t == "gpu" ? "GPU" : "CPU";
  throw Error(ErrorCode::InvalidArgument,
              "OpenCL profile (UAV_OPENCL_PROFILE) '" + text + "': expected gpu or cpu");
}

bool env_flag(const char* name) {
  const char* v = env(name);
  return v && std::string(v) != "0" && lower(v) != "off" && lower(v) != "false";
}

}  // namespace

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return "InvalidArgument";
    case ErrorCode::Io:
      return "Io";
    case ErrorCode::OpenCL:
      return "OpenCL";
    case ErrorCode::Unsupported:
      return "Unsupported";
  }
  return "?";
}

const char* to_string(Backend b) noexcept {
  switch (b) {
    case Backend::Auto:
      return "auto";
    case Backend::OpenCL:
      return "opencl";
    case Backend::Fallback:
      return "fallback";
  }
  return "?";
}

Backend parse_backend(const std::string& text) {
  const std::string t = lower(text);
  if (t == "auto") return Backend::Auto;
  if (t == "opencl") return Backend::OpenCL;
  if (t == "fallback" || t == "cpu") return Backend::Fallback;
  throw Error(ErrorCode::InvalidArgument,
              "backend '" + text + "': expected auto, opencl or fallback");
}

void Runtime::Impl::emit(const std::string& message) {
  std::lock_guard<std::mutex> lock(log_mutex);
  if (log)
    log(message);
  else
    std::cerr << "uavision: " << message << std::endl;
}

#ifdef UAV_HAVE_OPENCL
namespace {

int type_rank(const std::string& type) {
  if (type == "GPU") return 0;
  if (type == "accelerator") return 1;
  if (type == "CPU") return 2;
  return 3;
}

// Picks a device for the backend; fills impl. Returns false when none fits.
bool pick_device(Runtime::Impl& impl, Backend requested, const std::string& filter,
                 bool allow_cpu_for_auto, std::string& problem) {
  std::vector<cl::Device> devices = cl_detail::all_devices(&problem);
  if (devices.empty()) return false;
  const std::string want = lower(filter);
  const cl::Device* best = nullptr;
  DeviceInfo best_info;
  std::string seen;
  for (auto& d : devices) {
    DeviceInfo info = cl_detail::describe_device(d);
    seen += (seen.empty() ? "" : ", ") + info.name + " [" + info.type + "]";
    if (!want.empty() && lower(info.name).find(want) == std::string::npos &&
        lower(info.platform).find(want) == std::string::npos)
      continue;
    if (!best || type_rank(info.type) < type_rank(best_info.type)) {
      best = &d;
      best_info = info;
    }
  }
  if (!best) {
    problem = "no OpenCL device matches '" + filter + "' (devices: " + seen + ")";
    return false;
  }
  if (requested == Backend::Auto && best_info.type == "CPU" && !allow_cpu_for_auto) {
    problem = "the only OpenCL device is a CPU (" + best_info.name +
              "); the CPU fallback is faster there (set UAV_AUTO_CPU_OPENCL=1 or "
              "UAV_BACKEND=opencl to use it)";
    return false;
  }
  impl.cl = cl_detail::DeviceContext::of(*best);
  impl.device_name = best_info.name;
  impl.platform_name = best_info.platform;
  return true;
}

}  // namespace
#endif

Runtime::Runtime(RuntimeOptions o) : impl_(std::make_unique<Impl>()) {
  if (o.use_env) {
    const char* b = env("UAV_BACKEND");
    if (b && o.backend == Backend::Auto) o.backend = parse_backend(b);
    const char* d = env("UAV_OPENCL_DEVICE");
    if (d && o.device.empty()) o.device = d;
    if (env_flag("UAV_AUTO_CPU_OPENCL")) o.auto_allows_cpu_opencl = true;
    const char* profile = env("UAV_OPENCL_PROFILE");
    if (profile && o.opencl_profile.empty()) o.opencl_profile = profile;
  }
  impl_->kernel_profile = parse_profile(o.opencl_profile);
  impl_->strict = o.strict;
  if (o.use_env) {
    impl_->sync = env_flag("UAV_CL_SYNC");
    const char* layout = env("UAV_SAD_LAYOUT");
    impl_->sad_layout = layout ? layout : "";
    const char* variant = env("UAV_MATCH_VARIANT");
    impl_->match_variant = variant ? variant : "";
    const char* simd = env("UAV_MATCH_SIMD");
    impl_->match_simd_baseline = simd && std::string(simd) == "baseline";
  }

  if (o.backend == Backend::Fallback) {
    impl_->reason = "fallback requested";
    return;
  }
#ifdef UAV_HAVE_OPENCL
  std::string problem;
  if (pick_device(*impl_, o.backend, o.device, o.auto_allows_cpu_opencl, problem)) {
    impl_->backend = Backend::OpenCL;
    impl_->reason =
        o.backend == Backend::OpenCL ? "OpenCL requested" : "Auto picked the best OpenCL device";
    return;
  }
  if (o.backend == Backend::OpenCL)
    throw Error(ErrorCode::Unsupported, "OpenCL backend requested but " + problem);
  impl_->reason = "Auto: " + problem;
  impl_->emit("notice: using the CPU fallback: " + problem);
#else
  if (o.backend == Backend::OpenCL)
    throw Error(ErrorCode::Unsupported,
                "OpenCL backend requested but this build has no OpenCL (UAV_WITH_OPENCL=OFF)");
  impl_->reason = "Auto: built without OpenCL";
  impl_->emit("notice: using the CPU fallback: built without OpenCL");
#endif
}

Runtime::~Runtime() = default;

Backend Runtime::backend() const noexcept {
  return impl_->backend;
}
bool Runtime::strict() const noexcept {
  return impl_->strict;
}
bool Runtime::synchronous() const noexcept {
  return impl_->sync;
}
std::string Runtime::device_name() const {
  return impl_->device_name;
}
std::string Runtime::kernel_profile() const {
  if (impl_->backend != Backend::OpenCL) return "";
#ifdef UAV_HAVE_OPENCL
  if (impl_->kernel_profile.empty()) return impl_->cl->info().type;
#endif
  return impl_->kernel_profile;
}

std::string Runtime::reason() const {
  return impl_->reason;
}

std::string Runtime::describe() const {
  if (impl_->backend == Backend::OpenCL)
    return "opencl (" + impl_->device_name + " on " + impl_->platform_name +
           (impl_->kernel_profile.empty() ? ""
                                          : ", kernels configured for " + impl_->kernel_profile) +
           ")";
  return "fallback (CPU)";
}

void Runtime::warn_once(const std::string& key, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(impl_->log_mutex);
    if (!impl_->warned.insert(key).second) return;
  }
  impl_->emit("warning: " + message);
}

RuntimeStats Runtime::stats() const noexcept {
  RuntimeStats s;
  s.opencl_ops = impl_->opencl_ops.load();
  s.fallback_ops = impl_->fallback_ops.load();
  s.programs_built = impl_->programs_built.load();
  s.program_build_failures = impl_->program_build_failures.load();
  s.queues_dropped = impl_->queues_dropped.load();
  s.program_build_ms = impl_->build_us.load() / 1000.0;
  return s;
}

void Runtime::set_log(std::function<void(const std::string&)> sink) {
  std::lock_guard<std::mutex> lock(impl_->log_mutex);
  impl_->log = std::move(sink);
}

std::vector<DeviceInfo> list_opencl_devices(std::string* problem) {
  std::vector<DeviceInfo> out;
#ifdef UAV_HAVE_OPENCL
  for (auto& d : cl_detail::all_devices(problem)) out.push_back(cl_detail::describe_device(d));
#else
  if (problem) *problem = "built without OpenCL (UAV_WITH_OPENCL=OFF)";
#endif
  return out;
}

}  // namespace uav
