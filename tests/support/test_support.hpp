// Shared by tests and benchmarks: runtimes, seeded inputs, the size grid and comparisons.
#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "uav/runtime.hpp"

namespace uav::testkit {

/// A strict OpenCL runtime (never falls back), or nullptr with `why` set when this machine
/// has no OpenCL device. One per process, shared (Runtime is thread-safe).
Runtime* opencl_runtime(std::string* why = nullptr);
/// A fallback runtime, shared.
Runtime& fallback_runtime();

/// One image size of the parity grid; `padded` means the image is an ROI inside a larger
/// buffer so its stride is not cols * elemSize.
struct GridSize {
  int width, height;
  bool padded;
  std::string name() const;
};
/// 1x1, 7x5, 631x479, 64x48 with a padded stride, 1280x720.
const std::vector<GridSize>& parity_sizes();

/// Seeded uniform random image of `type` (u8: 0..255; f32: [lo, hi)), padded if asked.
cv::Mat random_image(const GridSize& s, int type, unsigned seed, double lo = 0, double hi = 1);
/// Smooth-ish scene-like u8 image (blobs, edges, texture) for detectors and benchmarks.
cv::Mat scene_image(cv::Size size, unsigned seed);

/// Empty string when equal; else the count and the first mismatching pixels.
std::string exact_mismatch(const cv::Mat& a, const cv::Mat& b, int max_report = 5);
/// Empty when |a - b| <= max(rel * |b|, abs) everywhere (float images); else a report.
std::string float_mismatch(const cv::Mat& a, const cv::Mat& b, double rel, double abs);
/// Largest |a - b| (any depth).
double max_abs_diff(const cv::Mat& a, const cv::Mat& b);

/// UAV_DATA_DIR or ../shared/data relative to the source tree; empty when absent.
std::string data_dir();
/// <data_dir()>/<rel> when that file or directory exists; else empty with `why` saying what
/// is missing.
std::string data_path(const std::string& rel, std::string* why);

}  // namespace uav::testkit

/// Declares `Runtime* var` = the strict OpenCL runtime, or skips the test saying why (fails
/// instead when UAV_REQUIRE_OPENCL=1, as scripts/test.sh sets it where PoCL is installed).
#define UAV_OPENCL_RUNTIME_OR_SKIP(var)                                                   \
  std::string var##_why;                                                                  \
  ::uav::Runtime* var = ::uav::testkit::opencl_runtime(&var##_why);                       \
  if (!var) {                                                                             \
    if (::uav::testkit::opencl_required()) FAIL() << "OpenCL required but " << var##_why; \
    GTEST_SKIP() << "OpenCL test skipped: " << var##_why;                                 \
  }

namespace uav::testkit {
/// UAV_REQUIRE_OPENCL=1 in the environment.
bool opencl_required();
/// UAV_REQUIRE_DATA=1 in the environment (scripts/test.sh sets it where the data dir exists).
bool data_required();
}  // namespace uav::testkit

/// The one way a test gives up for missing data: skips saying why, or fails instead when
/// UAV_REQUIRE_DATA=1. `why` is anything streamable.
#define UAV_DATA_SKIP(why)                                                                        \
  do {                                                                                            \
    if (::uav::testkit::data_required()) FAIL() << "data required (UAV_REQUIRE_DATA=1): " << why; \
    GTEST_SKIP() << "data test skipped: " << why;                                                 \
  } while (false)

/// Declares `const std::string var` = <data dir>/<rel>, or gives up through UAV_DATA_SKIP when
/// the data dir or that path is missing.
#define UAV_DATA_OR_SKIP(var, rel)                                    \
  std::string var##_why;                                              \
  const std::string var = ::uav::testkit::data_path(rel, &var##_why); \
  if (var.empty()) UAV_DATA_SKIP(var##_why)
