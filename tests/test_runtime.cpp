// Runtime: backend choice, environment overrides, strictness, program cache, embedded kernels.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "kernel_sources.hpp"
#include "runtime_impl.hpp"
#include "support/test_support.hpp"
#include "uav/box_filter.hpp"
#include "uav/depth.hpp"
#include "uav/error.hpp"
#include "uav/sad_disparity.hpp"

namespace uav {
namespace {

struct EnvGuard {
  std::string name;
  EnvGuard(const char* n, const char* v) : name(n) { setenv(n, v, 1); }
  ~EnvGuard() { unsetenv(name.c_str()); }
};

TEST(Runtime, FallbackRequested) {
  RuntimeOptions o;
  o.backend = Backend::Fallback;
  Runtime rt(o);
  EXPECT_EQ(rt.backend(), Backend::Fallback);
  EXPECT_FALSE(rt.use_opencl());
  EXPECT_NE(rt.describe().find("fallback"), std::string::npos);
}

TEST(Runtime, EnvironmentSelectsFallbackButExplicitOptionWins) {
  EnvGuard g("UAV_BACKEND", "fallback");
  Runtime by_env{RuntimeOptions{}};
  EXPECT_EQ(by_env.backend(), Backend::Fallback);
  EXPECT_EQ(by_env.reason(), "fallback requested");
  RuntimeOptions no_env;
  no_env.use_env = false;
  no_env.auto_allows_cpu_opencl = true;
  Runtime ignoring(no_env);
  EXPECT_NE(ignoring.reason(), "fallback requested");
}

// The kernel and SIMD variants are read once, when a Runtime is made, and not with use_env off.
TEST(Runtime, VariantsAreReadOnceWhenMade) {
  RuntimeOptions o;
  o.backend = Backend::Fallback;
  Runtime before(o);
  EnvGuard layout("UAV_SAD_LAYOUT", "columns");
  EnvGuard variant("UAV_MATCH_VARIANT", "tiled");
  EnvGuard simd("UAV_MATCH_SIMD", "baseline");
  Runtime after(o);
  o.use_env = false;
  Runtime ignoring(o);
  const Runtime::Impl& b = detail::RuntimeAccess::impl(before);
  const Runtime::Impl& a = detail::RuntimeAccess::impl(after);
  const Runtime::Impl& i = detail::RuntimeAccess::impl(ignoring);
  EXPECT_EQ(b.sad_layout, "");
  EXPECT_EQ(b.match_variant, "");
  EXPECT_FALSE(b.match_simd_baseline);
  EXPECT_EQ(a.sad_layout, "columns");
  EXPECT_EQ(a.match_variant, "tiled");
  EXPECT_TRUE(a.match_simd_baseline);
  EXPECT_EQ(i.sad_layout, "");
  EXPECT_EQ(i.match_variant, "");
  EXPECT_FALSE(i.match_simd_baseline);
}

TEST(Runtime, BadOpenclProfileIsInvalidArgument) {
  EnvGuard g("UAV_OPENCL_PROFILE", "fpga");
  try {
    Runtime rt{RuntimeOptions{}};
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("fpga"), std::string::npos) << e.what();
  }
}

TEST(RuntimeOpenCL, ProfileFromEnvironmentAndOption) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  {
    EnvGuard g("UAV_OPENCL_PROFILE", "gpu");
    Runtime by_env(o);
    EXPECT_EQ(by_env.kernel_profile(), "GPU");
    EXPECT_NE(by_env.describe().find("configured for GPU"), std::string::npos);
    RuntimeOptions explicit_cpu = o;
    explicit_cpu.opencl_profile = "CPU";
    EXPECT_EQ(Runtime(explicit_cpu).kernel_profile(), "CPU");
  }
  o.use_env = false;
  const Runtime own(o);
  std::string own_type;  // without a profile: the type the device reports
  for (const DeviceInfo& d : list_opencl_devices())
    if (d.name == own.device_name()) own_type = d.type;
  EXPECT_FALSE(own_type.empty());
  EXPECT_EQ(own.kernel_profile(), own_type);
  EXPECT_EQ(own.describe().find("configured for"), std::string::npos);
  RuntimeOptions fb;
  fb.backend = Backend::Fallback;
  EXPECT_EQ(Runtime(fb).kernel_profile(), "");
}

