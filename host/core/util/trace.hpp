// util::TraceSpan: a per-thread timeline of named spans (wall and thread CPU time), recorded
// only when the environment variable UAV_TRACE names a file, written there at exit.
#pragma once
#include <cstdint>

namespace uav::util {

/// True when UAV_TRACE is set to a file name (read once, at the first call).
bool trace_on();

/// Records [construction, destruction) as a span named `name` (a string literal: it is kept
/// as a pointer) on the calling thread, with its wall-clock (steady clock) and thread CPU
/// times, when trace_on(). At exit the spans are written to $UAV_TRACE, one a line:
/// `thread name wall_start_ns wall_end_ns cpu_start_ns cpu_end_ns` (thread: a small number in
/// the order threads first recorded, 0 the first). When off it costs one test of a flag.
class TraceSpan {
 public:
  explicit TraceSpan(const char* name) : name_(trace_on() ? name : nullptr) {
    if (name_) start();
  }
  ~TraceSpan() {
    if (name_) stop();
  }
  TraceSpan(const TraceSpan&) = delete;
  TraceSpan& operator=(const TraceSpan&) = delete;

 private:
  void start();
  void stop();
  const char* name_;
  std::int64_t wall0_ = 0, cpu0_ = 0;
};

}  // namespace uav::util
