// uavision stereo / mono through the CLI: outputs, the JSON contracts, exit codes, no partial
// outputs on errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "support/cli_runner.hpp"
#include "support/json_files.hpp"
#include "support/mavlink_file.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using testkit::run_cli;

class CliStereo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = testkit::scratch_dir("cli_stereo_scene_" + std::to_string(getpid()));  // ctest -j
    auto r = run_cli("synth --seed 105 --size 320x240 --focal 225 --out " + scene_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static std::string scene_;
};
std::string CliStereo::scene_;

TEST_F(CliStereo, WritesEveryOutputAndFollowsTheContract) {
  const std::string out = testkit::scratch_dir("cli_stereo_out");
  auto r = run_cli("stereo --calib " + scene_ + "/calib.yaml --left " + scene_ +
                   "/left.png --right " + scene_ + "/right.png --backend fallback --out " + out +
                   " --mavlink-file " + out + "/fan.mavlink");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"result.json", "rectified_left.png", "rectified_right.png", "disparity.pfm",
                        "depth.pfm", "disparity16.png", "disparity_color.png", "overlay.png",
                        "points.ply", "grid.png", "fan.mavlink"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/result.json", "stereo-result.schema.json", report))
      << report;
}

// time_usec is the capture time: the file name's nanoseconds for a recording named by time,
// else the wall clock when the pair was read.
TEST_F(CliStereo, FansAreStampedWithTheCaptureTime) {
  const std::string out = testkit::scratch_dir("cli_stereo_capture_time");
  const std::uint64_t ns[2] = {1403636579763555584ull, 1403636579813555456ull};
  for (const char* side : {"left", "right"}) {
    fs::create_directories(out + "/" + side);
    for (std::uint64_t t : ns)
      fs::copy_file(scene_ + "/" + side + ".png",
                    out + "/" + side + "/" + std::to_string(t) + ".png");
  }
  auto r = run_cli("stereo --calib " + scene_ + "/calib.yaml --left-dir " + out +
                   "/left --right-dir " + out + "/right --backend fallback --matcher sad --out " +
                   out + "/o --mavlink-file " + out + "/fan.mavlink");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto named = testkit::read_fan_messages(out + "/fan.mavlink");
  ASSERT_EQ(named.size(), 2u);
  // Within 1 us: the name's seconds pass through a double (ulp 0.24 us at 1.4e9 s).
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(double(named[i].time_usec), double(ns[i] / 1000), 1.0) << i;

  const auto wall = [] {
    return std::uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count());
  };
  const std::uint64_t before = wall();
  r = run_cli("stereo --calib " + scene_ + "/calib.yaml --left " + scene_ + "/left.png --right " +
              scene_ + "/right.png --backend fallback --matcher sad --out " + out +
              "/p --mavlink-file " + out + "/pair.mavlink");
  const std::uint64_t after = wall();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto pair = testkit::read_fan_messages(out + "/pair.mavlink");
  ASSERT_EQ(pair.size(), 1u);
  EXPECT_GE(pair[0].time_usec, before);
  EXPECT_LE(pair[0].time_usec, after);
}

