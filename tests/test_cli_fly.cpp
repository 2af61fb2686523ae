// uavision fly: usage errors naming the flag, bad course files, and a run without an
// autopilot (HEARTBEAT at start, no frame without a pose, outputs written, stops by itself).
#include <gtest/gtest.h>
#include <poll.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fly_course.hpp"
#include "support/cli_runner.hpp"
#include "support/udp_loopback.hpp"
#include "uav/error.hpp"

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

TEST(CliFly, LevelledFanFrameRemovesPitchButKeepsYaw) {
  // Body pitched 10 deg nose down and yawed 30 deg; camera looking along body x.
  const double d = M_PI / 180;
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(30 * d, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-10 * d, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  const Eigen::Matrix3d cam = body * camera_to_body_rotation(0, 0, 0);
  const Eigen::Matrix3d level = camera_to_level(cam, body);
  // The optical axis, levelled, points 10 deg down (y down) and straight ahead in azimuth.
  const Eigen::Vector3d axis = level * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(axis.y(), axis.z()), 10 * d, 1e-9);
  EXPECT_NEAR(axis.x(), 0, 1e-9);
  // A camera mounted yawed 90 deg right looks along the fan's +90 deg.
  const Eigen::Matrix3d side = body * camera_to_body_rotation(0, 0, 90);
  const Eigen::Vector3d s = camera_to_level(side, body) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(s.x(), s.z()), 0, 1e-9);  // level frame follows the camera's heading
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

}  // namespace
}  // namespace uav::cli
