// Bad input, table-driven: every row is one case through the CLI (exit code 2 for usage
// errors, 1 for runtime errors, 0 where the input is converted or warned about) or the C++ API
// (the uav::Error code), each with a message that names the culprit. Failing CLI runs leave no
// result.json and no temporary file behind.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/image_io.hpp"
#include "uav/mono_detector.hpp"
#include "uav/poses.hpp"
#include "uav/stereo_detector.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using testkit::run_cli;
using testkit::write_text_file;

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// A rectified calibration in OpenCV's K1 D1 K2 D2 R T form for the 160x120 scenes, with one
// field's text replaced (`field` empty: as is; `value` empty: the field dropped).
std::string opencv_calib(const std::string& field = "", const std::string& value = "") {
  const std::vector<std::pair<std::string, std::string>> fields = {
      {"image_width", "160"},
      {"image_height", "120"},
      {"K1", "[ 112., 0., 79.5, 0., 112., 59.5, 0., 0., 1. ]"},
      {"D1", "[]"},
      {"K2", "[ 112., 0., 79.5, 0., 112., 59.5, 0., 0., 1. ]"},
      {"D2", "[]"},
      {"R", "[ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]"},
      {"T", "[ -0.12, 0., 0. ]"}};
  std::string s = "%YAML:1.0\n";
  for (const auto& [k, v] : fields) {
    if (k == field && value.empty()) continue;
    s += k + ": " + (k == field ? value : v) + "\n";
  }
  return s;
}

// An EuRoC/ASL sensor.yaml with `model` as its camera_model.
std::string euroc_sensor(const std::string& model) {
  return "sensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, "
         "1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\nresolution: [160, 120]\n"
         "camera_model: " +
         model +
         "\nintrinsics: [112.0, 112.0, 79.5, 59.5]\ndistortion_model: radial-tangential\n"
         "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n";
}

