// uavision info / box-filter through the CLI: devices, backend overrides, exit codes.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/cli_runner.hpp"
#include "support/test_support.hpp"

namespace uav {
namespace {

using testkit::run_cli;

TEST(CliOpenCL, InfoListsTheOpenCLDevice) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  auto r = run_cli("info");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(cl->device_name()), std::string::npos) << r.output;
}

TEST(Cli, InfoWithFallbackEnvironmentSaysFallback) {
  auto r = run_cli("info", "UAV_BACKEND=fallback");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("backend: fallback"), std::string::npos) << r.output;
}

TEST(Cli, InfoWithMissingDeviceFailsClearly) {
  auto r = run_cli("info", "UAV_BACKEND=opencl UAV_OPENCL_DEVICE=nosuchdevice");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nosuchdevice"), std::string::npos) << r.output;
}

TEST(Cli, UnknownSubcommandIsUsageError) {
  EXPECT_EQ(run_cli("fly-to-the-moon").exit_code, 2);
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("info --backend cuda").exit_code, 2);
}

TEST(Cli, BoxFilterWritesItsOutputs) {
  const std::string out = testkit::scratch_dir("cli_box");
  auto r = run_cli("box-filter --size 64x48 --ksize 5 --repeat 2 --backend fallback --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"input.png", "box_filter.png", "result.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
}

TEST(Cli, BoxFilterBadArgumentsAreUsageErrors) {
  const std::string out = testkit::scratch_dir("cli_box_bad");
  auto even = run_cli("box-filter --ksize 4 --out " + out);
  EXPECT_EQ(even.exit_code, 2) << even.output;
  EXPECT_NE(even.output.find("ksize"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out + "/result.json"));
  auto size = run_cli("box-filter --size 64by48 --out " + out);
  EXPECT_EQ(size.exit_code, 2) << size.output;
  EXPECT_NE(size.output.find("--size"), std::string::npos);
}

TEST(Cli, MissingInputImageIsRuntimeError) {
  const std::string out = testkit::scratch_dir("cli_box_missing");
  auto r = run_cli("box-filter --in /nonexistent/x.png --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/x.png"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace uav
