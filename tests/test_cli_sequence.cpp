// uavision sequence through the CLI: a rendered flight (outputs, contracts, plan), poses by
// index, bad input without outputs, and the EuRoC clip's map staying put.
#include <gtest/gtest.h>
#include <unistd.h>

#include <octomap/OcTree.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/json_files.hpp"
#include "support/mavlink_file.hpp"
#include "support/test_support.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testkit::run_cli;

using testkit::read_json;
using testkit::read_lines;

class CliSequence : public ::testing::Test {
 protected:
  // One scene per process: ctest -j runs the tests of this suite as concurrent processes, and
  // a shared directory would be wiped by one while another renders into it.
  static void SetUpTestSuite() {
    scene_ = testkit::scratch_dir("cli_sequence_scene_" + std::to_string(::getpid()));
    auto r = run_cli("synth --sequence 12 --size 320x240 --focal 225 --out " + scene_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(scene_); }
  // The rendered flight: camera trajectory in the start camera's frame (y down, z forward).
  static std::string base(const std::string& poses) {
    return "sequence --calib " + scene_ + "/calib.yaml --left-dir " + scene_ +
           "/left --right-dir " + scene_ + "/right --poses " + poses + " --backend fallback";
  }
  static std::string args(const std::string& poses) {
    return base(poses) + " --poses-frame camera --up 0,-1,0";
  }
  static std::string scene_;
};
std::string CliSequence::scene_;

// A calibration without an image size ("fx cx cy baseline" only) takes the frames' size; the
// flight then gives the same frames as with the full file.
TEST_F(CliSequence, CalibrationWithoutImageSizeTakesTheFramesSize) {
  const std::string out = testkit::scratch_dir("cli_sequence_sizeless");
  std::ifstream in(scene_ + "/calib.yaml");
  std::ofstream calib(out + "/calib.yaml");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("image_", 0) != 0) calib << line << "\n";
  calib.close();
  std::string cmd = args(scene_ + "/poses.txt") + " --max-frames 2 --out " + out + "/o";
  cmd.replace(cmd.find(scene_ + "/calib.yaml"), (scene_ + "/calib.yaml").size(),
              out + "/calib.yaml");
  auto r = run_cli(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = read_lines(out + "/o/frames.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["image_size"][0], 320);
  EXPECT_EQ(lines[0]["image_size"][1], 240);
}

TEST_F(CliSequence, RenderedFlightWritesEveryOutputAndPlansAhead) {
  const std::string out = testkit::scratch_dir("cli_sequence_out");
  // 6 m ahead, on the course's weaving path (x = 0.6 (1 - cos(2 pi z / 12))), at flight height.
  auto r = run_cli(args(scene_ + "/poses.txt") + " --goal 1.2,0,6 --out " + out +
                   " --mavlink-file " + out + "/fan.mavlink");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"frames.jsonl", "summary.json", "map.png", "map.ply", "map.bt", "path.json", "fan.mavlink"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(out + "/.frames.jsonl.tmp"));
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/path.json", "path.schema.json", report)) << report;

  const auto lines = read_lines(out + "/frames.jsonl");
  ASSERT_EQ(lines.size(), 12u);
  const std::string first = out + "/first_frame.json";
  std::ofstream(first) << lines.front().dump(2) << "\n";
  report.clear();
  EXPECT_TRUE(testkit::contract_valid(first, "stereo-result.schema.json", report)) << report;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& j = lines[i];
    EXPECT_EQ(j["frame"].get<int>(), int(i));
    EXPECT_TRUE(j["timestamp"].is_number());
    EXPECT_EQ(j["pose"]["position_m"].size(), 3u);
    ASSERT_TRUE(j["plan"].contains("found"));
    if (j["plan"]["found"].get<bool>()) {
      EXPECT_EQ(j["plan"]["next_waypoint"].size(), 3u);
      EXPECT_TRUE(j["plan"]["status"].is_string());
    }
  }
  // The camera moves forward (+z) along the course.
  EXPECT_GT(lines.back()["pose"]["position_m"][2].get<double>(), 0.5);

  const json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["frames"].get<int>(), 12);
  EXPECT_EQ(s["processed"].get<int>(), 12);
  EXPECT_EQ(s["skipped_outside_trajectory"].get<int>(), 0);
  EXPECT_GT(s["fps"].get<double>(), 0);
  for (const char* stage : {"disparity", "map", "plan", "total"})
    EXPECT_TRUE(s["latency_ms"].contains(stage)) << stage;
  EXPECT_GT(s["map"]["known_cells"].get<int>(), 0);

  const json path = read_json(out + "/path.json");
  ASSERT_TRUE(path["found"].get<bool>()) << path.dump();
  EXPECT_GE(path["waypoints"].size(), 2u);

  // One fan per frame, stamped with the frame's time in the trajectory (its capture time),
  // and the ground was searched around the up the poses give.
  const auto fans = testkit::read_fan_messages(out + "/fan.mavlink");
  ASSERT_EQ(fans.size(), lines.size());
  for (std::size_t i = 0; i < fans.size(); ++i) {
    EXPECT_EQ(fans[i].time_usec,
              std::uint64_t(std::llround(lines[i]["timestamp"].get<double>() * 1e6)))
        << i;
    EXPECT_EQ(lines[i]["ground_source"], "pose") << i;
  }
}

