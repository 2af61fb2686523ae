// run_op: the one-op-two-backends rule (validate first, then OpenCL launcher, else fallback).
#pragma once
#include <string>

#include "runtime_impl.hpp"
#include "uav/error.hpp"
#include "uav/runtime.hpp"

namespace uav::ops {

/// Runs `cl_fn` (returns false for a configuration the kernel does not support) when the
/// runtime uses OpenCL, else or then `fallback_fn`. An OpenCL failure (Error{OpenCL}) is
/// rethrown by a strict runtime; otherwise the op warns once and runs on the fallback, so the
/// result is the same. A strict OpenCL runtime never reaches the fallback silently.
template <class ClFn, class FallbackFn>
void run_op(Runtime& rt, const char* op, ClFn&& cl_fn, FallbackFn&& fallback_fn) {
#ifdef UAV_HAVE_OPENCL
  if (rt.use_opencl()) {
    try {
      if (cl_fn()) {
        detail::note_opencl(rt);
        return;
      }
      detail::note_fallback(rt, op);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::OpenCL || rt.strict()) throw;
      rt.warn_once(std::string("opencl-failed:") + op,
                   std::string(e.what()) + "; running " + op + " on the CPU fallback instead");
      detail::note_fallback(rt, op, e.what());
    }
    fallback_fn();
    return;
  }
#else
  (void)cl_fn;
#endif
  detail::note_fallback(rt, op);
  fallback_fn();
}

}  // namespace uav::ops
