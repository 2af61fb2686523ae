// PooledBuffer: device buffers kept across op calls. Creating a large buffer and touching it
// the first time is slow on CPU devices (PoCL backs each new buffer with fresh pages, and a page
// fault costs tens of microseconds in a VM), so image chains reuse their buffers.
#pragma once
#include <cstddef>

#include "cl/launch.hpp"

namespace uav::cl_detail {

/// A read-write device buffer of exactly `bytes` on loan from a per-context pool; it goes back
/// to the pool when the lease ends, unless an exception is unwinding (the device may still be
/// using it; it is then released normally). The owner must have finished the queue that used
/// it before the lease ends. At most kPoolBytes of idle buffers are kept per context.
class PooledBuffer {
 public:
  static constexpr std::size_t kPoolBytes = std::size_t(512) << 20;

  PooledBuffer() = default;
  PooledBuffer(Launch& l, std::size_t bytes);
  ~PooledBuffer();
  PooledBuffer(PooledBuffer&& other) noexcept;
  PooledBuffer& operator=(PooledBuffer&& other) noexcept;
  PooledBuffer(const PooledBuffer&) = delete;
  PooledBuffer& operator=(const PooledBuffer&) = delete;

  /// The buffer (pass this, not the lease, to set_args).
  const cl::Buffer& get() const { return buf_; }

 private:
  void give_back() noexcept;

  cl::Buffer buf_;
  cl_context context_ = nullptr;
  std::size_t bytes_ = 0;
  int exceptions_ = 0;  ///< std::uncaught_exceptions() when the lease began
};

/// A pooled buffer holding `m` densely (row pitch = cols * elemSize), written from any stride
/// without blocking (`m` must stay alive until the queue has run the write).
PooledBuffer pooled_upload(Launch& l, const cv::Mat& m);

}  // namespace uav::cl_detail