// The GPU configuration (vector width 4, aligned vectors, the columns layout of sad_disparity)
// on this device, whatever it reports: the fallback's results, bit for bit. scripts/test.sh
// also runs every OpenCL suite with UAV_OPENCL_PROFILE=gpu.
TEST(RuntimeOpenCL, GpuProfileGivesTheFallbacksResults) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  o.strict = true;
  o.opencl_profile = "gpu";
  Runtime gpu(o);
  Runtime& fb = testkit::fallback_runtime();
  const testkit::GridSize size{131, 67, true};
  const cv::Mat left = testkit::random_image(size, CV_8UC1, 7);
  cv::Mat right = left.clone();
  left(cv::Rect(5, 0, size.width - 5, size.height))
      .copyTo(right(cv::Rect(0, 0, size.width - 5, size.height)));  // 5 px disparity
  cv::Mat a, b;
  box_filter(gpu, left, a, BoxFilterParams{7});
  box_filter(fb, left, b, BoxFilterParams{7});
  EXPECT_EQ(testkit::exact_mismatch(a, b), "");
  SadParams sp;
  sp.num_disparities = 24;
  sp.block_size = 7;
  sad_disparity(gpu, left, right, a, sp);
  sad_disparity(fb, left, right, b, sp);
  EXPECT_EQ(testkit::exact_mismatch(a, b), "");
  EXPECT_GT(cv::countNonZero(b == 5 * 16), 100);  // the shift was found: a real comparison
  cv::Mat za, zb;
  DepthParams dp;
  dp.focal_px = 700.0f;
  dp.baseline_m = 0.12f;
  disparity_to_depth(gpu, b, za, dp);
  disparity_to_depth(fb, b, zb, dp);
  EXPECT_EQ(testkit::exact_mismatch(za, zb), "");
  EXPECT_EQ(gpu.stats().fallback_ops, 0u);
  EXPECT_EQ(gpu.stats().opencl_ops, 3u);
}

TEST(Runtime, BadBackendNameIsInvalidArgument) {
  EnvGuard g("UAV_BACKEND", "cuda");
  try {
    Runtime rt{RuntimeOptions{}};
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("cuda"), std::string::npos);
  }
}

TEST(RuntimeOpenCL, NoSuchDeviceIsAClearError) {
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  o.device = "nosuchdevice";
  try {
    Runtime rt(o);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    EXPECT_NE(std::string(e.what()).find("nosuchdevice"), std::string::npos) << e.what();
  }
}

TEST(RuntimeOpenCL, DeviceFilterFindsTheDevice) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  o.device = cl->device_name().substr(0, 4);
  Runtime rt(o);
  EXPECT_EQ(rt.device_name(), cl->device_name());
  EXPECT_NE(rt.describe().find("opencl"), std::string::npos);
}

TEST(RuntimeOpenCL, StrictRefusesToFallBack) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  try {
    detail::note_fallback(*cl, "some_op");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    EXPECT_NE(std::string(e.what()).find("some_op"), std::string::npos);
  }
}

TEST(RuntimeOpenCL, ProgramBuiltOncePerProcess) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  Runtime a(o), b(o);
  cv::Mat src(40, 30, CV_32FC1, cv::Scalar(1)), dst;
  box_filter(a, src, dst, BoxFilterParams{3});
  box_filter(a, src, dst, BoxFilterParams{5});
  box_filter(b, src, dst, BoxFilterParams{3});
  EXPECT_LE(a.stats().programs_built, 1u);
  EXPECT_EQ(b.stats().programs_built, 0u);  // same device, same source, same options
  EXPECT_EQ(a.stats().opencl_ops, 2u);
}

TEST(RuntimeOpenCL, SyncModeFromEnvironment) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  EnvGuard g("UAV_CL_SYNC", "1");
  RuntimeOptions o;
  o.backend = Backend::OpenCL;
  Runtime rt(o);
  EXPECT_TRUE(rt.synchronous());
  cv::Mat src(20, 20, CV_8UC1, cv::Scalar(9)), dst;
  box_filter(rt, src, dst, BoxFilterParams{3});
  EXPECT_EQ(cv::countNonZero(dst != 9), 0);
}

TEST(EmbeddedKernels, MatchTheFilesOnDisk) {
  std::set<std::string> embedded;
  for (const kernels::KernelSource* k : kernels::kAll) {
    embedded.insert(k->name);
    std::ifstream f(std::string(UAV_SOURCE_DIR) + "/kernels/" + k->name + ".cl", std::ios::binary);
    ASSERT_TRUE(f) << k->name;
    std::stringstream s;
    s << f.rdbuf();
    EXPECT_EQ(s.str(), std::string(k->text, k->size)) << k->name;
    EXPECT_EQ(std::string(k->sha1).size(), 40u);
  }
  // Every kernel file is in UAV_KERNEL_FILES (the list is explicit, so this catches a miss).
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(UAV_SOURCE_DIR) + "/kernels"))
    if (e.path().extension() == ".cl") {
      EXPECT_EQ(embedded.count(e.path().stem().string()), 1u) << e.path() << " is not embedded";
    }
}

}  // namespace
}  // namespace uav
