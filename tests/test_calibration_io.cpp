// Calibration readers and writers: OpenCV stereo YAML/XML, EuRoC sensor.yaml pairs (real
// files), the rectified fx cx cy baseline form, mono intrinsics, and every bad-input case.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"

namespace uav {
namespace {

using testkit::expect_error;
using testkit::write_text_file;

std::string mat(int rows, int cols, const std::string& data, const std::string& dt = "d") {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: " + dt + "\n   data: [ " + data + " ]";
}

// An OpenCV stereo calibration as stereoCalibrate output is saved; `edit` replaces fields
// (an empty value removes the field).
std::string opencv_yaml(const std::map<std::string, std::string>& edit = {}) {
  std::vector<std::pair<std::string, std::string>> f{
      {"image_width", "640"},
      {"image_height", "480"},
      {"K1", mat(3, 3, "500., 0., 320.5, 0., 501., 240.25, 0., 0., 1.")},
      {"D1", mat(1, 5, "-0.1, 0.01, 0.001, -0.002, 0.")},
      {"K2", mat(3, 3, "505., 0., 318., 0., 504., 242., 0., 0., 1.")},
      {"D2", mat(1, 5, "-0.12, 0.02, 0., 0.001, 0.")},
      {"R", mat(3, 3,
                "0.9999500004166653, 0., 0.009999833334166664, 0., 1., 0., "
                "-0.009999833334166664, 0., 0.9999500004166653")},
      {"T", mat(3, 1, "-0.12, 0.001, 0.002")}};
  std::string out = "%YAML:1.0\n---\n";
  for (auto& [k, v] : f) {
    auto it = edit.find(k);
    const std::string value = it == edit.end() ? v : it->second;
    if (!value.empty()) out += k + ": " + value + "\n";
  }
  for (auto& [k, v] : edit) {
    bool known = false;
    for (auto& kv : f) known |= kv.first == k;
    if (!known && !v.empty()) out += k + ": " + v + "\n";
  }
  return out;
}

constexpr const char* kEurocMav = "euroc_v1_01_easy/clip/mav0";

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(CalibrationIo, ReadsOpenCvStereoYaml) {
  const std::string dir = testkit::scratch_dir("calib_opencv");
  const auto c = read_stereo_calibration(write_text_file(dir, "calib.yaml", opencv_yaml()));
  EXPECT_FALSE(c.rectified);
  EXPECT_DOUBLE_EQ(c.left.K(0, 0), 500);
  EXPECT_DOUBLE_EQ(c.left.K(1, 2), 240.25);
  EXPECT_DOUBLE_EQ(c.right.K(0, 2), 318);
  EXPECT_EQ(c.left.D.cols, 5);
  EXPECT_EQ(c.left.D.rows, 1);
  EXPECT_DOUBLE_EQ(c.right.D.at<double>(0), -0.12);
  EXPECT_EQ(c.left.image_size, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(c.T[0], -0.12);
  EXPECT_NEAR(c.R(0, 2), 0.01, 1e-4);
  EXPECT_NE(c.source.find("calib.yaml"), std::string::npos);
}

TEST(CalibrationIo, AcceptsM1M2AndRowVectorsAndNoImageSize) {
  const std::string dir = testkit::scratch_dir("calib_alias");
  const std::string text = replace(
      replace(opencv_yaml(
                  {{"image_width", ""}, {"image_height", ""}, {"T", mat(1, 3, "-0.2, 0., 0.")}}),
              "K1:", "M1:"),
      "K2:", "M2:");
  const auto c = read_stereo_calibration(write_text_file(dir, "m.yaml", text));
  EXPECT_DOUBLE_EQ(c.left.K(0, 0), 500);
  EXPECT_DOUBLE_EQ(c.right.K(0, 0), 505);
  EXPECT_TRUE(c.left.image_size.empty());
  EXPECT_DOUBLE_EQ(c.T[0], -0.2);
  // No image size: make_rectification asks for it.
  expect_error([&] { make_rectification(c); }, ErrorCode::InvalidArgument,
               {"m.yaml", "image size"});
}

TEST(CalibrationIo, WriteReadRoundTripYamlAndXml) {
  const std::string dir = testkit::scratch_dir("calib_roundtrip");
  const auto c = read_stereo_calibration(write_text_file(dir, "in.yaml", opencv_yaml()));
  for (const char* name : {"out.yaml", "out.xml"}) {
    const std::string path = dir + "/" + name;
    if (std::string(name) == "out.xml") {
      // cv::FileStorage XML as another tool would write it.
      cv::FileStorage fs(path, cv::FileStorage::WRITE);
      fs << "K1" << cv::Mat(c.left.K) << "D1" << c.left.D << "K2" << cv::Mat(c.right.K) << "D2"
         << c.right.D << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T) << "image_width" << 640
         << "image_height" << 480;
    } else {
      write_stereo_calibration(path, c);
    }
    const auto d = read_stereo_calibration(path);
    EXPECT_LT(cv::norm(cv::Mat(d.left.K), cv::Mat(c.left.K)), 1e-12) << name;
    EXPECT_LT(cv::norm(cv::Mat(d.R), cv::Mat(c.R)), 1e-12) << name;
    EXPECT_LT(cv::norm(d.T - c.T), 1e-12) << name;
    EXPECT_LT(cv::norm(d.right.D, c.right.D), 1e-12) << name;
    EXPECT_EQ(d.left.image_size, c.left.image_size) << name;
  }
}

TEST(CalibrationIo, WriteReadRoundTripWithoutDistortion) {
  const std::string dir = testkit::scratch_dir("calib_nodist");
  auto c = read_stereo_calibration(write_text_file(dir, "in.yaml", opencv_yaml()));
  c.left.D = cv::Mat();
  c.right.D = cv::Mat();
  write_stereo_calibration(dir + "/out.yaml", c);
  const auto d = read_stereo_calibration(dir + "/out.yaml");
  EXPECT_TRUE(d.left.D.empty());
  EXPECT_TRUE(d.right.D.empty());
  EXPECT_LT(cv::norm(d.T - c.T), 1e-12);
  const RectifiedStereo r = make_rectification(d);
  EXPECT_FALSE(r.identity());
  EXPECT_NEAR(r.baseline, cv::norm(c.T), 1e-9);
}

TEST(CalibrationIo, ReadsRectifiedForm) {
  const std::string dir = testkit::scratch_dir("calib_rect");
  const auto c = read_stereo_calibration(
      write_text_file(dir, "r.yaml", "%YAML:1.0\nfx: 450\ncx: 319.5\ncy: 239.5\nbaseline: 0.12\n"));
  EXPECT_TRUE(c.rectified);
  EXPECT_DOUBLE_EQ(c.left.K(1, 1), 450);  // fy defaults to fx
  EXPECT_DOUBLE_EQ(c.T[0], -0.12);
  EXPECT_TRUE(c.left.D.empty());
  EXPECT_TRUE(c.left.image_size.empty());
  const auto d = read_stereo_calibration(
      write_text_file(dir, "r2.yaml",
                      "fx: 450\nfy: 449\ncx: 319.5\ncy: 239.5\nbaseline: 0.1\nimage_width: 640\n"
                      "image_height: 480\n"));  // no %YAML header
  EXPECT_DOUBLE_EQ(d.left.K(1, 1), 449);
  EXPECT_EQ(d.right.image_size, cv::Size(640, 480));
  write_stereo_calibration(dir + "/w.yaml", d);
  const auto e = read_stereo_calibration(dir + "/w.yaml");
  EXPECT_TRUE(e.rectified);
  EXPECT_DOUBLE_EQ(e.T[0], -0.1);
  EXPECT_DOUBLE_EQ(e.left.K(1, 1), 449);
}

TEST(CalibrationIo, BadOpenCvFieldsNameFileAndField) {
  const std::string dir = testkit::scratch_dir("calib_bad");
  struct Case {
    std::string name;
    std::map<std::string, std::string> edit;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases{
      {"k1_3x2",
       {{"K1", mat(3, 2, "1, 0, 0, 1, 0, 0")}},
       {"field K1", "expected a 3x3 matrix, got 3x2"}},
      {"k2_missing", {{"K2", ""}}, {"field K2", "missing"}},
      {"d1_missing", {{"D1", ""}}, {"field D1", "missing"}},
      {"r_missing", {{"R", ""}}, {"field R", "missing"}},
      {"t_missing", {{"T", ""}}, {"field T", "missing"}},
      {"d1_nan", {{"D1", mat(1, 5, ".nan, 0, 0, 0, 0")}}, {"field D1", "non-finite"}},
      {"d1_count", {{"D1", mat(1, 3, "0, 0, 0")}}, {"field D1", "3"}},
      {"t_inf", {{"T", mat(3, 1, "-.inf, 0, 0")}}, {"field T", "non-finite"}},
      {"t_zero", {{"T", mat(3, 1, "0, 0, 0")}}, {"field T", "baseline must be > 0"}},
      {"t_mm", {{"T", mat(3, 1, "-120, 0, 0")}}, {"field T", "metres"}},
      {"t_swapped", {{"T", mat(3, 1, "0.12, 0, 0")}}, {"field T", "swapped"}},
      {"t_size", {{"T", mat(2, 1, "-0.1, 0")}}, {"field T", "3x1"}},
      {"fx_zero",
       {{"K1", mat(3, 3, "0, 0, 320, 0, 500, 240, 0, 0, 1")}},
       {"field K1", "fx must be > 0"}},
      {"fy_negative",
       {{"K2", mat(3, 3, "500, 0, 320, 0, -500, 240, 0, 0, 1")}},
       {"field K2", "fy must be > 0"}},
      {"k_last_row",
       {{"K1", mat(3, 3, "500, 0, 320, 0, 500, 240, 0, 1, 1")}},
       {"field K1", "not a camera matrix"}},
      {"r_not_rotation",
       {{"R", mat(3, 3, "1, 0, 0, 0, 2, 0, 0, 0, 1")}},
       {"field R", "not a rotation"}},
      {"k1_text", {{"K1", "hello"}}, {"field K1", "expected a matrix"}},
      {"width_only", {{"image_height", ""}}, {"field image_height", "missing"}},
      {"width_zero", {{"image_width", "0"}}, {"field image_width", "1..65535"}},
      {"width_fraction", {{"image_width", "640.5"}}, {"field image_width", "integer"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write_text_file(dir, c.name + ".yaml", opencv_yaml(c.edit));
    std::vector<std::string> parts = c.parts;
    parts.push_back(c.name + ".yaml");
    expect_error([&] { read_stereo_calibration(path); }, ErrorCode::InvalidArgument, parts);
  }
}

TEST(CalibrationIo, BadFilesAreIoErrorsWithLineNumbers) {
  const std::string dir = testkit::scratch_dir("calib_badfile");
  expect_error([&] { read_stereo_calibration(dir + "/none.yaml"); }, ErrorCode::Io,
               {"none.yaml", "no such file"});
  expect_error([&] { read_stereo_calibration(write_text_file(dir, "empty.yaml", "")); },
               ErrorCode::Io, {"empty.yaml", "empty"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "broken.yaml", "%YAML:1.0\nfx: 1\nK1: [1, 2\ncx: 3\n"));
      },
      ErrorCode::Io, {"broken.yaml", "line 4"});
  // Without the header line the reported line still counts the file's own lines.
  expect_error(
      [&] {
        read_stereo_calibration(write_text_file(dir, "broken2.yaml", "fx: 1\nK1: [1, 2\ncx: 3\n"));
      },
      ErrorCode::Io, {"broken2.yaml", "line 3"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "other.yaml", "%YAML:1.0\nfoo: 1\nbar: [1, 2]\n"));
      },
      ErrorCode::InvalidArgument, {"other.yaml", "K1 D1 K2 D2 R T", "baseline"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "rect0.yaml", "fx: 450\ncx: 3\ncy: 3\nbaseline: 0\n"));
      },
      ErrorCode::InvalidArgument, {"rect0.yaml", "field baseline", "> 0"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "rectfx.yaml", "fx: -4\ncx: 3\ncy: 3\nbaseline: 0.1\n"));
      },
      ErrorCode::InvalidArgument, {"rectfx.yaml", "field fx", "> 0"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "rectnan.yaml", "fx: 450\ncx: .nan\ncy: 3\nbaseline: 0.1\n"));
      },
      ErrorCode::InvalidArgument, {"rectnan.yaml", "field cx", "finite"});
  expect_error(
      [&] {
        read_stereo_calibration(
            write_text_file(dir, "rectcy.yaml", "fx: 450\ncx: 3\nbaseline: 0.1\n"));
      },
      ErrorCode::InvalidArgument, {"rectcy.yaml", "field cy", "missing"});
  expect_error(
      [&] {
        read_stereo_calibration(write_text_file(dir, "two.yaml", opencv_yaml()), dir + "/two.yaml");
      },
      ErrorCode::InvalidArgument, {"two.yaml", "EuRoC"});
}

