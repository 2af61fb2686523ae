// uavision fly: usage errors naming the flag, bad course files, and a run without an
// autopilot (HEARTBEAT at start, no frame without a pose, outputs written, stops by itself),
// and the fan's layout for a pitched vehicle and a yawed camera mount.
#include <gtest/gtest.h>
#include <poll.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fan_orientation.hpp"
#include "fly_course.hpp"
#include "support/cli_runner.hpp"
#include "support/mavlink_file.hpp"
#include "support/test_support.hpp"
#include "support/udp_loopback.hpp"
#include "uav/error.hpp"
#include "uav/mavlink_sink.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_fan.hpp"
#include "uav/synth.hpp"

namespace uav::cli {
namespace {

using testkit::run_cli;

std::string write_course(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/course.json";
  std::ofstream(path) << text;
  return path;
}

const char* kCourse = R"({"boxes": [{"min": [5, -2, -2], "max": [5.5, 2, 0]}],
  "camera": {"width": 64, "height": 48, "hfov_deg": 90, "baseline_m": 0.1}})";

TEST(CliFly, FlagsThatDoNotApplyAreUsageErrorsNamingThem) {
  const std::string dir = testkit::scratch_dir("fly_usage");
  const std::string course = write_course(dir, kCourse);
  const std::string sim = "fly --out " + dir + "/o --sim " + course;
  struct Case {
    std::string args, names;
  };
  for (const Case& c :
       {Case{sim + " --mavlink udp:127.0.0.1:9 --calib x.yaml", "--calib"},
        Case{sim + " --mavlink udp:127.0.0.1:9 --camera-mount 0,10,0", "--camera-mount"},
        Case{sim + " --mavlink udp:127.0.0.1:9 --realtime 10", "--realtime"},
        Case{sim, "--mavlink"}, Case{sim + " --mavlink udp:127.0.0.1:9 --pose none", "--pose"},
        Case{sim + " --mavlink udp:127.0.0.1:9 --camera-index 0", "one source"},
        Case{"fly --out " + dir + "/o --camera-index 0", "--calib"},
        Case{"fly --out " + dir + "/o --calib c --video v --pose mavlink",
             "--pose mavlink needs --mavlink"},
        Case{sim + " --mavlink tcp:1.2.3.4:5", "--mavlink"},
        Case{sim + " --mavlink serial:/dev/ttyS0:1234", "baud"}}) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
}

TEST(CliFly, MonoSequenceRefusesMavlink) {
  const std::string dir = testkit::scratch_dir("fly_mono_mavlink");
  const auto r = run_cli("sequence --camera mono --calib c.yaml --frames-dir " + dir +
                         " --poses p.txt --out " + dir + "/o --mavlink-file " + dir + "/f.bin");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--camera stereo"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/f.bin"));
}

TEST(CliFly, BadCourseFilesNameTheField) {
  const std::string dir = testkit::scratch_dir("fly_course");
  struct Case {
    std::string text, names;
  };
  for (const Case& c :
       {Case{"{", "not valid JSON"}, Case{R"({"camera": {}})", "boxes"},
        Case{R"({"boxes": [{"min": [1, 1, 1], "max": [0, 2, 2]}], "camera": {"width": 64,
             "height": 48, "hfov_deg": 90, "baseline_m": 0.1}})",
             "boxes[0]"},
        Case{R"({"boxes": [], "camera": {"width": 64, "height": 48, "hfov_deg": 190,
             "baseline_m": 0.1}})",
             "camera.hfov_deg"},
        Case{R"({"boxes": [], "camera": {"width": 64, "height": 48, "hfov_deg": 90}})",
             "camera.baseline_m"}}) {
    const std::string path = write_course(dir, c.text);
    try {
      read_course(path);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.names), std::string::npos) << e.what();
    }
  }
}

