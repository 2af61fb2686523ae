// DeviceContext: device discovery, the program cache and the queue pool.
#include "cl/device_context.hpp"

#include <chrono>

#include "uav/error.hpp"

namespace uav::cl_detail {

namespace {

std::string type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "GPU";
  if (t & CL_DEVICE_TYPE_CPU) return "CPU";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

DeviceInfo describe_device(const cl::Device& device) {
  DeviceInfo d;
  cl::Platform platform(device.getInfo<CL_DEVICE_PLATFORM>());
  d.platform = trimmed(platform.getInfo<CL_PLATFORM_NAME>());
  d.name = trimmed(device.getInfo<CL_DEVICE_NAME>());
  d.type = type_name(device.getInfo<CL_DEVICE_TYPE>());
  d.compute_units = device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
  d.opencl_c_version = trimmed(device.getInfo<CL_DEVICE_OPENCL_C_VERSION>());
  d.global_mem_bytes = device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
  return d;
}

std::vector<cl::Device> all_devices(std::string* problem) {
  std::vector<cl::Device> out;
  std::vector<cl::Platform> platforms;
  cl_int err = CL_SUCCESS;
  try {
    err = cl::Platform::get(&platforms);
  } catch (const cl::Error& e) {
    err = e.err();
  }
  if (err != CL_SUCCESS || platforms.empty()) {
    if (problem) *problem = "no OpenCL platform (ICD loader: " + error_name(err) + ")";
    return out;
  }
  for (auto& p : platforms) {
    std::vector<cl::Device> devices;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // CL_DEVICE_NOT_FOUND: a platform with no devices
    }
    out.insert(out.end(), devices.begin(), devices.end());
  }
  if (out.empty() && problem)
    *problem = std::to_string(platforms.size()) + " OpenCL platform(s) but no device";
  return out;
}

std::shared_ptr<DeviceContext> DeviceContext::of(const cl::Device& device) {
  static std::mutex registry_mutex;
  static std::map<cl_device_id, std::shared_ptr<DeviceContext>> registry;
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto& slot = registry[device()];
  if (!slot) slot.reset(new DeviceContext(device));
  return slot;
}

DeviceContext::DeviceContext(const cl::Device& device)
    : device_(device),
      context_(device),
      info_(describe_device(device)),
      correctly_rounded_divide_((device.getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() &
                                 CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0) {}

BuiltProgram DeviceContext::program(const std::vector<const kernels::KernelSource*>& sources,
                                    const std::string& options) {
  std::string key = info_.name + "|" + options;
  for (auto* s : sources) key += std::string("|") + s->sha1;
  std::shared_ptr<ProgramEntry> entry;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = programs_[key];
    if (!slot) slot = std::make_shared<ProgramEntry>();
    entry = slot;
  }
  std::lock_guard<std::mutex> lock(entry->build_mutex);
  if (entry->built) return {entry->program, 0.0, false, ""};
  if (!entry->error.empty()) return {cl::Program(), 0.0, false, entry->error};

  std::string names;
  cl::Program::Sources texts;
  for (auto* s : sources) {
    texts.push_back(std::string(s->text, s->size));
    names += (names.empty() ? "" : "+") + std::string(s->name) + ".cl";
  }
  auto t0 = std::chrono::steady_clock::now();
  const auto ms_since_t0 = [&t0] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  cl::Program program(context_, texts);
  try {
    program.build(std::vector<cl::Device>{device_}, options.c_str());
  } catch (const cl::Error& e) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
    } catch (const cl::Error&) {
      log = "(no build log)";
    }
    entry->error = "clBuildProgram(" + names + ", options \"" + options + "\") on " + info_.name +
                   ": " + error_name(e.err()) + "\nbuild log:\n" + log;
    return {cl::Program(), ms_since_t0(), true, entry->error};
  }
  entry->program = program;
  entry->built = true;
  return {program, ms_since_t0(), true, ""};
}

cl::CommandQueue DeviceContext::acquire_queue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_queues_.empty()) {
      cl::CommandQueue q = free_queues_.back();
      free_queues_.pop_back();
      return q;
    }
  }
  return cl::CommandQueue(context_, device_);
}

void DeviceContext::release_queue(cl::CommandQueue queue) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_queues_.push_back(std::move(queue));
}

}  // namespace uav::cl_detail
