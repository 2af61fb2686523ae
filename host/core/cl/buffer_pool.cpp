// PooledBuffer: a process-wide pool of idle device buffers per OpenCL context, keyed by size.
#include "cl/buffer_pool.hpp"

#include <exception>
#include <list>
#include <map>
#include <mutex>
#include <new>

namespace uav::cl_detail {

namespace {

struct Idle {
  cl_context context;
  std::size_t bytes;
  cl::Buffer buf;
};

// Idle buffers, most recently returned last; evicted from the front beyond kPoolBytes.
struct Pool {
  std::mutex mutex;
  std::list<Idle> idle;
  std::size_t idle_bytes = 0;
};

Pool& pool() {
  static Pool* p = new Pool;  // never destroyed: buffers may outlive static destruction order
  return *p;
}

std::size_t rounded(std::size_t bytes) {
  return std::max<std::size_t>(bytes, 1);
}

}  // namespace

PooledBuffer::PooledBuffer(Launch& l, std::size_t bytes)
    : context_(l.context()()), bytes_(rounded(bytes)), exceptions_(std::uncaught_exceptions()) {
  const cl_context ctx = context_;
  {
    Pool& p = pool();
    std::lock_guard<std::mutex> lock(p.mutex);
    for (auto it = p.idle.rbegin(); it != p.idle.rend(); ++it)
      if (it->context == ctx && it->bytes == bytes_) {
        buf_ = std::move(it->buf);
        p.idle_bytes -= bytes_;
        p.idle.erase(std::next(it).base());
        return;
      }
  }
  buf_ = l.alloc(bytes_);
}

PooledBuffer::~PooledBuffer() {
  give_back();
}

PooledBuffer::PooledBuffer(PooledBuffer&& other) noexcept
    : buf_(std::move(other.buf_)),
      context_(other.context_),
      bytes_(other.bytes_),
      exceptions_(other.exceptions_) {
  other.buf_ = cl::Buffer();
}

PooledBuffer& PooledBuffer::operator=(PooledBuffer&& other) noexcept {
  if (this != &other) {
    give_back();
    buf_ = std::move(other.buf_);
    context_ = other.context_;
    bytes_ = other.bytes_;
    exceptions_ = other.exceptions_;
    other.buf_ = cl::Buffer();
  }
  return *this;
}

void PooledBuffer::give_back() noexcept {
  if (!buf_() || std::uncaught_exceptions() > exceptions_) return;
  try {
    Pool& p = pool();
    std::lock_guard<std::mutex> lock(p.mutex);
    p.idle.push_back({context_, bytes_, std::move(buf_)});
    p.idle_bytes += bytes_;
    while (p.idle_bytes > kPoolBytes) {
      p.idle_bytes -= p.idle.front().bytes;
      p.idle.pop_front();
    }
  } catch (const std::bad_alloc&) {
    // No room to keep it: the buffer is released normally.
  }
  buf_ = cl::Buffer();
}

PooledBuffer pooled_upload(Launch& l, const cv::Mat& m) {
  const std::size_t row = m.cols * m.elemSize();
  PooledBuffer buf(l, row * m.rows);
  if (m.isContinuous()) {
    l.queue().enqueueWriteBuffer(buf.get(), CL_FALSE, 0, row * m.rows, m.data);
  } else {
    cl::array<cl::size_type, 3> origin{0, 0, 0};
    cl::array<cl::size_type, 3> region{row, static_cast<cl::size_type>(m.rows), 1};
    l.queue().enqueueWriteBufferRect(buf.get(), CL_FALSE, origin, origin, region, row, 0, m.step[0],
                                     0, m.data);
  }
  return buf;
}

}  // namespace uav::cl_detail