TEST(CliFly, LevelledFanFrameRemovesPitchAndFollowsTheMountsYaw) {
  // Body pitched 10 deg nose down and yawed 30 deg; camera looking along body x.
  const double d = M_PI / 180;
  const Eigen::Vector3d down(0, 0, 1);  // NED
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(30 * d, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-10 * d, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  ObstacleDistanceParams p;
  orient_fan(p, body * camera_to_body_rotation(0, 0, 0), body, down);
  // The optical axis, levelled, points 10 deg down (y down) and straight ahead in azimuth.
  const cv::Vec3d axis = p.camera_to_level * cv::Vec3d(0, 0, 1);
  EXPECT_NEAR(std::atan2(axis[1], axis[2]), 10 * d, 1e-9);
  EXPECT_NEAR(axis[0], 0, 1e-9);
  EXPECT_NEAR(p.azimuth_offset_deg, 0, 1e-9);
  // A camera mounted yawed 90 deg right: the level frame follows the camera's heading and the
  // fan is turned by +90 deg to the body's front.
  orient_fan(p, body * camera_to_body_rotation(0, 0, 90), body, down);
  const cv::Vec3d s = p.camera_to_level * cv::Vec3d(0, 0, 1);
  EXPECT_NEAR(std::atan2(s[0], s[2]), 0, 1e-9);
  EXPECT_NEAR(p.azimuth_offset_deg, 90, 1e-6);
  // Mounted 20 deg left and pitched 30 deg down on a level body: -20 deg.
  orient_fan(p, camera_to_body_rotation(0, -30, -20), Eigen::Matrix3d::Identity(), down);
  EXPECT_NEAR(p.azimuth_offset_deg, -20, 1e-6);
}

TEST(CliFly, BoxAheadOfACameraMountedThirtyDegreesRightShowsAtPlusThirty) {
  // A box straight ahead of the camera, rendered and matched; the camera is mounted 30 deg
  // right on a body heading 50 deg (east of north). The message's azimuths are the body's.
  synth::SynthScene scene;
  scene.wall_z = 12;  // a textured back wall beyond the fan's 10 m (no textureless sky)
  synth::Obstacle box;
  box.base = Eigen::Vector3d(0, scene.ground_y, 3.0);
  box.width = 0.5;
  box.height = 2.0;
  box.depth = 0.5;
  box.texture_seed = 5;
  scene.obstacles.push_back(box);
  const synth::SynthCamera cam = synth::SynthCamera::make(cv::Size(320, 240), 160, 0.12);
  const synth::SynthStereo st = synth::render_stereo(scene, cam);
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam),
                             StereoParams{});
  const StereoResult r = det.detect(st.left.image, st.right.image);
  const double d = M_PI / 180;
  const Eigen::Matrix3d body =
      Eigen::AngleAxisd(50 * d, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ObstacleDistanceParams p;
  orient_fan(p, body * camera_to_body_rotation(0, 0, 30), body, Eigen::Vector3d(0, 0, 1));
  const ObstacleDistance od = obstacle_distance_from_stereo(r, det.rig(), det.params(), p);
  // Read back from the wire (the parser, the payload offsets of common.xml).
  const std::string file = testkit::scratch_dir("fly_yawed_mount") + "/fan.bin";
  {
    MavlinkFileSink sink(file);
    sink.write(MavlinkLink().encode_obstacle_distance(od));
  }
  const std::vector<testkit::FanMessage> sent = testkit::read_fan_messages(file);
  ASSERT_EQ(sent.size(), 1u);
  const float offset = sent[0].angle_offset_deg, increment = sent[0].increment_deg;
  EXPECT_EQ(sent[0].frame, 12);  // MAV_FRAME_BODY_FRD
  // The elements that see the box (its face 2.75 m away; the wall is beyond the fan's range)
  // are centred on +30 deg.
  double sum = 0;
  int seen = 0;
  for (int i = 0; i < od.elements_in_view; ++i)
    if (od.distances_cm[i] <= 400) {
      EXPECT_NEAR(od.distances_cm[i], 275, 40) << "element " << i;
      sum += offset + i * increment;
      ++seen;
    }
  ASSERT_GE(seen, 3) << "the box was not seen";
  EXPECT_NEAR(sum / seen, 30, 2.0) << "offset " << offset << ", " << seen << " elements";
  // The fan spans the camera's view turned by 30 deg: its first element starts right of -hfov/2.
  const double half_fov = std::atan(cam.size.width / 2.0 / cam.fx) / d;
  EXPECT_GT(offset, -half_fov + 30 - increment);
}