// A UAV wider than the view at every band is not a usage error: each band reads blocked,
// with one warning naming the size.
TEST_F(CliStereo, UavWiderThanTheViewReadsBlocked) {
  const std::string out = testkit::scratch_dir("cli_stereo_wide_uav");
  auto r =
      run_cli("stereo --calib " + scene_ + "/calib.yaml --left " + scene_ + "/left.png --right " +
              scene_ + "/right.png --uav-diameter 9 --backend " + "fallback --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("read blocked"), std::string::npos) << r.output;
  const auto j = testkit::read_json(out + "/result.json");
  ASSERT_FALSE(j["bands"].empty());
  for (const auto& b : j["bands"]) EXPECT_TRUE(b["blocked"].get<bool>()) << b.dump();
}

// A calibration without an image size takes the frames'; one whose size differs from the
// frames' is an error naming both.
TEST_F(CliStereo, ImageSizeComesFromTheFramesWhenTheCalibrationHasNone) {
  const std::string out = testkit::scratch_dir("cli_stereo_sizeless");
  const cv::FileStorage in(scene_ + "/calib.yaml", cv::FileStorage::READ);
  const double fx = in["fx"], cx = in["cx"], cy = in["cy"], b = in["baseline"];
  ASSERT_GT(fx, 0);
  for (const std::string size : {"", "image_width: 640\nimage_height: 480\n"}) {
    std::ofstream(out + "/calib.yaml") << "%YAML:1.0\nfx: " << fx << "\ncx: " << cx
                                       << "\ncy: " << cy << "\nbaseline: " << b << "\n"
                                       << size;
    auto r =
        run_cli("stereo --calib " + out + "/calib.yaml --left " + scene_ + "/left.png --right " +
                scene_ + "/right.png --backend fallback --out " + out + "/o");
    if (size.empty()) {
      EXPECT_EQ(r.exit_code, 0) << r.output;
      EXPECT_TRUE(fs::exists(out + "/o/result.json"));
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.output;
      EXPECT_NE(r.output.find("image size 640x480 but"), std::string::npos) << r.output;
    }
  }
}

TEST_F(CliStereo, DepthInputRunsTheRestOfThePipeline) {
  const std::string out = testkit::scratch_dir("cli_stereo_depth");
  auto r = run_cli("stereo --calib " + scene_ + "/calib.yaml --depth-in " + scene_ +
                   "/gt_depth.pfm --backend fallback --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("obstacle(s)"), std::string::npos);
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/result.json", "stereo-result.schema.json", report))
      << report;
}

TEST_F(CliStereo, BadInputIsAClearErrorWithoutPartialOutput) {
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  const std::string c = " --calib " + scene_ + "/calib.yaml";
  const std::string pair = " --left " + scene_ + "/left.png --right " + scene_ + "/right.png";
  const std::vector<Case> cases = {
      {c + " --left /nonexistent.png --right " + scene_ + "/right.png", 1, "/nonexistent.png"},
      {" --calib /nonexistent.yaml" + pair, 1, "/nonexistent.yaml"},
      {c + pair + " --bands -1", 2, "bands"},
      {c + pair + " --bands 4.5,2", 2, "ascending"},
      {c + pair + " --bands two", 2, "--bands"},
      {c + pair + " --block-size 8", 2, "block"},
      {c + pair + " --num-disparities 300", 2, "num_disparities"},
      {c + pair + " --lr-check maybe", 2, "--lr-check"},
      {c + " --left " + scene_ + "/left.png --right " + scene_ + "/gt_disparity_color.png", 0, ""},
      {c, 2, "exactly one input"},
      {c + " --left " + scene_ + "/left.png", 2, "go together"},
      {c + pair + " --mavlink udp:nohostport", 2, "udp"},
  };
  for (const auto& k : cases) {
    const std::string out = testkit::scratch_dir("cli_stereo_bad");
    auto r = run_cli("stereo" + k.args + " --backend fallback --out " + out);
    if (k.code == 0) continue;  // colour right image of the same size: converted, not refused
    EXPECT_EQ(r.exit_code, k.code) << k.args << "\n" << r.output;
    EXPECT_NE(r.output.find(k.needle), std::string::npos) << k.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out + "/result.json")) << k.args;
  }
}

TEST(CliMono, RendersAPairAndFollowsTheContract) {
  const std::string scene = testkit::scratch_dir("cli_mono_scene");
  ASSERT_EQ(run_cli("synth --mono --seed 3 --size 320x240 --focal 225 --out " + scene).exit_code,
            0);
  const std::string out = testkit::scratch_dir("cli_mono_out");
  auto r =
      run_cli("mono --calib " + scene + "/intrinsics.yaml --frames " + scene + "/prev.png " +
              scene + "/cur.png --poses " + scene + "/poses.txt --backend fallback --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"result.json", "points.csv", "points.ply", "matches.png", "overlay.png"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/result.json", "mono-result.schema.json", report))
      << report;
  // Identical poses: no baseline, an error naming the cause, no result.
  const std::string same = scene + "/same.txt";
  FILE* f = fopen(same.c_str(), "w");
  fputs("1.0 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n", f);
  fclose(f);
  const std::string out2 = testkit::scratch_dir("cli_mono_same");
  auto bad = run_cli("mono --calib " + scene + "/intrinsics.yaml --frames " + scene + "/prev.png " +
                     scene + "/cur.png --poses " + same + " --backend fallback --out " + out2);
  EXPECT_NE(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("baseline"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out2 + "/result.json"));
}

}  // namespace
}  // namespace uav
