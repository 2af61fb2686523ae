// Launch: queue lease, program lookup, buffer transfers and kernel enqueue for one op call.
#include "cl/launch.hpp"

#include <exception>

#include "uav/error.hpp"

namespace uav::cl_detail {

void throw_cl_error(const char* op, const char* call, cl_int code) {
  throw Error(ErrorCode::OpenCL, std::string(op) + ": " + (call ? call : "OpenCL call") +
                                     " failed: " + error_name(code));
}

Launch::Launch(Runtime& rt, const char* op)
    : rt_(detail::RuntimeAccess::impl(rt)),
      ctx_(rt_.cl.get()),
      queue_(ctx_->acquire_queue()),
      op_(op),
      exceptions_at_start_(std::uncaught_exceptions()) {}

Launch::~Launch() {
  // Wait for every command of this op before the caller's host memory can go away: after an
  // error (or an early return) a non-blocking upload may still be reading from it.
  // The op is throwing, and not because a program failed to build (no queue was involved).
  bool failed = std::uncaught_exceptions() > exceptions_at_start_ && !build_failed_;
  try {
    queue_.finish();
  } catch (const cl::Error&) {
    failed = true;  // the op already failed and said so
  }
  if (failed) {
    rt_.queues_dropped.fetch_add(1);  // released with queue_, never reused
    return;
  }
  ctx_->release_queue(std::move(queue_));
}

const std::string& Launch::device_type() const {
  return rt_.kernel_profile.empty() ? ctx_->info().type : rt_.kernel_profile;
}

cl::Kernel Launch::kernel(const std::vector<const kernels::KernelSource*>& sources,
                          const std::string& options, const char* name) {
  std::string opts = "-cl-std=CL1.2 " + options;
  if (!rt_.faults.extra_build_options.empty()) opts += " " + rt_.faults.extra_build_options;
  BuiltProgram built = ctx_->program(sources, opts);
  if (built.attempted) {
    (built.error.empty() ? rt_.programs_built : rt_.program_build_failures).fetch_add(1);
    rt_.build_us.fetch_add(static_cast<std::uint64_t>(built.build_ms * 1000.0));
  }
  build_failed_ = !built.error.empty();
  if (build_failed_)
    throw Error(ErrorCode::OpenCL, std::string(op_) + ": " + built.error +
                                       (built.attempted ? "" : "\n(remembered: not rebuilt)"));
  return cl::Kernel(built.program, name);
}

cl::Buffer Launch::upload(const cv::Mat& m) {
  const std::size_t row = m.cols * m.elemSize();
  cl::Buffer buf(ctx_->context(), CL_MEM_READ_ONLY, std::max<std::size_t>(row * m.rows, 1));
  if (m.isContinuous()) {
    queue_.enqueueWriteBuffer(buf, CL_FALSE, 0, row * m.rows, m.data);
  } else {
    cl::array<cl::size_type, 3> origin{0, 0, 0};
    cl::array<cl::size_type, 3> region{row, static_cast<cl::size_type>(m.rows), 1};
    queue_.enqueueWriteBufferRect(buf, CL_FALSE, origin, origin, region, row, 0, m.step[0], 0,
                                  m.data);
  }
  return buf;
}

cl::Buffer Launch::alloc(std::size_t bytes, cl_mem_flags flags) {
  return cl::Buffer(ctx_->context(), flags, std::max<std::size_t>(bytes, 1));
}

void Launch::download(const cl::Buffer& buf, cv::Mat& dst) {
  const std::size_t row = dst.cols * dst.elemSize();
  if (dst.isContinuous()) {
    queue_.enqueueReadBuffer(buf, CL_TRUE, 0, row * dst.rows, dst.data);
  } else {
    cl::array<cl::size_type, 3> origin{0, 0, 0};
    cl::array<cl::size_type, 3> region{row, static_cast<cl::size_type>(dst.rows), 1};
    queue_.enqueueReadBufferRect(buf, CL_TRUE, origin, origin, region, row, 0, dst.step[0], 0,
                                 dst.data);
  }
}

void Launch::run(cl::Kernel& k, cl::NDRange global, cl::NDRange local) {
  if (rt_.faults.fail_enqueue) throw cl::Error(CL_OUT_OF_RESOURCES, "clEnqueueNDRangeKernel");
  if (local.dimensions() == global.dimensions()) {
    std::size_t g[3] = {1, 1, 1};
    for (cl::size_type i = 0; i < global.dimensions(); ++i)
      g[i] = round_up(global.get()[i], local.get()[i]);
    global = global.dimensions() == 1   ? cl::NDRange(g[0])
             : global.dimensions() == 2 ? cl::NDRange(g[0], g[1])
                                        : cl::NDRange(g[0], g[1], g[2]);
  }
  queue_.enqueueNDRangeKernel(k, cl::NullRange, global, local);
  if (rt_.sync) queue_.finish();
}

void Launch::finish() {
  queue_.finish();
}

}  // namespace uav::cl_detail