// Rendered 160x120 stereo and mono scenes plus every bad file the cases need, made once.
class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        testkit::scratch_dir("bad_input_" + std::to_string(getpid()));  // ctest -j: one per process
    ASSERT_EQ(run_cli("synth --seed 5 --size 160x120 --focal 112 --out " + dir_ + "/st").exit_code,
              0);
    ASSERT_EQ(
        run_cli("synth --mono --seed 3 --size 160x120 --focal 112 --out " + dir_ + "/mo").exit_code,
        0);
    const std::string d = dir_;
    const cv::Mat left = read_image_gray(d + "/st/left.png");
    const std::string png = read_bytes(d + "/st/left.png");
    write_text_file(d, "truncated.png", png.substr(0, png.size() / 2));
    write_text_file(d, "corrupt.png", "\x89PNG\r\n\x1a\n this is not really a PNG image");
    write_text_file(d, "empty.png", "");
    fs::create_directories(d + "/a_directory.png");
    cv::Mat colour, wide16, small;
    cv::merge(std::vector<cv::Mat>{left, left, left}, colour);
    left.convertTo(wide16, CV_16U, 256.0);
    cv::resize(left, small, {80, 60});
    write_image(d + "/colour.png", colour);
    write_image(d + "/left16.png", wide16);
    write_image(d + "/small.png", small);
    write_image(d + "/one_pixel.png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(9)));
    for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
             {"calib_ok.yaml", opencv_calib()},
             {"calib_empty.yaml", ""},
             {"calib_garbage.yaml", "K1: [1, 2\n  ]]: {\n"},
             {"calib_no_T.yaml", opencv_calib("T")},
             {"calib_K1_2x2.yaml", opencv_calib("K1", "[ 112., 0., 0., 112. ]")},
             {"calib_K1_nan.yaml",
              opencv_calib("K1", "[ .nan, 0., 79.5, 0., 112., 59.5, 0., 0., 1. ]")},
             {"calib_K1_zero_focal.yaml",
              opencv_calib("K1", "[ 0., 0., 79.5, 0., 112., 59.5, 0., 0., 1. ]")},
             {"calib_D1_3.yaml", opencv_calib("D1", "[ 0.1, 0.2, 0.3 ]")},
             {"calib_R_scaled.yaml", opencv_calib("R", "[ 2., 0., 0., 0., 2., 0., 0., 0., 2. ]")},
             {"calib_T_zero.yaml", opencv_calib("T", "[ 0., 0., 0. ]")},
             {"calib_T_mm.yaml", opencv_calib("T", "[ -120., 0., 0. ]")},
             {"rect_baseline_zero.yaml", "fx: 112\ncx: 79.5\ncy: 59.5\nbaseline: 0\n"},
             {"rect_fx_zero.yaml", "fx: 0\ncx: 79.5\ncy: 59.5\nbaseline: 0.12\n"},
             {"rect_320.yaml",
              "fx: 112\ncx: 79.5\ncy: 59.5\nbaseline: 0.12\nimage_width: 320\n"
              "image_height: 240\n"},
             {"euroc_omni.yaml", euroc_sensor("omni")},
             {"euroc_pinhole.yaml", euroc_sensor("pinhole")},
             {"intr_zero_focal.yaml", "fx: 0\nfy: 112\ncx: 79.5\ncy: 59.5\n"},
             {"poses_6_columns.txt", "1.0 0 0 0 0 0\n1.5 0.1 0 0 0 0\n"},
             {"poses_nan.txt", "1.0 0 0 0 0 0 0 1\n1.5 nan 0 0 0 0 0 1\n"},
             {"poses_inf.txt", "1.0 0 0 0 0 0 0 1\n1.5 0.1 0 inf 0 0 0 1\n"},
             {"poses_not_unit.txt", "1.0 0 0 0 0 0 0 2\n1.5 0.16 0 0.15 0 0 0 2\n"},
             {"poses_zero_quat.txt", "1.0 0 0 0 0 0 0 1\n1.5 0.1 0 0 0 0 0 0\n"},
             {"poses_one.txt", "1.0 0 0 0 0 0 0 1\n"},
             {"poses_time_back.txt", "1.5 0 0 0 0 0 0 1\n1.0 0.1 0 0 0 0 0 1\n"},
             {"poses_word.txt", "1.0 0 0 0 0 0 0 1\n1.5 zero 0 0 0 0 0 1\n"},
             {"poses_same.txt", "1.0 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n"},
             {"a_file", "not a directory\n"}})
      write_text_file(d, name, text);
  }
  static std::string dir_;
};
std::string BadInput::dir_;

// One CLI case: arguments after the subcommand (--out is added), the expected exit code, text
// the output must contain, and a shell prefix (limits, environment).
struct CliCase {
  std::string name, args;
  int code;
  std::string needle;
  std::string prefix = "";
};