TEST(CliFly, WithoutAnAutopilotSendsHeartbeatsAndStopsByItself) {
  const std::string dir = testkit::scratch_dir("fly_no_autopilot");
  const std::string course = write_course(dir, kCourse);
  testkit::UdpLoopback rx;
  ASSERT_GE(rx.fd(), 0);
  const auto r =
      run_cli("fly --sim " + course + " --mavlink udp:127.0.0.1:" + std::to_string(rx.port()) +
              " --duration 1.2 --backend fallback --out " + dir + "/o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<int> msgids;
  for (pollfd p{rx.fd(), POLLIN, 0}; ::poll(&p, 1, 0) == 1;) {
    unsigned char buf[300];
    const ssize_t n = ::recv(rx.fd(), buf, sizeof buf, 0);
    if (n >= 10) msgids.push_back(buf[7] | buf[8] << 8 | buf[9] << 16);
  }
  ASSERT_GE(msgids.size(), 2u);  // HEARTBEAT at start and one a second; TIMESYNC requests
  EXPECT_EQ(msgids.front(), 0);
  EXPECT_EQ(std::count(msgids.begin(), msgids.end(), 330), 0);  // no pose: no frame, no fan
  std::ifstream in(dir + "/o/summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["processed"], 0);
  EXPECT_GE(s["mavlink"]["sent"].get<int>(), 2);
  EXPECT_EQ(s["mavlink"]["received"], 0);
  EXPECT_TRUE(s["mavlink"]["last_pose_age_ms"].is_null());
  EXPECT_TRUE(std::filesystem::exists(dir + "/o/frames.jsonl"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/o/path.json"));
}

// Frames at 1.5 a second (under the 2 Hz floor) from directories, with a calibration that has
// no image size (taken from the first frame): the status line and summary.json warn.
TEST(CliFly, SlowFansAreWarnedOfAndASizelessCalibrationTakesTheFramesSize) {
  const std::string dir = testkit::scratch_dir("fly_slow_fans");
  auto r = run_cli("synth --seed 105 --size 160x120 --focal 112 --out " + dir + "/scene");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::FileStorage in(dir + "/scene/calib.yaml", cv::FileStorage::READ);
  const double fx = in["fx"], cx = in["cx"], cy = in["cy"], b = in["baseline"];
  ASSERT_GT(fx, 0);
  std::ofstream(dir + "/calib.yaml")
      << "%YAML:1.0\nfx: " << fx << "\ncx: " << cx << "\ncy: " << cy << "\nbaseline: " << b << "\n";
  for (const char* side : {"left", "right"}) {
    std::filesystem::create_directories(dir + "/" + side);
    for (int i = 0; i < 3; ++i)  // at 0, 0.67 and 1.33 s: 2 fans in the first status second
      std::filesystem::copy_file(dir + "/scene/" + side + ".png",
                                 dir + "/" + side + "/" + std::to_string(i) + ".png");
  }
  testkit::UdpLoopback rx;
  ASSERT_GE(rx.fd(), 0);
  r = run_cli("fly --calib " + dir + "/calib.yaml --left-dir " + dir + "/left --right-dir " + dir +
              "/right --realtime 1.5 --pose none --matcher sad --mavlink udp:127.0.0.1:" +
              std::to_string(rx.port()) + " --backend fallback --duration 6 --out " + dir + "/o");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("SLOW FANS"), std::string::npos) << r.output;
  std::ifstream summary(dir + "/o/summary.json");
  const auto s = nlohmann::json::parse(summary);
  EXPECT_EQ(s["processed"], 3);
  EXPECT_EQ(s["mavlink"]["fan_rate_floor_hz"], 2.0);
  EXPECT_GE(s["mavlink"]["slow_fan_seconds"].get<int>(), 1);
  EXPECT_LT(s["mavlink"]["slowest_fan_hz"].get<double>(), 2.0);
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_NE(s["warnings"][0].get<std::string>().find("2 Hz"), std::string::npos);
}

}  // namespace
}  // namespace uav::cli
