// uavision synth and eval-stereo through the CLI: every output readable by the library's
// readers and consistent, ground truth scored against itself, and bad arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "support/cli_runner.hpp"
#include "support/json_files.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"
#include "uav/poses.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using testkit::run_cli;

using testkit::read_json;

TEST(CliSynth, StereoOutputsAreReadableAndConsistent) {
  const std::string out = testkit::scratch_dir("cli_synth_stereo");
  auto r = run_cli("synth --out " + out + " --seed 5 --size 320x240 --focal 225 --baseline 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"left.png", "right.png", "calib.yaml", "gt_disparity.pfm", "gt_depth.pfm",
                        "gt_disparity_color.png", "obstacles.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const StereoCalibration c = read_stereo_calibration(out + "/calib.yaml");
  EXPECT_TRUE(c.rectified);
  EXPECT_DOUBLE_EQ(c.left.K(0, 0), 225);
  EXPECT_DOUBLE_EQ(c.left.K(0, 2), 159.5);
  EXPECT_DOUBLE_EQ(c.T[0], -0.1);
  EXPECT_EQ(c.left.image_size, cv::Size(320, 240));
  EXPECT_EQ(read_image_gray(out + "/left.png").size(), cv::Size(320, 240));
  const cv::Mat d = read_pfm(out + "/gt_disparity.pfm"), z = read_pfm(out + "/gt_depth.pfm");
  ASSERT_EQ(d.size(), cv::Size(320, 240));
  for (int y = 0; y < 240; y += 3)
    for (int x = 0; x < 320; x += 3)
      if (z.at<float>(y, x) > 0) {
        ASSERT_NEAR(d.at<float>(y, x) * z.at<float>(y, x), 22.5, 1e-4);
      }
  const auto j = read_json(out + "/obstacles.json");
  ASSERT_TRUE(j["obstacles"].is_array());
  ASSERT_GE(j["obstacles"].size(), 3u);
  EXPECT_EQ(j["bands_m"][1].get<double>(), 4.5);
  std::set<std::string> kinds{"box", "pole", "frame"};
  for (const auto& o : j["obstacles"]) {
    EXPECT_TRUE(kinds.count(o["kind"].get<std::string>())) << o.dump();
    ASSERT_EQ(o["bbox_px"].size(), 4u);
    ASSERT_EQ(o["centroid_m"].size(), 3u);
    if (o["visible"].get<bool>()) {
      EXPECT_GT(o["area_px"].get<int>(), 0);
      EXPECT_GE(o["median_distance_m"].get<double>(), o["min_distance_m"].get<double>());
      const double zmin = o["min_distance_m"].get<double>();
      EXPECT_EQ(o["in_bands"][0].get<bool>(), zmin < 2.0);
      // The depth map agrees at the reported box.
      const auto b = o["bbox_px"];
      double lo = 0;
      cv::minMaxLoc(z(cv::Rect(b[0], b[1], b[2], b[3])), &lo);
      EXPECT_LE(lo, zmin + 1e-4);
    }
  }
}

TEST(CliSynth, MonoWritesTheMovingCameraPair) {
  const std::string out = testkit::scratch_dir("cli_synth_mono");
  auto r = run_cli("synth --mono --out " + out + " --seed 2 --size 320x240 --focal 225");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"prev.png", "cur.png", "poses.txt", "gt_depth_prev.pfm", "gt_depth_cur.pfm",
                        "intrinsics.yaml", "obstacles.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto poses = read_tum_trajectory(out + "/poses.txt");
  ASSERT_EQ(poses.size(), 2u);
  const double step = (poses[1].p - poses[0].p).norm();
  EXPECT_GE(step, 0.2);
  EXPECT_LE(step, 0.5);
  const CameraIntrinsics k = read_camera_intrinsics(out + "/intrinsics.yaml");
  EXPECT_DOUBLE_EQ(k.K(1, 1), 225);
  EXPECT_EQ(k.image_size, cv::Size(320, 240));
  EXPECT_EQ(read_depth_image(out + "/gt_depth_cur.pfm").size(), cv::Size(320, 240));
  EXPECT_TRUE(read_json(out + "/obstacles.json")["obstacles"].is_array());
}

TEST(CliSynth, SequenceFramesAreNamedByTimestamp) {
  const std::string out = testkit::scratch_dir("cli_synth_seq");
  auto r = run_cli("synth --sequence 3 --out " + out + " --size 160x120 --focal 112");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto poses = read_tum_trajectory(out + "/poses.txt");
  ASSERT_EQ(poses.size(), 3u);
  std::vector<std::string> left, right;
  for (const auto& e : fs::directory_iterator(out + "/left")) left.push_back(e.path().filename());
  for (const auto& e : fs::directory_iterator(out + "/right")) right.push_back(e.path().filename());
  std::sort(left.begin(), left.end());
  std::sort(right.begin(), right.end());
  ASSERT_EQ(left.size(), 3u);
  EXPECT_EQ(left, right);
  for (std::size_t i = 0; i < 3; ++i) {
    const long long ns = std::stoll(left[i]);
    EXPECT_EQ(left[i], std::to_string(ns) + ".png");
    EXPECT_NEAR(poses[i].t, double(ns) * 1e-9, 1e-6);
  }
  EXPECT_TRUE(read_stereo_calibration(out + "/calib.yaml").rectified);
  EXPECT_TRUE(read_json(out + "/course.json")["obstacles"].is_array());
}

// --mono --sequence: the left camera alone, the same images as the stereo flight's left/.
TEST(CliSynth, MonoSequenceRendersTheLeftFramesWithIntrinsics) {
  const std::string stereo = testkit::scratch_dir("cli_synth_seq_stereo");
  const std::string mono = testkit::scratch_dir("cli_synth_seq_mono");
  const std::string common = " --sequence 2 --size 160x120 --focal 112 --out ";
  ASSERT_EQ(run_cli("synth" + common + stereo).exit_code, 0);
  auto r = run_cli("synth --mono" + common + mono);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(mono + "/left"));
  EXPECT_EQ(read_camera_intrinsics(mono + "/intrinsics.yaml").image_size, cv::Size(160, 120));
  ASSERT_EQ(read_tum_trajectory(mono + "/poses.txt").size(), 2u);
  for (const auto& e : fs::directory_iterator(stereo + "/left")) {
    const std::string name = e.path().filename().string();
    ASSERT_TRUE(fs::exists(mono + "/frames/" + name)) << name;
    EXPECT_EQ(testkit::exact_mismatch(read_image_gray(mono + "/frames/" + name),
                                      read_image_gray(e.path().string())),
              "")
        << name;
  }
}

