// Determinism and concurrency of the pipelines: detectors in several threads on one shared
// Runtime give what one thread gives; OpenCL and the fallback give the same integer stereo
// results; the CLI's result.json (timings aside) and its outputs are the same run after run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/cli_runner.hpp"
#include "support/test_support.hpp"
#include "uav/mono_detector.hpp"
#include "uav/poses.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"
#include "util/parallel.hpp"

namespace uav {
namespace {

using nlohmann::json;

// The integer parts of a stereo result: disparity and each band's obstacle boxes.
struct StereoSummary {
  cv::Mat disparity16;
  std::vector<std::vector<cv::Rect>> boxes;
};

StereoSummary summarise(const StereoResult& r) {
  StereoSummary s{r.disparity16.clone(), {}};
  for (const auto& band : r.bands) {
    s.boxes.emplace_back();
    for (const auto& o : band.obstacles) s.boxes.back().push_back(o.bbox_px);
  }
  return s;
}

// Three threads, each with its own detector on `rt`, two scenes each, twice: every result
// equals the one-thread result of its scene.
void stereo_detectors_share_runtime(Runtime& rt) {
  const synth::SynthCamera cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  std::vector<synth::SynthStereo> scenes;
  std::vector<StereoSummary> expected;
  for (unsigned seed : {7u, 11u}) {
    scenes.push_back(synth::render_stereo(synth::random_scene(seed), cam));
    StereoObstacleDetector det(rt, synth::rectified_calibration(cam), {});
    expected.push_back(summarise(det.detect(scenes.back().left.image, scenes.back().right.image)));
  }
  std::vector<std::vector<StereoSummary>> got(3);
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      StereoObstacleDetector det(rt, synth::rectified_calibration(cam), {});
      for (int round = 0; round < 2; ++round)
        for (const auto& s : scenes)
          got[t].push_back(summarise(det.detect(s.left.image, s.right.image)));
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 3; ++t)
    for (std::size_t k = 0; k < got[t].size(); ++k) {
      const StereoSummary& e = expected[k % scenes.size()];
      EXPECT_EQ(testkit::exact_mismatch(got[t][k].disparity16, e.disparity16), "")
          << "thread " << t << " run " << k;
      EXPECT_EQ(got[t][k].boxes, e.boxes) << "thread " << t << " run " << k;
    }
}

TEST(ConcurrencyFallback, StereoDetectorsOnOneRuntimeMatchOneThread) {
  stereo_detectors_share_runtime(testkit::fallback_runtime());
}

// One detector on every thread of the pool and on one thread only (the fill planned beside the
// matching, the refit's two tasks, each band's merge, parts and feasible regions in its own
// task): every output is the same.
TEST(ConcurrencyFallback, StereoDetectorOnThePoolMatchesOneThread) {
  const synth::SynthCamera cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  for (unsigned seed : {7u, 105u}) {
    const auto s = synth::render_stereo(synth::random_scene(seed), cam);
    StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam), {});
    const StereoResult pool = det.detect(s.left.image, s.right.image);
    StereoResult one;
    {
      util::ScopedThreadBudget budget(1);
      one = det.detect(s.left.image, s.right.image);
    }
    EXPECT_EQ(testkit::exact_mismatch(pool.depth, one.depth), "") << "seed " << seed;
    EXPECT_EQ(summarise(pool).boxes, summarise(one).boxes) << "seed " << seed;
    ASSERT_EQ(pool.bands.size(), one.bands.size());
    for (std::size_t b = 0; b < pool.bands.size(); ++b) {
      EXPECT_EQ(testkit::exact_mismatch(pool.bands[b].mask, one.bands[b].mask), "");
      EXPECT_EQ(pool.bands[b].feasible.size(), one.bands[b].feasible.size());
      EXPECT_EQ(pool.bands[b].steer_deg.has_value(), one.bands[b].steer_deg.has_value());
      for (std::size_t i = 0; i < pool.bands[b].obstacles.size(); ++i)
        EXPECT_EQ(pool.bands[b].obstacles[i].median_distance_m,
                  one.bands[b].obstacles[i].median_distance_m);
    }
    EXPECT_EQ(pool.points.size(), one.points.size()) << "seed " << seed;
  }
}

TEST(ConcurrencyOpenCL, StereoDetectorsOnOneRuntimeMatchOneThread) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  stereo_detectors_share_runtime(*cl);
}