TEST(CalibrationEuroc, ReadsTheRealSensorYamlPair) {
  UAV_DATA_OR_SKIP(d, kEurocMav);
  const auto c = read_stereo_calibration(d + "/cam0/sensor.yaml", d + "/cam1/sensor.yaml");
  EXPECT_FALSE(c.rectified);
  EXPECT_DOUBLE_EQ(c.left.K(0, 0), 458.654);
  EXPECT_DOUBLE_EQ(c.left.K(1, 1), 457.296);
  EXPECT_DOUBLE_EQ(c.left.K(0, 2), 367.215);
  EXPECT_DOUBLE_EQ(c.left.K(1, 2), 248.375);
  EXPECT_DOUBLE_EQ(c.right.K(0, 0), 457.587);
  ASSERT_EQ(c.left.D.cols, 4);
  EXPECT_DOUBLE_EQ(c.left.D.at<double>(0), -0.28340811);
  EXPECT_DOUBLE_EQ(c.left.D.at<double>(3), 1.76187114e-05);
  EXPECT_EQ(c.left.image_size, cv::Size(752, 480));
  // The VI-sensor baseline is about 11 cm, the right camera along the left camera's +x.
  EXPECT_NEAR(cv::norm(c.T), 0.110, 0.002);
  EXPECT_LT(c.T[0], -0.109);
  EXPECT_LT(std::fabs(c.T[1]) + std::fabs(c.T[2]), 0.005);
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(c.R), rvec);
  EXPECT_LT(cv::norm(rvec), 0.03);  // nearly parallel cameras (0.8 degrees)
  const CameraIntrinsics mono = read_camera_intrinsics(d + "/cam1/sensor.yaml");
  EXPECT_DOUBLE_EQ(mono.K(0, 2), 379.999);
  EXPECT_EQ(mono.image_size, cv::Size(752, 480));
}