TEST(CliSynth, BadArgumentsAreUsageErrors) {
  const std::string out = testkit::scratch_dir("cli_synth_bad");
  auto size = run_cli("synth --size 10x10 --out " + out);
  EXPECT_EQ(size.exit_code, 2) << size.output;
  EXPECT_NE(size.output.find("--size"), std::string::npos) << size.output;
  EXPECT_EQ(run_cli("synth --baseline 0 --out " + out).exit_code, 2);
  EXPECT_EQ(run_cli("synth").exit_code, 2);  // --out is required
  EXPECT_FALSE(fs::exists(out + "/left.png"));
}

TEST(CliEvalStereo, GroundTruthAgainstItselfIsPerfect) {
  const std::string out = testkit::scratch_dir("cli_eval");
  ASSERT_EQ(run_cli("synth --out " + out + " --seed 3 --size 320x240 --focal 225").exit_code, 0);
  const std::string gt = out + "/gt_disparity.pfm";
  auto r = run_cli("eval-stereo --disparity " + gt + " --gt " + gt);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bad-1: 0.000000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad-2: 0.000000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("density: 1.000000"), std::string::npos) << r.output;
  // The 16-bit PNG (x16) of the same map, as an estimate and as ground truth.
  const cv::Mat d = read_pfm(gt);
  write_disparity16_png(out + "/gt16.png", d);
  auto png = run_cli("eval-stereo --json --disparity " + out + "/gt16.png --gt " + gt);
  ASSERT_EQ(png.exit_code, 0) << png.output;
  const auto j = nlohmann::json::parse(png.output);
  EXPECT_EQ(j["bad1"].get<double>(), 0.0);
  EXPECT_EQ(j["density"].get<double>(), 1.0);
  EXPECT_LE(j["mean_abs_error_px"].get<double>(), 1.0 / 32 + 1e-6);
  // Half the pixels 1.5 px off: bad-1 = 0.5, bad-2 = 0; a missing quarter lowers density.
  cv::Mat e = d.clone();
  for (int y = 0; y < e.rows; ++y)
    for (int x = 0; x < e.cols; ++x) {
      if (x % 2) e.at<float>(y, x) += 1.5f;
      if (y % 4 == 0) e.at<float>(y, x) = 0;
    }
  write_pfm(out + "/e.pfm", e);
  auto off = run_cli("eval-stereo --json --disparity " + out + "/e.pfm --gt " + out +
                     "/gt16.png --gt-scale 16 --left-border 10");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  const auto k = nlohmann::json::parse(off.output);
  EXPECT_NEAR(k["bad1"].get<double>(), 0.5, 0.01);
  EXPECT_EQ(k["bad2"].get<double>(), 0.0);
  EXPECT_NEAR(k["density"].get<double>(), 0.75, 0.01);
}

TEST(CliEvalStereo, ErrorsNameTheFiles) {
  const std::string out = testkit::scratch_dir("cli_eval_bad");
  write_pfm(out + "/a.pfm", cv::Mat(4, 5, CV_32FC1, cv::Scalar(3)));
  write_pfm(out + "/b.pfm", cv::Mat(4, 6, CV_32FC1, cv::Scalar(3)));
  write_image(out + "/u8.png", cv::Mat(4, 5, CV_8UC1, cv::Scalar(24)));
  auto missing = run_cli("eval-stereo --disparity " + out + "/none.pfm --gt " + out + "/a.pfm");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("none.pfm"), std::string::npos) << missing.output;
  // Found after parsing (the files' contents): runtime failures.
  auto size = run_cli("eval-stereo --disparity " + out + "/a.pfm --gt " + out + "/b.pfm");
  EXPECT_EQ(size.exit_code, 1) << size.output;
  EXPECT_NE(size.output.find("b.pfm"), std::string::npos) << size.output;
  auto scale = run_cli("eval-stereo --disparity " + out + "/a.pfm --gt " + out + "/u8.png");
  EXPECT_EQ(scale.exit_code, 1) << scale.output;
  EXPECT_NE(scale.output.find("u8.png"), std::string::npos) << scale.output;
  auto ok =
      run_cli("eval-stereo --disparity " + out + "/a.pfm --gt " + out + "/u8.png --gt-scale 8");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("bad-1: 0.000000"), std::string::npos) << ok.output;
  EXPECT_EQ(run_cli("eval-stereo --gt " + out + "/a.pfm").exit_code, 2);
}

}  // namespace
}  // namespace uav
