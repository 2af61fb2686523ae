// fresh_runtime: a Runtime made at a chosen moment (a Runtime reads the UAV_* environment once,
// when it is made), for the tests that force a kernel or SIMD variant through the environment.
#pragma once
#include <memory>

#include "uav/runtime.hpp"

namespace uav::testkit {

/// A new strict runtime of `backend` (OpenCL: the default device), made now, so that it reads
/// the environment as it is at this moment.
inline std::unique_ptr<Runtime> fresh_runtime(Backend backend) {
  RuntimeOptions o;
  o.backend = backend;
  o.strict = true;
  return std::make_unique<Runtime>(o);
}

}  // namespace uav::testkit