TEST_F(BadInput, CliCases) {
  const std::string d = dir_;
  const std::string calib = " --calib " + d + "/st/calib.yaml";
  const std::string left = " --left " + d + "/st/left.png",
                    right = " --right " + d + "/st/right.png";
  const std::string pair = left + right;
  const std::string st = "stereo --backend fallback";
  const std::string st_ok = st + calib + pair;
  const std::string mono = "mono --backend fallback --calib " + d + "/mo/intrinsics.yaml";
  const std::string frames = " --frames " + d + "/mo/prev.png " + d + "/mo/cur.png";
  const std::string mono_ok = mono + frames + " --poses ";
  const auto with_left = [&](const std::string& f) { return st + calib + " --left " + f + right; };
  const auto with_calib = [&](const std::string& f) {
    return st + " --calib " + d + "/" + f + pair;
  };
  const std::vector<CliCase> cases = {
      // Images.
      {"missing image", with_left(d + "/nope.png"), 1, d + "/nope.png: no such file"},
      {"image is a directory", with_left(d + "/a_directory.png"), 1, "is a directory"},
      {"corrupt image", with_left(d + "/corrupt.png"), 1, "corrupt.png: not a readable image"},
      {"truncated image", with_left(d + "/truncated.png"), 1, "truncated.png"},
      {"empty image file", with_left(d + "/empty.png"), 1, "empty.png"},
      {"left and right sizes differ", with_left(d + "/small.png"), 1, "small.png is 80x60"},
      {"image size differs from the calibration", st + " --calib " + d + "/rect_320.yaml" + pair, 1,
       "image size 320x240 but"},
      {"1x1 images", st + calib + " --left " + d + "/one_pixel.png --right " + d + "/one_pixel.png",
       1, "one_pixel.png is 1x1"},
      {"colour image is converted", with_left(d + "/colour.png"), 0, "obstacle(s)"},
      {"16-bit image is converted", with_left(d + "/left16.png"), 0, "obstacle(s)"},
      // Calibration.
      {"missing calibration", with_calib("nope.yaml"), 1, "nope.yaml: no such file"},
      {"empty calibration", with_calib("calib_empty.yaml"), 1, "calib_empty.yaml: empty file"},
      {"calibration not YAML", with_calib("calib_garbage.yaml"), 1, "calib_garbage.yaml"},
      {"calibration without T", with_calib("calib_no_T.yaml"), 1, "field T: missing"},
      {"K1 of 4 numbers", with_calib("calib_K1_2x2.yaml"), 1, "field K1: expected 9 numbers"},
      {"K1 with NaN", with_calib("calib_K1_nan.yaml"), 1, "field K1"},
      {"K1 zero focal length", with_calib("calib_K1_zero_focal.yaml"), 1, "focal length fx"},
      {"D1 of 3 coefficients", with_calib("calib_D1_3.yaml"), 1, "field D1"},
      {"R not a rotation", with_calib("calib_R_scaled.yaml"), 1, "field R: not a rotation"},
      {"zero baseline T", with_calib("calib_T_zero.yaml"), 1, "field T"},
      {"baseline in millimetres", with_calib("calib_T_mm.yaml"), 1, "metres"},
      {"rectified zero baseline", with_calib("rect_baseline_zero.yaml"), 1, "field baseline"},
      {"rectified zero focal", with_calib("rect_fx_zero.yaml"), 1, "field fx"},
      {"EuRoC omni camera model",
       with_calib("euroc_omni.yaml") + " --calib-right " + d + "/euroc_pinhole.yaml", 1,
       "camera_model: 'omni' is not supported"},
      {"EuRoC without the right camera", with_calib("euroc_pinhole.yaml"), 1, "right camera"},
      // Parameters.
      {"num_disparities 300", st_ok + " --num-disparities 300", 2, "num_disparities"},
      {"num_disparities wider than the image", st_ok + " --num-disparities 200", 1,
       "num_disparities"},
      {"even block size", st_ok + " --block-size 8", 2, "block"},
      {"negative band", st_ok + " --bands -1", 2, "bands"},
      {"bands not ascending", st_ok + " --bands 4.5,2", 2, "ascending"},
      {"negative UAV diameter", st_ok + " --uav-diameter -1", 2, "uav-diameter"},
      {"negative margin", st_ok + " --margin -0.5", 2, "margin"},
      {"unknown matcher", st_ok + " --matcher magic", 2, "--matcher"},
      {"two inputs at once", st_ok + " --depth-in " + d + "/st/gt_depth.pfm", 2,
       "exactly one input"},
      // Outputs.
      {"output under a file", st_ok, 1, "a_file"},
      {"output directory not creatable", st_ok, 1, "/proc/uavision-out"},
      {"disk full (file size limit)", st_ok, 1, "write failed", "trap '' XFSZ; ulimit -f 8;"},
      // Mono: poses and frames.
      {"poses missing", mono_ok + d + "/nope.txt", 1, "nope.txt: no such file"},
      {"poses with 6 columns", mono_ok + d + "/poses_6_columns.txt", 1, "poses_6_columns.txt:1"},
      {"poses with NaN", mono_ok + d + "/poses_nan.txt", 1, "poses_nan.txt:2"},
      {"poses with inf", mono_ok + d + "/poses_inf.txt", 1, "poses_inf.txt:2"},
      {"poses with a word", mono_ok + d + "/poses_word.txt", 1, "poses_word.txt:2"},
      {"zero quaternion", mono_ok + d + "/poses_zero_quat.txt", 1, "poses_zero_quat.txt:2"},
      {"time going back", mono_ok + d + "/poses_time_back.txt", 1, "poses_time_back.txt:2"},
      {"fewer poses than frames", mono_ok + d + "/poses_one.txt", 1, "1 pose(s) for 2 frames"},
      {"non-unit quaternion: warned, normalised", mono_ok + d + "/poses_not_unit.txt", 0,
       "warning: " + d + "/poses_not_unit.txt:1"},
      {"no baseline between the frames", mono_ok + d + "/poses_same.txt", 1, "no baseline"},
      {"mono frames differ in size",
       mono + " --frames " + d + "/mo/prev.png " + d + "/small.png --poses " + d + "/mo/poses.txt",
       1, "size"},
      {"mono zero focal",
       "mono --backend fallback --calib " + d + "/intr_zero_focal.yaml" + frames + " --poses " + d +
           "/mo/poses.txt",
       1, "field fx"},
  };
  int n = 0;
  for (const CliCase& k : cases) {
    SCOPED_TRACE(k.name);
    std::string out = testkit::scratch_dir("bad_input_out_" + std::to_string(n++));
    if (k.name == "output under a file") out = d + "/a_file/out";
    if (k.name == "output directory not creatable") out = "/proc/uavision-out";
    const auto r = run_cli(k.args + " --out " + out, k.prefix);
    EXPECT_EQ(r.exit_code, k.code) << k.args << "\n" << r.output;
    EXPECT_NE(r.output.find(k.needle), std::string::npos) << k.args << "\n" << r.output;
    std::error_code ec;
    EXPECT_EQ(fs::exists(out + "/result.json"), k.code == 0) << k.args;
    if (fs::is_directory(out, ec)) {
      for (const auto& e : fs::directory_iterator(out)) {
        EXPECT_NE(e.path().extension(), ".tmp") << "temporary file left behind: " << e.path();
      }
    }
  }
  std::cout << cases.size() << " CLI bad-input cases\n";
}