TEST_F(CliSequence, NoGoalSaysSoInPathJson) {
  const std::string out = testkit::scratch_dir("cli_sequence_nogoal");
  auto r = run_cli(args(scene_ + "/poses.txt") + " --max-frames 3 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json path = read_json(out + "/path.json");
  EXPECT_FALSE(path["found"].get<bool>());
  EXPECT_EQ(path["reason"].get<std::string>(), "no --goal given");
  EXPECT_EQ(read_lines(out + "/frames.jsonl").size(), 3u);
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/path.json", "path.schema.json", report)) << report;
}

// By index, frames beyond the last pose are outside the trajectory: skipped and counted.
TEST_F(CliSequence, FewerPosesThanFramesByIndexAreSkippedAndCounted) {
  const std::string dir = testkit::scratch_dir("cli_sequence_short");
  std::ifstream in(scene_ + "/poses.txt");
  std::ofstream five(dir + "/poses5.txt");
  int rows = 0;
  for (std::string line; std::getline(in, line) && rows < 5;) {
    five << line << "\n";
    if (!line.empty() && line[0] != '#') ++rows;
  }
  five.close();
  const std::string out = dir + "/out";
  auto r = run_cli(args(dir + "/poses5.txt") + " --poses-by-index --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["frames"].get<int>(), 12);
  EXPECT_EQ(s["processed"].get<int>(), 5);
  EXPECT_EQ(s["skipped_outside_trajectory"].get<int>(), 7);
  EXPECT_EQ(read_lines(out + "/frames.jsonl").size(), 5u);
}

TEST_F(CliSequence, BadInputIsAClearErrorWithoutOutputs) {
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  const std::string poses = scene_ + "/poses.txt";
  const std::vector<Case> cases = {
      {args("/nonexistent/poses.txt"), 1, "/nonexistent/poses.txt"},
      {args(poses) + " --goal 1,2", 2, "--goal"},
      {args(poses) + " --goal a,b,c", 2, "--goal"},
      {base(poses) + " --up 0,0,0", 2, "--up"},
      {base(poses) + " --poses-frame body", 1, "T_BS"},  // found in the calibration file
      {args(poses) + " --poses-format xyz", 2, "--poses-format"},
  };
  for (const auto& k : cases) {
    const std::string out = testkit::scratch_dir("cli_sequence_bad") + "/out";
    auto r = run_cli(k.args + " --out " + out);
    EXPECT_EQ(r.exit_code, k.code) << k.args << "\n" << r.output;
    EXPECT_NE(r.output.find(k.needle), std::string::npos) << k.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << k.args;
  }
}

// EuRoC V1_01 clip with the default matcher (SGM): the vehicle stands still, so the map must
// converge: occupied cells and OctoMap voxels after 30 frames within 5 % of those after 10
// (the sensor model drops points whose depth sigma exceeds half a cell, spreads the others
// over the cells they may lie in, and clamped log-odds let noise fade), and no frame after the
// 10th strays more than 10 % from it. The last frame's voxel count is the one map.bt holds.
TEST(CliSequenceEuroc, StandingVehicleMapStaysPut) {
  UAV_DATA_OR_SKIP(gt, "euroc_v1_01_easy/groundtruth/body_euroc.csv");
  UAV_DATA_OR_SKIP(mav, "euroc_v1_01_easy/clip/mav0");
  const std::string out = testkit::scratch_dir("cli_sequence_euroc");
  auto r = run_cli("sequence --calib " + mav + "/cam0/sensor.yaml --calib-right " + mav +
                   "/cam1/sensor.yaml --left-dir " + mav + "/cam0/data --right-dir " + mav +
                   "/cam1/data --poses " + gt + " --backend fallback --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["poses_frame"].get<std::string>(), "body");
  EXPECT_EQ(s["processed"].get<int>(), 30);
  EXPECT_EQ(s["map"]["ground_frames"].get<int>(), 30);
  const auto lines = read_lines(out + "/frames.jsonl");
  ASSERT_EQ(lines.size(), 30u);
  for (const char* what : {"occupied_cells", "occupied_voxels"}) {
    SCOPED_TRACE(what);
    const int first = lines[9]["map"][what].get<int>();
    const int last = lines.back()["map"][what].get<int>();
    ASSERT_GT(first, 20);
    EXPECT_LE(std::abs(last - first), 0.05 * first)
        << "after 10 frames " << first << ", after 30 " << last;
    for (std::size_t i = 9; i < lines.size(); ++i) {
      const int n = lines[i]["map"][what].get<int>();
      EXPECT_LE(std::abs(n - first), 0.10 * first) << "frame " << i << ": " << n;
    }
  }
  octomap::OcTree tree(0.3);
  ASSERT_TRUE(tree.readBinary(out + "/map.bt"));
  std::size_t voxels = 0;  // pruned leaves stand for 8^k voxels
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it))
      voxels += std::size_t(1) << (3 * (tree.getTreeDepth() - it.getDepth()));
  EXPECT_EQ(voxels, lines.back()["map"]["occupied_voxels"].get<std::size_t>());
}

}  // namespace
}  // namespace uav
