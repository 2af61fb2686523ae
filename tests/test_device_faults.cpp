// Device faults: a kernel that fails to build, an enqueue that fails, many threads on one
// Runtime. Auto/non-strict falls back with one warning and the same result; strict throws.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "runtime_impl.hpp"
#include "support/test_support.hpp"
#include "uav/box_filter.hpp"
#include "uav/error.hpp"

namespace uav {
namespace {

struct Faulty {
  std::unique_ptr<Runtime> rt;
};

Faulty make(detail::FaultInjection f, bool strict) {
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  o.strict = strict;
  Faulty out;
  out.rt = std::make_unique<Runtime>(o);
  detail::RuntimeAccess::impl(*out.rt).faults = std::move(f);
  return out;
}

cv::Mat reference(const cv::Mat& src) {
  cv::Mat dst;
  box_filter(testkit::fallback_runtime(), src, dst, BoxFilterParams{5});
  return dst;
}

TEST(DeviceFaultsOpenCL, BuildFailureStrictThrowsWithBuildLog) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  auto f = make(detail::FaultInjection{"-DIS_U8=(", false}, true);
  cv::Mat src = testkit::random_image({33, 17, false}, CV_8UC1, 1), dst;
  try {
    box_filter(*f.rt, src, dst, BoxFilterParams{5});
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::OpenCL);
    EXPECT_NE(std::string(e.what()).find("clBuildProgram"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("build log"), std::string::npos) << e.what();
  }
}

TEST(DeviceFaultsOpenCL, BuildFailureNonStrictFallsBackOnceWarned) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  auto f = make(detail::FaultInjection{"-DIS_U8=(", false}, false);
  std::vector<std::string> log;
  f.rt->set_log([&](const std::string& m) { log.push_back(m); });
  cv::Mat src = testkit::random_image({33, 17, false}, CV_8UC1, 1), dst;
  for (int i = 0; i < 3; ++i) {
    box_filter(*f.rt, src, dst, BoxFilterParams{5});
    EXPECT_EQ(testkit::exact_mismatch(dst, reference(src)), "");
  }
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("box_filter"), std::string::npos);
  EXPECT_EQ(f.rt->stats().fallback_ops, 3u);
}

// A program that failed to build is remembered per (device, sources, options): over 100
// calls it is built once, every call gives the fallback's result, and there is one warning.
TEST(DeviceFaultsOpenCL, FailedBuildIsNotRetried) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  // Options of this test only: the failure is remembered for the whole process.
  const std::string broken = "-DIS_U8=( -DUAV_FAULT_NOT_RETRIED=1";
  auto f = make(detail::FaultInjection{broken, false}, false);
  int warnings = 0;
  f.rt->set_log([&](const std::string&) { ++warnings; });
  const cv::Mat src = testkit::random_image({64, 48, false}, CV_8UC1, 3), ref = reference(src);
  cv::Mat dst;
  for (int i = 0; i < 100; ++i) {
    box_filter(*f.rt, src, dst, BoxFilterParams{5});
    ASSERT_EQ(testkit::exact_mismatch(dst, ref), "") << "call " << i;
  }
  const RuntimeStats s = f.rt->stats();
  EXPECT_EQ(s.program_build_failures, 1u);
  EXPECT_EQ(s.programs_built, 0u);
  EXPECT_EQ(s.fallback_ops, 100u);
  EXPECT_EQ(s.opencl_ops, 0u);
  EXPECT_EQ(s.queues_dropped, 0u);  // a build failure is no fault of the queue
  EXPECT_EQ(warnings, 1);
  // A strict runtime still reports the (remembered) failure with its build log, unbuilt.
  auto strict = make(detail::FaultInjection{broken, false}, true);
  try {
    box_filter(*strict.rt, src, dst, BoxFilterParams{5});
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::OpenCL);
    EXPECT_NE(std::string(e.what()).find("build log"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not rebuilt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(strict.rt->stats().program_build_failures, 0u);
}

// A queue on which a command failed is released, not given back to the pool; a healthy op
// gives its queue back.
TEST(DeviceFaultsOpenCL, FailedQueueIsNotReused) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const cv::Mat src = testkit::random_image({40, 30, false}, CV_8UC1, 4);
  cv::Mat dst;
  auto lenient = make(detail::FaultInjection{"", true}, false);
  lenient.rt->set_log([](const std::string&) {});
  for (int i = 0; i < 3; ++i) box_filter(*lenient.rt, src, dst, BoxFilterParams{5});
  EXPECT_EQ(testkit::exact_mismatch(dst, reference(src)), "");
  EXPECT_EQ(lenient.rt->stats().queues_dropped, 3u);
  auto healthy = make(detail::FaultInjection{}, true);
  for (int i = 0; i < 3; ++i) box_filter(*healthy.rt, src, dst, BoxFilterParams{5});
  EXPECT_EQ(healthy.rt->stats().queues_dropped, 0u);
  EXPECT_EQ(healthy.rt->stats().opencl_ops, 3u);
}

TEST(DeviceFaultsOpenCL, EnqueueFailure) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  cv::Mat src = testkit::random_image({40, 30, false}, CV_8UC1, 2), dst;
  auto strict = make(detail::FaultInjection{"", true}, true);
  try {
    box_filter(*strict.rt, src, dst, BoxFilterParams{5});
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::OpenCL);
    EXPECT_NE(std::string(e.what()).find("CL_OUT_OF_RESOURCES"), std::string::npos);
  }
  auto lenient = make(detail::FaultInjection{"", true}, false);
  int warnings = 0;
  lenient.rt->set_log([&](const std::string&) { ++warnings; });
  box_filter(*lenient.rt, src, dst, BoxFilterParams{5});
  box_filter(*lenient.rt, src, dst, BoxFilterParams{5});
  EXPECT_EQ(testkit::exact_mismatch(dst, reference(src)), "");
  EXPECT_EQ(warnings, 1);
}

void same_results_from_threads(Runtime& rt) {
  std::vector<cv::Mat> inputs, expected;
  for (unsigned i = 0; i < 8; ++i) {
    inputs.push_back(testkit::random_image({160 + int(i), 120, false}, CV_8UC1, 100 + i));
    expected.push_back(reference(inputs.back()));
  }
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round)
        for (std::size_t i = t % 2; i < inputs.size(); i += 2) {
          cv::Mat dst;
          box_filter(rt, inputs[i], dst, BoxFilterParams{5});
          if (cv::countNonZero(dst != expected[i]) != 0) ++failures;
        }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
}

TEST(ConcurrencyOpenCL, SharedRuntimeManyThreads) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  same_results_from_threads(*cl);
}

TEST(ConcurrencyFallback, SharedRuntimeManyThreads) {
  same_results_from_threads(testkit::fallback_runtime());
}

}  // namespace
}  // namespace uav
