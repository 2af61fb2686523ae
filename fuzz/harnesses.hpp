// The fuzz harnesses: one function per target, shared by the libFuzzer entry points (fuzz/)
// and the regression test that replays kept inputs (tests/test_fuzz_regressions.cpp).
#pragma once
#include <uav/runtime.hpp>

#include <cstddef>
#include <cstdint>

namespace uav::fuzz {

/// The strict fallback runtime the pipeline harnesses run on (one per process).
inline Runtime& fallback_runtime() {
  static Runtime rt([] {
    RuntimeOptions o;
    o.backend = Backend::Fallback;
    o.strict = true;
    return o;
  }());
  return rt;
}

/// Each runs one input through its readers or pipeline; only uav::Error may be thrown inside
/// (and is caught): anything else escaping, a crash or a sanitizer report is a bug.
void fuzz_calibration(const uint8_t* data, size_t size);  ///< calibration readers
void fuzz_poses(const uint8_t* data, size_t size);        ///< TUM and EuRoC pose readers
void fuzz_pfm(const uint8_t* data, size_t size);          ///< PFM reader
void fuzz_stereo(const uint8_t* data, size_t size);       ///< StereoObstacleDetector
void fuzz_mono(const uint8_t* data, size_t size);         ///< MonoObstacleDetector
void fuzz_mavlink(const uint8_t* data, size_t size);      ///< MAVLink parser, decoders, pose

}  // namespace uav::fuzz
