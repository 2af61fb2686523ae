// Result file formats: PFM round trip and byte layout, bad PFMs, PLY headers and bodies,
// 16-bit disparity PNG, disparity / depth readers, colour disparity, and the file scorer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/disparity_file_eval.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"

namespace uav {
namespace {

using testkit::expect_error;
using testkit::write_text_file;

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(FormatsPfm, RoundTripKeepsEveryValue) {
  const std::string dir = testkit::scratch_dir("pfm_roundtrip");
  cv::Mat m(7, 13, CV_32FC1);
  cv::RNG rng(3);
  rng.fill(m, cv::RNG::UNIFORM, -100.0, 100.0);
  m.at<float>(0, 0) = 0;
  m.at<float>(6, 12) = std::numeric_limits<float>::infinity();
  write_pfm(dir + "/a.pfm", m);
  const cv::Mat r = read_pfm(dir + "/a.pfm");
  ASSERT_EQ(r.type(), CV_32FC1);
  ASSERT_EQ(r.size(), m.size());
  EXPECT_EQ(std::memcmp(r.data, m.data, m.total() * 4), 0);
  // A non-continuous ROI and a non-float input.
  cv::Mat big(20, 30, CV_32FC1, cv::Scalar(5));
  cv::Mat roi = big(cv::Rect(3, 2, 11, 9));
  roi.at<float>(0, 0) = 1.5f;
  write_pfm(dir + "/roi.pfm", roi);
  EXPECT_EQ(testkit::max_abs_diff(read_pfm(dir + "/roi.pfm"), roi), 0);
  cv::Mat u16(4, 5, CV_16UC1, cv::Scalar(300));
  write_pfm(dir + "/u16.pfm", u16);
  EXPECT_EQ(read_pfm(dir + "/u16.pfm").at<float>(3, 4), 300.0f);
}

TEST(FormatsPfm, LayoutIsMiddleburyBottomRowFirstLittleEndian) {
  const std::string dir = testkit::scratch_dir("pfm_layout");
  cv::Mat m = (cv::Mat_<float>(2, 3) << 1, 2, 3, 4, 5, 6);
  write_pfm(dir + "/m.pfm", m);
  const std::string b = read_bytes(dir + "/m.pfm");
  const std::string header = "Pf\n3 2\n-1\n";
  ASSERT_EQ(b.size(), header.size() + 6 * 4);
  EXPECT_EQ(b.substr(0, header.size()), header);
  float first = 0;
  std::memcpy(&first, b.data() + header.size(), 4);
  EXPECT_EQ(first, 4.0f);  // bottom row first
  // A big-endian file (positive scale) with the same values reads the same.
  std::string be = "Pf\n3 2\n1.0\n";
  for (float v : {4.f, 5.f, 6.f, 1.f, 2.f, 3.f}) {
    unsigned char c[4];
    std::memcpy(c, &v, 4);
    be += std::string{char(c[3]), char(c[2]), char(c[1]), char(c[0])};
  }
  write_text_file(dir, "be.pfm", be);
  EXPECT_EQ(testkit::max_abs_diff(read_pfm(dir + "/be.pfm"), m), 0);
}

TEST(FormatsPfm, BadFilesNameTheFile) {
  const std::string dir = testkit::scratch_dir("pfm_bad");
  expect_error([&] { read_pfm(dir + "/none.pfm"); }, ErrorCode::Io, {"none.pfm", "no such file"});
  expect_error([&] { read_pfm(write_text_file(dir, "p6.pfm", "P6\n1 1\n255\nabc")); },
               ErrorCode::Io, {"p6.pfm", "not a PFM"});
  expect_error([&] { read_pfm(write_text_file(dir, "pf.pfm", "PF\n1 1\n-1\n123456789012")); },
               ErrorCode::Io, {"pf.pfm", "colour"});
  expect_error([&] { read_pfm(write_text_file(dir, "size.pfm", "Pf\n0 4\n-1\n")); }, ErrorCode::Io,
               {"size.pfm", "bad size"});
  expect_error([&] { read_pfm(write_text_file(dir, "word.pfm", "Pf\nab 4\n-1\n")); }, ErrorCode::Io,
               {"word.pfm", "bad size"});
  expect_error([&] { read_pfm(write_text_file(dir, "scale.pfm", "Pf\n1 1\n0\nabcd")); },
               ErrorCode::Io, {"scale.pfm", "bad scale"});
  expect_error([&] { read_pfm(write_text_file(dir, "short.pfm", "Pf\n2 2\n-1\nabcdefgh")); },
               ErrorCode::Io, {"short.pfm", "truncated"});
  expect_error([&] { write_pfm(dir + "/c3.pfm", cv::Mat(2, 2, CV_32FC3)); },
               ErrorCode::InvalidArgument, {"c3.pfm", "one-channel"});
  expect_error([&] { write_pfm(dir + "/nodir/x.pfm", cv::Mat(2, 2, CV_32FC1)); }, ErrorCode::Io,
               {"x.pfm"});
}

TEST(FormatsPly, BinaryHeaderAndBody) {
  const std::string dir = testkit::scratch_dir("ply_binary");
  const std::vector<cv::Point3f> pts{{1, 2, 3}, {-1.5f, 0.25f, 8}};
  const std::vector<cv::Vec3b> bgr{{10, 20, 30}, {1, 2, 3}};
  write_ply(dir + "/c.ply", pts, bgr);
  const std::string b = read_bytes(dir + "/c.ply");
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by uavision\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nend_header\n";
  ASSERT_EQ(b.size(), header.size() + 2 * 15);
  EXPECT_EQ(b.substr(0, header.size()), header);
  float xyz[3];
  std::memcpy(xyz, b.data() + header.size() + 15, 12);
  EXPECT_EQ(xyz[0], -1.5f);
  EXPECT_EQ(xyz[2], 8.0f);
  EXPECT_EQ(int(static_cast<unsigned char>(b[header.size() + 12])), 30);  // red first
  EXPECT_EQ(int(static_cast<unsigned char>(b[header.size() + 14])), 10);
  expect_error([&] { write_ply(dir + "/bad.ply", pts, {bgr[0]}); }, ErrorCode::InvalidArgument,
               {"bad.ply", "colours"});
}

TEST(FormatsPly, AsciiAndPointImage) {
  const std::string dir = testkit::scratch_dir("ply_ascii");
  write_ply(dir + "/a.ply", {{1, 2, 3}}, {}, false);
  EXPECT_EQ(read_bytes(dir + "/a.ply"),
            "ply\nformat ascii 1.0\ncomment written by uavision\nelement vertex 1\n"
            "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
  cv::Mat xyz(2, 3, CV_32FC3, cv::Scalar(0.5, 0.5, 2));
  xyz.at<cv::Vec3f>(0, 1) = cv::Vec3f(0, 0, std::numeric_limits<float>::infinity());
  xyz.at<cv::Vec3f>(1, 2) = cv::Vec3f(0, 0, -1);
  cv::Mat grey(2, 3, CV_8UC1, cv::Scalar(77));
  cv::Mat mask(2, 3, CV_8UC1, cv::Scalar(255));
  mask.at<uchar>(1, 0) = 0;
  EXPECT_EQ(write_ply_image(dir + "/img.ply", xyz, grey, mask, false), 3u);
  const std::string t = read_bytes(dir + "/img.ply");
  EXPECT_NE(t.find("element vertex 3\n"), std::string::npos);
  EXPECT_NE(t.find("0.5 0.5 2 77 77 77\n"), std::string::npos);
  expect_error([&] { write_ply_image(dir + "/x.ply", cv::Mat(2, 2, CV_32FC1), cv::Mat()); },
               ErrorCode::InvalidArgument, {"x.ply", "CV_32FC3"});
}

TEST(FormatsDisparity, Png16RoundTripAndConventions) {
  const std::string dir = testkit::scratch_dir("disp16");
  cv::Mat s16 = (cv::Mat_<short>(1, 4) << 16 * 20 + 3, -16, 0, 16 * 100);
  write_disparity16_png(dir + "/s.png", s16);
  const cv::Mat raw = read_image_raw(dir + "/s.png");
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<ushort>(0, 0), 323);
  EXPECT_EQ(raw.at<ushort>(0, 1), 0);  // invalid -> 0
  const cv::Mat d = read_disparity_image(dir + "/s.png");
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 323.0f / 16);
  EXPECT_FLOAT_EQ(d.at<float>(0, 3), 100.0f);
  cv::Mat f = (cv::Mat_<float>(1, 4) << 12.5f, std::nanf(""), -3.f, 5000.f);
  write_disparity16_png(dir + "/f.png", f);
  const cv::Mat g = read_disparity_image(dir + "/f.png");
  EXPECT_FLOAT_EQ(g.at<float>(0, 0), 12.5f);
  EXPECT_EQ(g.at<float>(0, 1), 0.0f);
  EXPECT_EQ(g.at<float>(0, 2), 0.0f);
  EXPECT_FLOAT_EQ(g.at<float>(0, 3), 65535.0f / 16);  // saturated
  // PFM: as stored (inf -> 0); 8-bit needs a scale.
  write_pfm(dir + "/d.pfm", f);
  const cv::Mat p = read_disparity_image(dir + "/d.pfm");
  EXPECT_EQ(p.at<float>(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(p.at<float>(0, 0), 12.5f);
  write_image(dir + "/u8.png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(40)));
  expect_error([&] { read_disparity_image(dir + "/u8.png"); }, ErrorCode::InvalidArgument,
               {"u8.png", "scale"});
  EXPECT_FLOAT_EQ(read_disparity_image(dir + "/u8.png", 8).at<float>(1, 1), 5.0f);
  expect_error([&] { write_disparity16_png(dir + "/x.png", cv::Mat(2, 2, CV_8UC1)); },
               ErrorCode::InvalidArgument, {"x.png"});
}

TEST(FormatsDisparity, MiddleburyGroundTruthReads) {
  UAV_DATA_OR_SKIP(gt, "middlebury/tsukuba/disp2.png");
  const cv::Mat d = read_disparity_image(gt, 16);
  double lo = 0, hi = 0;
  cv::minMaxLoc(d, &lo, &hi);
  EXPECT_EQ(lo, 0.0);  // unknown border
  EXPECT_GT(hi, 10.0);
  EXPECT_LT(hi, 16.0);  // tsukuba disparities are 0..15
}

TEST(FormatsDepth, PfmMetresAndPngMillimetres) {
  const std::string dir = testkit::scratch_dir("depth");
  cv::Mat mm = (cv::Mat_<ushort>(1, 3) << 1500, 0, 65000);
  write_image(dir + "/d.png", mm);
  const cv::Mat m = read_depth_image(dir + "/d.png");
  EXPECT_FLOAT_EQ(m.at<float>(0, 0), 1.5f);
  EXPECT_EQ(m.at<float>(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(read_depth_image(dir + "/d.png", 5000).at<float>(0, 0), 0.3f);
  cv::Mat f = (cv::Mat_<float>(1, 2) << 2.25f, std::numeric_limits<float>::infinity());
  write_pfm(dir + "/d.pfm", f);
  const cv::Mat p = read_depth_image(dir + "/d.pfm");
  EXPECT_FLOAT_EQ(p.at<float>(0, 0), 2.25f);
  EXPECT_EQ(p.at<float>(0, 1), 0.0f);
  write_image(dir + "/u8.png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)));
  expect_error([&] { read_depth_image(dir + "/u8.png"); }, ErrorCode::Io, {"u8.png", "16-bit"});
  expect_error([&] { read_depth_image(dir + "/none.png"); }, ErrorCode::Io, {"none.png"});
}

TEST(FormatsDisparity, ColorizeMarksInvalidBlack) {
  cv::Mat d = (cv::Mat_<float>(1, 4) << 0, 10, 20, std::nanf(""));
  const cv::Mat c = colorize_disparity(d);
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 3), cv::Vec3b(0, 0, 0));
  EXPECT_NE(c.at<cv::Vec3b>(0, 1), c.at<cv::Vec3b>(0, 2));
  EXPECT_NE(c.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
  cv::Mat s16;
  d.convertTo(s16, CV_16S, 16);
  s16.at<short>(0, 3) = -16;
  EXPECT_EQ(testkit::max_abs_diff(colorize_disparity(s16), c), 0);
}

TEST(DisparityFileEval, CountsBadPixelsAndDensity) {
  cv::Mat gt = (cv::Mat_<float>(1, 6) << 10, 10, 10, 10, 0, 10);
  cv::Mat d = (cv::Mat_<float>(1, 6) << 10.5f, 11.5f, 13, 0, 5, 10);
  const DisparityFileScore s = evaluate_disparity_maps(d, gt);
  EXPECT_EQ(s.gt_pixels, 5);
  EXPECT_EQ(s.estimated_pixels, 4);
  EXPECT_DOUBLE_EQ(s.density, 0.8);
  EXPECT_DOUBLE_EQ(s.bad1, 0.5);   // 11.5 and 13
  EXPECT_DOUBLE_EQ(s.bad2, 0.25);  // 13
  EXPECT_DOUBLE_EQ(s.mean_abs_error, (0.5 + 1.5 + 3) / 4);
  const DisparityFileScore b = evaluate_disparity_maps(d, gt, 2);
  EXPECT_EQ(b.gt_pixels, 3);
  EXPECT_DOUBLE_EQ(b.bad2, 1.0 / 2);
  expect_error([&] { evaluate_disparity_maps(d, gt.colRange(0, 5).clone()); },
               ErrorCode::InvalidArgument, {"6x1", "5x1"});
  expect_error([&] { evaluate_disparity_maps(d, gt, -1); }, ErrorCode::InvalidArgument,
               {"left_border"});
}

}  // namespace
}  // namespace uav
