// The one bit-depth rule (image_io.hpp input_bit_depth) in every source of frames: image
// directories (stereo, mono), videos (a numbered 16-bit image sequence, side by side or
// whole), both detectors, and `sequence` and `fly` with --input-bits: 12-bit samples in the
// low bits of 16-bit frames keep their contrast, and --input-bits overrides the rule.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "frame_source.hpp"
#include "support/cli_runner.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/mono_detector.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;

// A 12-bit ramp (0..4095 across) in 16-bit samples.
cv::Mat ramp12(int width = 64) {
  cv::Mat m(8, width, CV_16UC1);
  for (int x = 0; x < width; ++x) m.col(x).setTo(x * 4095 / (width - 1));
  return m;
}

double max_of(const cv::Mat& m) {
  double hi = 0;
  cv::minMaxLoc(m, nullptr, &hi);
  return hi;
}

// The first frame of `source`.
cli::SourceFrame first(cli::FrameSource& source) {
  cli::SourceFrame f;
  EXPECT_TRUE(source.next(f));
  return f;
}

TEST(InputBitsSources, DirectoriesKeepTwelveBitContrast) {
  const std::string d = testkit::scratch_dir("input_bits_dirs");
  cv::imwrite(d + "/l.png", ramp12());
  cv::imwrite(d + "/r.png", ramp12());
  for (int bits : {0, 16}) {
    auto stereo = cli::directory_source({d + "/l.png"}, {d + "/r.png"}, bits);
    const cli::SourceFrame s = first(*stereo);
    auto mono = cli::directory_source({d + "/l.png"}, {}, bits);
    const cli::SourceFrame m = first(*mono);
    ASSERT_EQ(s.left.type(), CV_8UC1);
    // Automatic: 12 bits (4095 / 16 = 255); --input-bits 16: the whole 16-bit range (16).
    const double top = bits == 0 ? 255 : 16;
    EXPECT_EQ(s.bits, bits == 0 ? 12 : 16);
    EXPECT_EQ(max_of(s.left), top);
    EXPECT_EQ(max_of(s.right), top);
    EXPECT_EQ(m.bits, s.bits);
    EXPECT_EQ(max_of(m.left), top);
  }
  EXPECT_THROW(cli::directory_source({d + "/l.png"}, {}, 7), Error);
}

TEST(InputBitsSources, VideoFramesKeepTwelveBitContrast) {
  const std::string d = testkit::scratch_dir("input_bits_video");
  cv::Mat sbs;
  cv::hconcat(ramp12(), ramp12() / 2, sbs);  // left 12-bit, right one bit darker
  for (int i = 0; i < 2; ++i) cv::imwrite(d + "/f_" + std::to_string(i) + ".png", sbs);
  const std::string pattern = d + "/f_%d.png";
  auto stereo = cli::video_source(pattern, true, 0);
  cli::SourceFrame f = first(*stereo);
  ASSERT_EQ(f.left.size(), cv::Size(64, 8));
  EXPECT_EQ(f.bits, 12);
  EXPECT_EQ(max_of(f.left), 255);
  EXPECT_EQ(max_of(f.right), 128);  // 2047 / 16: both halves scale alike
  ASSERT_TRUE(stereo->next(f));
  EXPECT_EQ(max_of(f.left), 255);
  auto whole = cli::video_source(pattern, false, 14);
  f = first(*whole);
  EXPECT_EQ(f.left.size(), cv::Size(128, 8));
  EXPECT_EQ(f.bits, 14);
  EXPECT_EQ(max_of(f.left), 64);  // 4095 / 64
  EXPECT_THROW(cli::video_source(d + "/none_%d.png", true, 0), Error);
}

