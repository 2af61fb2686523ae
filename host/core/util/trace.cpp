// TraceSpan: spans kept in one list under a mutex (only while tracing), written at exit.
#include "util/trace.hpp"

#include <time.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

namespace uav::util {

namespace {

struct Span {
  int thread;
  const char* name;
  std::int64_t wall0, wall1, cpu0, cpu1;
};

std::int64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

class Trace {
 public:
  explicit Trace(const char* path) : path_(path ? path : "") {}
  ~Trace() {
    if (path_.empty()) return;
    std::FILE* f = std::fopen(path_.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "uavision: UAV_TRACE: cannot write '%s'; the trace is lost\n",
                   path_.c_str());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Span& s : spans_)
      std::fprintf(f, "%d %s %lld %lld %lld %lld\n", s.thread, s.name,
                   static_cast<long long>(s.wall0), static_cast<long long>(s.wall1),
                   static_cast<long long>(s.cpu0), static_cast<long long>(s.cpu1));
    std::fclose(f);
  }
  bool on() const { return !path_.empty(); }
  void add(const Span& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    spans_.push_back(s);
  }
  int thread_number() { return next_thread_++; }

 private:
  std::string path_;
  std::mutex mutex_;
  std::vector<Span> spans_;
  std::atomic<int> next_thread_ = 0;
};

Trace& trace() {
  static Trace t(std::getenv("UAV_TRACE"));
  return t;
}

int this_thread_number() {
  thread_local const int n = trace().thread_number();
  return n;
}

}  // namespace

bool trace_on() {
  static const bool on = trace().on();
  return on;
}

void TraceSpan::start() {
  wall0_ = now_ns(CLOCK_MONOTONIC);
  cpu0_ = now_ns(CLOCK_THREAD_CPUTIME_ID);
}

void TraceSpan::stop() {
  const std::int64_t cpu1 = now_ns(CLOCK_THREAD_CPUTIME_ID), wall1 = now_ns(CLOCK_MONOTONIC);
  trace().add({this_thread_number(), name_, wall0_, wall1, cpu0_, cpu1});
}

}  // namespace uav::util