// One API case: a call, the Error code it must throw (none: it must succeed) and text the
// message must contain.
struct ApiCase {
  std::string name;
  std::function<void()> call;
  std::optional<ErrorCode> code;
  std::string needle;
};

// Writes `bytes` with write_file in a child process limited to 64-byte files (as a full disk
// would refuse them); the child exits 0 when write_file threw Error{Io} naming the file and
// left neither it nor a temporary beside it.
int write_with_full_disk(const std::string& path, const std::string& bytes) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64, 64};
    setrlimit(RLIMIT_FSIZE, &lim);
    int rc = 3;
    try {
      write_file(path, bytes);
    } catch (const Error& e) {
      const bool named = std::string(e.what()).find(path) != std::string::npos;
      rc = e.code() == ErrorCode::Io && named && !fs::exists(path) ? 0 : 4;
      for (const auto& f : fs::directory_iterator(fs::path(path).parent_path()))
        if (f.path().extension() == ".tmp") rc = 5;
    }
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST_F(BadInput, ApiCases) {
  const std::string d = dir_;
  Runtime& rt = testkit::fallback_runtime();
  const StereoCalibration calib = read_stereo_calibration(d + "/calib_ok.yaml");
  const cv::Mat left = read_image_gray(d + "/st/left.png");
  const cv::Mat right = read_image_gray(d + "/st/right.png");
  const auto params = [](const std::function<void(StereoParams&)>& edit) {
    StereoParams p;
    edit(p);
    return p;
  };
  const auto detector = [&](const StereoParams& p) {
    return [&, p] { StereoObstacleDetector(rt, calib, p).detect(left, right); };
  };
  const PinholeCamera pin{calib.left.K, cv::Mat()};
  const Eigen::Isometry3d at_origin = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d moved = at_origin;
  moved.translation() = Eigen::Vector3d(0.2, 0, 0.1);
  Eigen::Isometry3d nan_pose = moved;
  nan_pose.translation().x() = std::nan("");
  const auto gray = [&](const std::string& f) { return [&, f] { read_image_gray(d + "/" + f); }; };
  const auto stereo_calib = [&](const std::string& f) {
    return [&, f] { read_stereo_calibration(d + "/" + f); };
  };
  const auto tum = [&](const std::string& f) {
    return [&, f] { read_tum_trajectory(d + "/" + f); };
  };
  const std::vector<ApiCase> cases = {
      // Images.
      {"missing image", gray("nope.png"), ErrorCode::Io, "nope.png: no such file"},
      {"directory as image", gray("a_directory.png"), ErrorCode::Io, "is a directory"},
      {"corrupt image", gray("corrupt.png"), ErrorCode::Io, "corrupt.png: not a readable image"},
      {"truncated image", gray("truncated.png"), ErrorCode::Io, "truncated.png"},
      {"empty image file", gray("empty.png"), ErrorCode::Io, "empty.png"},
      {"colour image converted",
       [&] { EXPECT_EQ(read_image_gray(d + "/colour.png").type(), CV_8UC1); }, std::nullopt, ""},
      {"16-bit image scaled to 8 bits",
       [&] { EXPECT_EQ(testkit::exact_mismatch(read_image_gray(d + "/left16.png"), left), ""); },
       std::nullopt, ""},
      {"empty image to the detector",
       [&] { StereoObstacleDetector(rt, calib, {}).detect(cv::Mat(), right); },
       ErrorCode::InvalidArgument, "left image is empty"},
      {"images of different sizes",
       [&] {
         StereoObstacleDetector(rt, calib, {}).detect(left, read_image_gray(d + "/small.png"));
       },
       ErrorCode::InvalidArgument, "differ in size"},
      {"colour images to the detector",
       [&] {
         cv::Mat c;
         cv::merge(std::vector<cv::Mat>{left, left, left}, c);
         StereoObstacleDetector(rt, calib, {}).detect(c, c);
       },
       std::nullopt, ""},
      // Calibration.
      {"missing calibration", stereo_calib("nope.yaml"), ErrorCode::Io, "nope.yaml: no such file"},
      {"empty calibration", stereo_calib("calib_empty.yaml"), ErrorCode::Io, "empty file"},
      {"calibration not YAML", stereo_calib("calib_garbage.yaml"), ErrorCode::Io,
       "calib_garbage.yaml"},
      {"no T", stereo_calib("calib_no_T.yaml"), ErrorCode::InvalidArgument, "field T: missing"},
      {"K1 of 4 numbers", stereo_calib("calib_K1_2x2.yaml"), ErrorCode::InvalidArgument,
       "field K1: expected 9 numbers"},
      {"K1 with NaN", stereo_calib("calib_K1_nan.yaml"), ErrorCode::InvalidArgument, "field K1"},
      {"K1 zero focal", stereo_calib("calib_K1_zero_focal.yaml"), ErrorCode::InvalidArgument,
       "focal length fx"},
      {"zero baseline", stereo_calib("calib_T_zero.yaml"), ErrorCode::InvalidArgument, "field T"},
      {"rectified zero baseline", stereo_calib("rect_baseline_zero.yaml"),
       ErrorCode::InvalidArgument, "field baseline"},
      {"EuRoC omni model",
       [&] { read_stereo_calibration(d + "/euroc_omni.yaml", d + "/euroc_pinhole.yaml"); },
       ErrorCode::InvalidArgument, "camera_model"},
      {"intrinsics zero focal", [&] { read_camera_intrinsics(d + "/intr_zero_focal.yaml"); },
       ErrorCode::InvalidArgument, "field fx"},
      // Poses.
      {"poses with 6 columns", tum("poses_6_columns.txt"), ErrorCode::Io, "poses_6_columns.txt:1"},
      {"poses with NaN", tum("poses_nan.txt"), ErrorCode::Io, "poses_nan.txt:2"},
      {"zero quaternion", tum("poses_zero_quat.txt"), ErrorCode::Io, "poses_zero_quat.txt:2"},
      {"non-unit quaternion normalised with a warning",
       [&] {
         std::vector<std::string> warnings;
         const auto poses = read_tum_trajectory(d + "/poses_not_unit.txt", &warnings);
         EXPECT_NEAR(poses.at(1).q.norm(), 1.0, 1e-12);
         EXPECT_EQ(warnings.size(), 2u);
       },
       std::nullopt, ""},
      {"mono non-finite pose",
       [&] { MonoObstacleDetector(rt, pin).detect(left, left, at_origin, nan_pose); },
       ErrorCode::InvalidArgument, "finite"},
      {"mono no baseline",
       [&] { MonoObstacleDetector(rt, pin).detect(left, left, at_origin, at_origin); },
       ErrorCode::InvalidArgument, "no baseline"},
      {"mono zero focal",
       [&] {
         MonoObstacleDetector(rt, PinholeCamera{cv::Matx33d::zeros(), {}});
       },
       ErrorCode::InvalidArgument, "focal length"},
      // Parameters.
      {"num_disparities 300", detector(params([](auto& p) { p.matcher.num_disparities = 300; })),
       ErrorCode::InvalidArgument, "num_disparities"},
      {"num_disparities wider than the image",
       detector(params([](auto& p) { p.matcher.num_disparities = 200; })),
       ErrorCode::InvalidArgument, "num_disparities"},
      {"even block size", detector(params([](auto& p) {
         p.matcher.kind = StereoMatcher::Sad;
         p.matcher.sad.block_size = 8;
       })),
       ErrorCode::InvalidArgument, "block_size"},
      {"sgm P2 below P1", detector(params([](auto& p) { p.matcher.sgm.p2 = 5; })),
       ErrorCode::InvalidArgument, "p2"},
      {"negative band", detector(params([](auto& p) { p.bands.distances_m = {-1.0}; })),
       ErrorCode::InvalidArgument, "bands"},
      {"no band", detector(params([](auto& p) { p.bands.distances_m.clear(); })),
       ErrorCode::InvalidArgument, "bands"},
      {"NaN margin", detector(params([](auto& p) { p.vehicle.margin_m = std::nan(""); })),
       ErrorCode::InvalidArgument, "margin"},
      // Outputs.
      {"output directory under a file", [&] { ensure_output_dir(d + "/a_file/out"); },
       ErrorCode::Io, "a_file/out"},
      {"output directory not creatable", [&] { ensure_output_dir("/proc/uavision-out"); },
       ErrorCode::Io, "/proc/uavision-out"},
      {"write into a missing directory", [&] { write_file(d + "/nope/x.json", "{}"); },
       ErrorCode::Io, "nope/x.json"},
      {"empty image written", [&] { write_image(d + "/x.png", cv::Mat()); },
       ErrorCode::InvalidArgument, "x.png"},
      {"disk full: nothing left behind",
       [&] {
         const std::string out = testkit::scratch_dir("bad_input_full");
         EXPECT_EQ(write_with_full_disk(out + "/result.json", std::string(4096, 'x')), 0);
       },
       std::nullopt, ""},
  };
  for (const ApiCase& k : cases) {
    SCOPED_TRACE(k.name);
    if (k.code)
      testkit::expect_error(k.call, *k.code, {k.needle});
    else
      EXPECT_NO_THROW(k.call());
  }
  std::cout << cases.size() << " API bad-input cases\n";
}

}  // namespace
}  // namespace uav