TEST(CalibrationEuroc, AcceptsHeaderlessAslAndRejectsBadModels) {
  UAV_DATA_OR_SKIP(d, kEurocMav);
  const std::string dir = testkit::scratch_dir("calib_euroc_bad");
  const std::string cam0 = read_text(d + "/cam0/sensor.yaml");
  const std::string cam1 = read_text(d + "/cam1/sensor.yaml");
  const std::string right = write_text_file(dir, "cam1.yaml", cam1);
  // Kalibr-style: no "%YAML:1.0" line, distortion_model radtan.
  const std::string kalibr = write_text_file(
      dir, "kalibr.yaml", replace(replace(cam0, "%YAML:1.0\n", ""), "radial-tangential", "radtan"));
  const auto c = read_stereo_calibration(kalibr, right);
  EXPECT_NEAR(cv::norm(c.T), 0.110, 0.002);
  struct Case {
    std::string name, from, to;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases{
      {"omni", "camera_model: pinhole", "camera_model: omni", {"field camera_model", "'omni'"}},
      {"dsphere",
       "distortion_model: radial-tangential",
       "distortion_model: double-sphere",
       {"field distortion_model", "'double-sphere'"}},
      {"intr3",
       "[458.654, 457.296, 367.215, 248.375]",
       "[458.654, 457.296, 367.215]",
       {"field intrinsics", "4"}},
      {"fu0", "[458.654, 457.296,", "[0, 457.296,", {"field intrinsics", "> 0"}},
      {"dist3",
       "[-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]",
       "[-0.28340811, 0.07395907, 0.00019359]",
       {"field distortion_coefficients", "4"}},
      {"res", "resolution: [752, 480]", "resolution: [752]", {"field resolution", "2"}},
      {"tbs_rows", "rows: 4", "rows: 3", {"field T_BS", "does not match"}},
      {"tbs_rigid",
       "0.0148655429818, -0.999880929698",
       "0.5, -0.999880929698",
       {"field T_BS", "not a rigid"}},
      {"tbs_nan",
       "0.0148655429818, -0.999880929698",
       ".nan, -0.999880929698",
       {"field T_BS", "finite number"}},
      {"tbs_missing", "T_BS:", "T_XX:", {"field T_BS", "missing"}},
      {"imu", "sensor_type: camera", "sensor_type: imu", {"field sensor_type", "'imu'"}},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const std::string path = write_text_file(dir, k.name + ".yaml", replace(cam0, k.from, k.to));
    std::vector<std::string> parts = k.parts;
    parts.push_back(k.name + ".yaml");
    expect_error([&] { read_stereo_calibration(path, right); }, ErrorCode::InvalidArgument, parts);
  }
  // Left and right swapped: the "right" camera is on the left.
  expect_error([&] { read_stereo_calibration(right, kalibr); }, ErrorCode::InvalidArgument,
               {"field T_BS", "swapped"});
  expect_error([&] { read_stereo_calibration(kalibr); }, ErrorCode::InvalidArgument,
               {"kalibr.yaml", "right camera"});
}

TEST(CalibrationIo, ReadsMonoIntrinsicsForms) {
  const std::string dir = testkit::scratch_dir("calib_mono");
  const auto a = read_camera_intrinsics(
      write_text_file(dir, "a.yaml",
                      "%YAML:1.0\nK1: " + mat(3, 3, "400, 0, 300, 0, 410, 200, 0, 0, 1") +
                          "\nD1: " + mat(1, 4, "0.1, 0.01, 0, 0") + "\n"));
  EXPECT_DOUBLE_EQ(a.K(1, 1), 410);
  EXPECT_EQ(a.D.cols, 4);
  EXPECT_TRUE(a.image_size.empty());
  const auto b = read_camera_intrinsics(write_text_file(
      dir, "b.yaml", "fx: 300\nfy: 301\ncx: 160\ncy: 120\nimage_width: 320\nimage_height: 240\n"));
  EXPECT_DOUBLE_EQ(b.K(1, 1), 301);
  EXPECT_TRUE(b.D.empty());
  EXPECT_EQ(b.image_size, cv::Size(320, 240));
  CameraIntrinsics w = b;
  w.D = (cv::Mat_<double>(1, 5) << 0.1, -0.2, 0.001, 0.002, 0.03);
  write_camera_intrinsics(dir + "/w.yaml", w);
  const auto r = read_camera_intrinsics(dir + "/w.yaml");
  EXPECT_LT(cv::norm(r.D, w.D), 1e-15);
  EXPECT_LT(cv::norm(cv::Mat(r.K), cv::Mat(w.K)), 1e-15);
  EXPECT_EQ(r.image_size, w.image_size);
  expect_error(
      [&] { read_camera_intrinsics(write_text_file(dir, "c.yaml", "fx: 300\nfy: 301\ncx: 1\n")); },
      ErrorCode::InvalidArgument, {"c.yaml", "field cy", "missing"});
  expect_error([&] { read_camera_intrinsics(write_text_file(dir, "d.yaml", "focal: 300\n")); },
               ErrorCode::InvalidArgument, {"d.yaml", "fx fy cx cy"});
  expect_error(
      [&] {
        read_camera_intrinsics(write_text_file(
            dir, "e.yaml",
            "K: " + mat(3, 3, "400, 0, 300, 0, 410, 200, 0, 0, 1") + "\nD: [1, 2]\n"));
      },
      ErrorCode::InvalidArgument, {"e.yaml", "field D", "2"});
}

}  // namespace
}  // namespace uav
