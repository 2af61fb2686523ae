// uavision sequence beyond stereo directories: the monocular pipeline on a rendered flight,
// video files (side-by-side stereo, mono) and cameras through OpenCV videoio, and the
// --realtime feed (drops counted when processing falls behind, none at a slow rate).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/json_files.hpp"
#include "support/test_support.hpp"
#include "uav/image_io.hpp"

namespace uav {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testkit::run_cli;

using testkit::read_json;
using testkit::read_lines;

std::vector<fs::path> sorted_files(const std::string& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// Horizontal distance (x, z) from a point to an obstacle's footprint in course.json (world: y
/// down); frames count as their whole outer footprint.
double footprint_distance(const json& o, double x, double z) {
  const double bx = o["base_m"][0], bz = o["base_m"][2], yaw = o["yaw_rad"];
  const double dx = x - bx, dz = z - bz;
  if (o["kind"] == "pole") return std::max(0.0, std::hypot(dx, dz) - 0.5 * double(o["width_m"]));
  const double lx = std::cos(yaw) * dx - std::sin(yaw) * dz;
  const double lz = std::sin(yaw) * dx + std::cos(yaw) * dz;
  return std::hypot(std::max(0.0, std::fabs(lx) - 0.5 * double(o["width_m"])),
                    std::max(0.0, std::fabs(lz) - 0.5 * double(o["depth_m"])));
}

/// Points (x, y, z) of a map.ply written by GlobalMap::write_ply.
std::vector<cv::Vec3f> read_map_ply(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  int count = 0;
  for (std::string line; std::getline(f, line) && line != "end_header";)
    if (line.rfind("element vertex ", 0) == 0) count = std::stoi(line.substr(15));
  std::vector<cv::Vec3f> out;
  for (int i = 0; i < count; ++i) {
    char rec[15];
    f.read(rec, 15);
    cv::Vec3f p;
    std::memcpy(p.val, rec, 12);
    out.push_back(p);
  }
  return out;
}

/// A rendered stereo flight and its left camera alone, shared by the tests of this file.
class CliSequenceSources : public ::testing::Test {
 protected:
  // One pair of flights per process: ctest -j runs the tests of this suite as concurrent
  // processes, and shared directories would be wiped by one while another renders into them.
  static void SetUpTestSuite() {
    const std::string pid = std::to_string(::getpid());
    stereo_ = testkit::scratch_dir("cli_seq_src_stereo_" + pid);
    mono_ = testkit::scratch_dir("cli_seq_src_mono_" + pid);
    const std::string common = " --sequence 12 --size 320x240 --focal 225 --out ";
    auto r = run_cli("synth" + common + stereo_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_cli("synth --mono" + common + mono_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(stereo_);
    fs::remove_all(mono_);
  }
  /// The rendered flight's camera trajectory (start camera frame, y down).
  static std::string posed(const std::string& dir) {
    return " --poses " + dir + "/poses.txt --poses-frame camera --up 0,-1,0 --backend fallback";
  }
  static std::string stereo_dirs() {
    return "sequence --calib " + stereo_ + "/calib.yaml --left-dir " + stereo_ +
           "/left --right-dir " + stereo_ + "/right" + posed(stereo_);
  }
  static std::string stereo_, mono_;
};
std::string CliSequenceSources::stereo_, CliSequenceSources::mono_;

// The monocular pipeline over consecutive frames feeds the map: what it marks tall stands on
// the true obstacles, and the planner finds a path ahead.
TEST_F(CliSequenceSources, MonoFlightMapsObstaclesAndPlans) {
  const std::string out = testkit::scratch_dir("cli_seq_src_mono_out");
  auto r = run_cli("sequence --camera mono --calib " + mono_ + "/intrinsics.yaml --frames-dir " +
                   mono_ + "/frames" + posed(mono_) + " --goal 1.2,0,6 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"frames.jsonl", "summary.json", "map.png", "map.ply", "map.bt", "path.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  std::string report;
  EXPECT_TRUE(testkit::contract_valid(out + "/path.json", "path.schema.json", report)) << report;
  const json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["camera"], "mono");
  EXPECT_EQ(s["processed"].get<int>(), 12);
  for (const char* stage : {"mops", "sift", "map", "plan", "end_to_end"})
    EXPECT_TRUE(s["latency_ms"].contains(stage)) << stage;
  EXPECT_GT(s["peak_rss_mb"].get<double>(), 0);
  EXPECT_TRUE(s["path_found"].get<bool>());

  const auto lines = read_lines(out + "/frames.jsonl");
  ASSERT_EQ(lines.size(), 12u);
  const std::string second = out + "/second_frame.json";  // the first pair's result
  std::ofstream(second) << lines[1].dump(2) << "\n";
  report.clear();
  EXPECT_TRUE(testkit::contract_valid(second, "mono-result.schema.json", report)) << report;
  int with_points = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    ASSERT_TRUE(lines[i].contains("sift")) << lines[i].dump();
    with_points +=
        lines[i]["sift"]["points"].get<int>() + lines[i]["mops"]["points"].get<int>() > 0;
    EXPECT_EQ(lines[i]["key_frame"].get<int>(), int(i) - 1);  // 7.5 cm steps: every pair
    if (lines[i]["plan"]["found"].get<bool>()) {
      EXPECT_EQ(lines[i]["plan"]["status"], "map_only");
    }
  }
  EXPECT_GE(with_points, 10);
  EXPECT_GT(lines.back()["map"]["known_cells"].get<int>(), 20);

  // Cell tops at least 0.6 m above the ground (world y <= ground_y - 0.6) lie on or near
  // (0.75 m: two cells plus triangulation error) a true obstacle.
  const json course = read_json(mono_ + "/course.json");
  const double ground_y = course["ground_y_m"];
  int tall = 0;
  for (const cv::Vec3f& p : read_map_ply(out + "/map.ply")) {
    if (p[1] > ground_y - 0.6) continue;
    ++tall;
    double best = 1e9;
    for (const json& o : course["obstacles"])
      best = std::min(best, footprint_distance(o, p[0], p[2]));
    EXPECT_LT(best, 0.75) << "tall cell at x " << p[0] << " z " << p[2];
  }
  EXPECT_GT(tall, 0);
}

TEST_F(CliSequenceSources, MonoBadInputIsAUsageError) {
  const std::string out = testkit::scratch_dir("cli_seq_src_mono_bad") + "/out";
  const std::string base = "sequence --camera mono --calib " + mono_ + "/intrinsics.yaml" +
                           posed(mono_) + " --out " + out;
  auto r = run_cli(base);  // no input
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--frames-dir"), std::string::npos) << r.output;
  r = run_cli(base + " --left-dir " + stereo_ + "/left --right-dir " + stereo_ + "/right");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--frames-dir"), std::string::npos) << r.output;
  r = run_cli(base + " --frames-dir " + mono_ + "/frames --video x.avi");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("only one input"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

/// Writes `frames` into an MJPG AVI at 20 fps (no codec beyond FFmpeg's built-in MJPEG).
void write_video(const std::string& path, const std::vector<cv::Mat>& frames) {
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, frames.front().size(),
                    false);
  ASSERT_TRUE(w.isOpened()) << "cv::VideoWriter cannot write MJPG to " << path;
  for (const cv::Mat& f : frames) w.write(f);
}

// Side-by-side stereo frames of a video: the halves are the pair, the frame times (0, 50 ms,
// ...) plus the trajectory's start give the same poses as the frame names do.
TEST_F(CliSequenceSources, SideBySideStereoVideoMatchesTheDirectoryRun) {
  const std::string dir = testkit::scratch_dir("cli_seq_src_video");
  const auto lefts = sorted_files(stereo_ + "/left"), rights = sorted_files(stereo_ + "/right");
  std::vector<cv::Mat> frames;
  for (std::size_t i = 0; i < lefts.size(); ++i) {
    cv::Mat both;
    cv::hconcat(read_image_gray(lefts[i].string()), read_image_gray(rights[i].string()), both);
    frames.push_back(both);
  }
  write_video(dir + "/flight.avi", frames);
  auto r = run_cli(stereo_dirs() + " --goal 1.2,0,6 --out " + dir + "/dirs");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_cli("sequence --calib " + stereo_ + "/calib.yaml --video " + dir + "/flight.avi" +
              posed(stereo_) + " --goal 1.2,0,6 --out " + dir + "/video");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(dir + "/video/summary.json");
  EXPECT_EQ(s["source"], "video " + dir + "/flight.avi");
  EXPECT_EQ(s["processed"].get<int>(), 12);
  EXPECT_TRUE(s["path_found"].get<bool>());
  const auto by_dirs = read_lines(dir + "/dirs/frames.jsonl");
  const auto by_video = read_lines(dir + "/video/frames.jsonl");
  ASSERT_EQ(by_video.size(), by_dirs.size());
  for (std::size_t i = 0; i < by_video.size(); ++i) {
    EXPECT_NEAR(by_video[i]["timestamp"].get<double>(), by_dirs[i]["timestamp"].get<double>(),
                1e-6);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(by_video[i]["pose"]["position_m"][k].get<double>(),
                  by_dirs[i]["pose"]["position_m"][k].get<double>(), 1e-6);
    EXPECT_EQ(by_video[i]["left"], "frame " + std::to_string(i));
  }
  // MJPEG-compressed frames (what USB stereo cameras send): the compression noise must not
  // become obstacles: the occupied cells stay within 10 % of the PNG flight's.
  const int png = by_dirs.back()["map"]["occupied_cells"].get<int>();
  const int mjpeg = by_video.back()["map"]["occupied_cells"].get<int>();
  EXPECT_GT(png, 5);  // 7: the tail rule keeps the cells before the faces free (global_map.hpp)
  EXPECT_LE(std::abs(mjpeg - png), 0.10 * png) << "PNG " << png << ", MJPEG " << mjpeg;
}

TEST_F(CliSequenceSources, MonoVideoByIndexUsesWholeFrames) {
  const std::string dir = testkit::scratch_dir("cli_seq_src_mono_video");
  std::vector<cv::Mat> frames;
  for (const auto& f : sorted_files(mono_ + "/frames"))
    frames.push_back(read_image_gray(f.string()));
  frames.resize(6);
  write_video(dir + "/mono.avi", frames);
  auto r = run_cli("sequence --camera mono --calib " + mono_ + "/intrinsics.yaml --video " + dir +
                   "/mono.avi" + posed(mono_) + " --poses-by-index --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = read_lines(dir + "/out/frames.jsonl");
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_GT(lines.back()["sift"]["keypoints"][1].get<int>(), 0);
}

TEST_F(CliSequenceSources, UnopenableVideoOrCameraIsAClearError) {
  const std::string dir = testkit::scratch_dir("cli_seq_src_bad_video");
  std::ofstream(dir + "/not_a_video.avi") << "this is text, not a video\n";
  struct Case {
    std::string input, needle;
  };
  const std::vector<Case> cases = {
      {"--video " + dir + "/missing.avi", "no such file"},
      {"--video " + dir + "/not_a_video.avi", "cannot open"},
      {"--camera-index 97", "--camera-index 97"},
  };
  for (const auto& k : cases) {
    const std::string out = dir + "/out";
    auto r = run_cli("sequence --calib " + stereo_ + "/calib.yaml " + k.input + posed(stereo_) +
                     " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << k.input << "\n" << r.output;
    EXPECT_NE(r.output.find(k.needle), std::string::npos) << k.input << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << k.input;
  }
}

// Frames arriving far faster than processing: the latest-wins queue drops and counts them.
TEST_F(CliSequenceSources, RealtimeFasterThanProcessingDropsAndCountsFrames) {
  const std::string out = testkit::scratch_dir("cli_seq_src_rt_fast");
  auto r = run_cli(stereo_dirs() + " --realtime 1000 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(out + "/summary.json");
  const int dropped = s["frames_dropped"], processed = s["processed"];
  EXPECT_GT(dropped, 0) << s.dump(2);
  EXPECT_EQ(processed + dropped, 12) << s.dump(2);
  EXPECT_EQ(s["frames"].get<int>(), 12);
  EXPECT_EQ(read_lines(out + "/frames.jsonl").size(), std::size_t(processed));
  const json& rt = s["realtime"];
  EXPECT_EQ(rt["frames_dropped"].get<int>(), dropped);
  EXPECT_EQ(rt["queue_capacity"].get<int>(), 1);
  for (const char* p : {"p50", "p95", "p99"}) EXPECT_GT(rt["end_to_end_ms"][p].get<double>(), 0);
  EXPECT_LE(rt["end_to_end_ms"]["p50"].get<double>(), rt["end_to_end_ms"]["p99"].get<double>());
}

// A rate well below the processing rate (4 fps: 250 ms per frame) drops nothing.
TEST_F(CliSequenceSources, RealtimeAtASlowRateDropsNothing) {
  const std::string out = testkit::scratch_dir("cli_seq_src_rt_slow");
  auto r = run_cli(stereo_dirs() + " --realtime 4 --queue 2 --max-frames 5 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["frames_dropped"].get<int>(), 0) << s.dump(2);
  EXPECT_EQ(s["processed"].get<int>(), 5);
  EXPECT_EQ(s["realtime"]["queue_capacity"].get<int>(), 2);
  // Paced: 5 frames at 4 fps take at least the 4 periods between them.
  EXPECT_GE(s["wall_s"].get<double>(), 0.95);
}

}  // namespace
}  // namespace uav