// A rendered pair given as 12-bit samples (x16 in 16 bits) gives both detectors exactly what
// the 8-bit pair gives.
TEST(InputBitsSources, DetectorsReadTwelveBitPairsAsTheirEightBitImages) {
  synth::SynthScene scene = synth::random_scene(1701);
  const synth::SynthCamera cam = synth::SynthCamera::make(cv::Size(160, 120), 112, 0.12);
  const synth::SynthStereo st = synth::render_stereo(scene, cam);
  cv::Mat l16, r16;
  st.left.image.convertTo(l16, CV_16U, 16);
  st.right.image.convertTo(r16, CV_16U, 16);
  Runtime& rt = testkit::fallback_runtime();
  StereoObstacleDetector det(rt, synth::rectified_calibration(cam), StereoParams{});
  const StereoResult a = det.detect(st.left.image, st.right.image), b = det.detect(l16, r16);
  EXPECT_EQ(cv::norm(a.rectified_left, b.rectified_left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.disparity16, b.disparity16, cv::NORM_INF), 0);
  const PinholeCamera pinhole{synth::camera_intrinsics(cam).K, cv::Mat()};
  MonoObstacleDetector mono(rt, pinhole, MonoParams{});
  const Eigen::Isometry3d cur = cam.right_pose();  // the right view: a step sideways
  const MonoResult ma = mono.detect(st.left.image, st.right.image, Eigen::Isometry3d::Identity(),
                                    cur),
                   mb = mono.detect(l16, r16, Eigen::Isometry3d::Identity(), cur);
  EXPECT_EQ(ma.obstacles.size(), mb.obstacles.size());
  EXPECT_EQ(ma.mops_matches.size(), mb.mops_matches.size());
  EXPECT_EQ(ma.sift_matches.size(), mb.sift_matches.size());
  EXPECT_GT(ma.sift_matches.size(), 0u);
  MonoParams bad;
  bad.input_bits = 20;
  EXPECT_THROW(MonoObstacleDetector(rt, pinhole, bad), Error);
}

// `sequence` and `fly` read 16-bit directories by the rule, or with --input-bits, and say in
// summary.json (and frames.jsonl) which depth the frames were read with.
TEST(InputBitsSources, SequenceAndFlyReadSixteenBitDirectories) {
  const std::string d = testkit::scratch_dir("input_bits_cli");
  auto r = testkit::run_cli("synth --sequence 2 --size 160x120 --focal 112 --out " + d + "/f");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string side : {"left", "right"}) {
    fs::create_directories(d + "/" + side);
    for (const auto& e : fs::directory_iterator(d + "/f/" + side)) {
      cv::Mat m16;
      cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE).convertTo(m16, CV_16U, 16);
      cv::imwrite(d + "/" + side + "/" + e.path().filename().string(), m16);
    }
  }
  const std::string frames = " --calib " + d + "/f/calib.yaml --left-dir " + d +
                             "/left --right-dir " + d + "/right --backend fallback";
  for (const int bits : {0, 13}) {
    const std::string opt = bits ? " --input-bits " + std::to_string(bits) : std::string();
    const int expected = bits ? bits : 12;
    r = testkit::run_cli("sequence" + frames + " --poses " + d +
                         "/f/poses.txt --poses-frame camera --up 0,-1,0 --out " + d + "/seq" + opt);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream summary(d + "/seq/summary.json");
    EXPECT_EQ(nlohmann::json::parse(summary)["input_bits"], expected) << "sequence" << opt;
    std::ifstream lines(d + "/seq/frames.jsonl");
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n)
      EXPECT_EQ(nlohmann::json::parse(line)["input_bits"], expected) << line;
    EXPECT_EQ(n, 2);
    r = testkit::run_cli("fly" + frames + " --pose none --matcher sad --duration 20 --out " + d +
                         "/fly" + opt);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream fly(d + "/fly/summary.json");
    const nlohmann::json s = nlohmann::json::parse(fly);
    EXPECT_EQ(s["input_bits"], expected) << "fly" << opt;
    EXPECT_GE(s["processed"].get<int>(), 1);  // the latest-wins feed may drop one under load
  }
}

}  // namespace
}  // namespace uav