// OpenCL against the fallback on the whole stereo pipeline: every integer output is equal
// (rectified images, disparity, cleaned band masks, obstacle and feasible-region boxes).
TEST(DeterminismOpenCL, StereoIntegerResultsMatchFallback) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const synth::SynthCamera cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  for (unsigned seed : {7u, 11u, 23u}) {
    SCOPED_TRACE("scene " + std::to_string(seed));
    const auto st = synth::render_stereo(synth::random_scene(seed), cam);
    const StereoResult a = StereoObstacleDetector(*cl, synth::rectified_calibration(cam), {})
                               .detect(st.left.image, st.right.image);
    const StereoResult b =
        StereoObstacleDetector(testkit::fallback_runtime(), synth::rectified_calibration(cam), {})
            .detect(st.left.image, st.right.image);
    EXPECT_EQ(testkit::exact_mismatch(a.rectified_left, b.rectified_left), "");
    EXPECT_EQ(testkit::exact_mismatch(a.disparity16, b.disparity16), "");
    ASSERT_EQ(a.bands.size(), b.bands.size());
    for (std::size_t i = 0; i < a.bands.size(); ++i) {
      EXPECT_EQ(testkit::exact_mismatch(a.bands[i].mask, b.bands[i].mask), "") << "band " << i;
      ASSERT_EQ(a.bands[i].obstacles.size(), b.bands[i].obstacles.size()) << "band " << i;
      for (std::size_t k = 0; k < a.bands[i].obstacles.size(); ++k)
        EXPECT_EQ(a.bands[i].obstacles[k].bbox_px, b.bands[i].obstacles[k].bbox_px);
      ASSERT_EQ(a.bands[i].feasible.size(), b.bands[i].feasible.size()) << "band " << i;
      for (std::size_t k = 0; k < a.bands[i].feasible.size(); ++k)
        EXPECT_EQ(a.bands[i].feasible[k].bbox_px, b.bands[i].feasible[k].bbox_px);
    }
  }
}

// Two threads running monocular detectors (each with its concurrent MOPS and SIFT branches)
// on one Runtime: the same points as one thread.
TEST(ConcurrencyFallback, MonoDetectorsOnOneRuntimeMatchOneThread) {
  const synth::SynthCamera cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  const auto pair = synth::render_mono_pair(synth::random_scene(3), cam, 3);
  const PinholeCamera pin{cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  const auto a = to_isometry(pair.prev_pose), b = to_isometry(pair.cur_pose);
  Runtime& rt = testkit::fallback_runtime();
  const MonoResult expected =
      MonoObstacleDetector(rt, pin).detect(pair.prev.image, pair.cur.image, a, b);
  ASSERT_GT(expected.points.size(), 0u);
  std::vector<MonoResult> got(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      got[t] = MonoObstacleDetector(rt, pin).detect(pair.prev.image, pair.cur.image, a, b);
    });
  for (auto& th : threads) th.join();
  for (const MonoResult& r : got) {
    ASSERT_EQ(r.points.size(), expected.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      EXPECT_EQ(r.points[i].pixel, expected.points[i].pixel) << i;
      EXPECT_EQ(r.points[i].point, expected.points[i].point) << i;
    }
    EXPECT_EQ(r.obstacles.size(), expected.obstacles.size());
  }
}

// result.json without its timings (every "timing_ms" / "time_ms" member, at any depth).
json without_timings(json j) {
  if (j.is_object()) {
    j.erase("timing_ms");
    j.erase("time_ms");
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

json read_json(const std::string& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << path;
  return json::parse(f, nullptr, false);
}

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Runs `uavision <args> --out DIR` twice; both outputs must agree (timings aside) in
// result.json and byte for byte in `same_files`.
void cli_repeats(const std::string& name, const std::string& args,
                 const std::vector<std::string>& same_files) {
  std::string dirs[2];
  for (int run = 0; run < 2; ++run) {
    dirs[run] = testkit::scratch_dir(name + "_" + std::to_string(run));
    const auto r = testkit::run_cli(args + " --out " + dirs[run]);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const json a = without_timings(read_json(dirs[0] + "/result.json"));
  const json b = without_timings(read_json(dirs[1] + "/result.json"));
  EXPECT_FALSE(a.is_discarded());
  EXPECT_EQ(a, b) << "first run:\n" << a.dump(1) << "\nsecond run:\n" << b.dump(1);
  for (const std::string& f : same_files)
    EXPECT_TRUE(read_bytes(dirs[0] + "/" + f) == read_bytes(dirs[1] + "/" + f)) << f;
}

TEST(DeterminismCli, StereoResultRepeatsRunAfterRun) {
  const std::string scene = testkit::scratch_dir("determinism_stereo_scene");
  ASSERT_EQ(testkit::run_cli("synth --seed 5 --size 320x240 --focal 225 --out " + scene).exit_code,
            0);
  cli_repeats("determinism_stereo",
              "stereo --calib " + scene + "/calib.yaml --left " + scene + "/left.png --right " +
                  scene + "/right.png --backend fallback",
              {"disparity16.png", "disparity.pfm", "points.ply"});
}

TEST(DeterminismCli, MonoResultRepeatsRunAfterRun) {
  const std::string scene = testkit::scratch_dir("determinism_mono_scene");
  ASSERT_EQ(
      testkit::run_cli("synth --mono --seed 3 --size 320x240 --focal 225 --out " + scene).exit_code,
      0);
  cli_repeats("determinism_mono",
              "mono --calib " + scene + "/intrinsics.yaml --frames " + scene + "/prev.png " +
                  scene + "/cur.png --poses " + scene + "/poses.txt --backend fallback",
              {"points.csv"});
}

}  // namespace
}  // namespace uav
