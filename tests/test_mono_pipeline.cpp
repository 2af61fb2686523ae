// The monocular pipeline on rendered moving-camera pairs: triangulated depth against ground
// truth, point count against an OpenCV-only SIFT pipeline, shape classes of hand-built scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/opencv_mono_reference.hpp"
#include "support/test_support.hpp"
#include "uav/mono_detector.hpp"
#include "uav/poses.hpp"
#include "uav/synth.hpp"
#include "util/parallel.hpp"
#include "util/scheduler.hpp"

namespace uav {
namespace {

PinholeCamera pinhole(const synth::SynthCamera& c) {
  return {cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1), cv::Mat()};
}

// The OpenCV-only pipeline: cv::SIFT on both frames, BFMatcher knn + ratio 0.6, then
// cv::triangulatePoints with the known poses; points in front of both cameras (> 0.1 m).
int opencv_points(const synth::SynthMonoPair& pair, const PinholeCamera& cam) {
  auto sift = cv::SIFT::create();
  const Eigen::Isometry3d wa = to_isometry(pair.prev_pose), wb = to_isometry(pair.cur_pose);
  cv::Mat X = testkit::opencv_sift_triangulate(*sift, pair.prev.image, pair.cur.image,
                                               testkit::projection_matrix(cam, wa),
                                               testkit::projection_matrix(cam, wb));
  if (X.empty()) return 0;
  X.convertTo(X, CV_64F);
  int n = 0;
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    if (std::abs(w) < 1e-12) continue;
    const Eigen::Vector3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
    if ((wa.inverse() * p).z() > 0.1 && (wb.inverse() * p).z() > 0.1) ++n;
  }
  return n;
}

// Nearest ground-truth depth at a CUR pixel (0 outside or where nothing was hit).
double truth_depth(const cv::Mat& depth, cv::Point2f px) {
  const int x = int(std::lround(px.x)), y = int(std::lround(px.y));
  if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return 0;
  return depth.at<float>(y, x);
}

TEST(MonoPipeline, DepthMatchesGroundTruthOnRenderedPairs) {
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 450, 0.12);
  const PinholeCamera pin = pinhole(cam);
  MonoObstacleDetector det(testkit::fallback_runtime(), pin);
  for (unsigned seed : {3u, 11u, 29u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto scene = synth::random_scene(seed);
    const auto pair = synth::render_mono_pair(scene, cam, seed);
    const MonoResult r = det.detect(pair.prev.image, pair.cur.image, to_isometry(pair.prev_pose),
                                    to_isometry(pair.cur_pose));
    std::vector<double> rel;
    for (const auto& p : r.points) {
      const double gt = truth_depth(pair.cur.depth, p.pixel);
      if (gt > 0) rel.push_back(std::abs(p.point.z - gt) / gt);
    }
    ASSERT_GT(rel.size(), 50u);
    std::sort(rel.begin(), rel.end());
    const double median = rel[rel.size() / 2];
    const double within =
        double(std::lower_bound(rel.begin(), rel.end(), 0.10) - rel.begin()) / double(rel.size());
    const int reference = opencv_points(pair, pin);
    std::cout << "seed " << seed << ": points " << r.points.size() << " (mops " << r.mops.points
              << ", sift " << r.sift.points << "), opencv " << reference << ", median rel err "
              << median << ", within 10% " << within << "\n";
    // Issue 5's levels; the count is our total (MOPS + SIFT points) against the OpenCV SIFT
    // pipeline's. Measured (seeds 3, 11, 29): within 10 % 0.983 / 0.981 / 0.961, median 0.26 /
    // 0.24 / 0.40 %, points 2467 / 735 / 669 (SIFT 616 / 109 / 158) against OpenCV's 566 / 155 /
    // 147. Before the epipolar refinement (ZNCC check) 0.84-0.91 were within: coarse-level MOPS
    // positions a pixel or more off, which far points (the wall at 15 m, 0.2-0.4 m baseline)
    // turn into > 10 % depth errors, and corners formed by an occluding edge over the
    // background (T-junctions), which move with neither surface.
    EXPECT_LE(median, 0.03);
    EXPECT_GE(within, 0.90);
    EXPECT_GE(double(r.points.size()), double(reference));
  }
}

// A camera with radial distortion (k1 = -0.25, like EuRoC's): the rendered pinhole pair is
// warped into the distorted images that camera would see; the detector undistorts them
// first, leaves its inputs alone, and its pixels are those of the distorted images (moved
// back into the pinhole view, they find the rendered depth).
TEST(MonoPipeline, DistortedCameraKeepsTheDepthAccuracy) {
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 450, 0.12);
  const PinholeCamera pin = pinhole(cam);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << -0.25, 0.05, 0, 0);
  const auto pair = synth::render_mono_pair(synth::random_scene(3), cam, 3);
  // Distorted pixel -> pinhole pixel: undistortPoints with P = K.
  std::vector<cv::Point2f> grid, pinhole_px;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) grid.emplace_back(float(x), float(y));
  cv::undistortPoints(grid, pinhole_px, cv::Mat(pin.K), D, cv::noArray(), cv::Mat(pin.K));
  cv::Mat map(480, 640, CV_32FC2, pinhole_px.data());
  cv::Mat prev, cur;
  cv::remap(pair.prev.image, prev, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(pair.cur.image, cur, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const cv::Mat cur_copy = cur.clone();
  MonoObstacleDetector det(testkit::fallback_runtime(), {pin.K, D});
  const MonoResult r =
      det.detect(prev, cur, to_isometry(pair.prev_pose), to_isometry(pair.cur_pose));
  EXPECT_EQ(cv::norm(cur, cur_copy, cv::NORM_INF), 0.0) << "the detector changed its input";
  std::vector<double> rel;
  for (const auto& p : r.points) {
    const int x = int(std::lround(p.pixel.x)), y = int(std::lround(p.pixel.y));
    if (x < 0 || y < 0 || x >= 640 || y >= 480) continue;
    const double gt = truth_depth(pair.cur.depth, pinhole_px[std::size_t(y) * 640 + x]);
    if (gt > 0) rel.push_back(std::abs(p.point.z - gt) / gt);
  }
  ASSERT_GT(rel.size(), 300u);
  std::sort(rel.begin(), rel.end());
  const double within =
      double(std::lower_bound(rel.begin(), rel.end(), 0.10) - rel.begin()) / double(rel.size());
  std::cout << rel.size() << " points, median rel err " << rel[rel.size() / 2] << ", within 10% "
            << within << "\n";
  EXPECT_LE(rel[rel.size() / 2], 0.03);
  EXPECT_GE(within, 0.90);
}

// One obstacle 4 m ahead, a textured wall 15 m away; the camera steps 0.4 m right and 0.1 m
// forward. Returns the obstacle of the result overlapping the true one most (index -1: none).
struct SceneResult {
  MonoResult result;
  int best = -1;  ///< index into result.obstacles
  const MonoObstacle* obstacle() const { return best < 0 ? nullptr : &result.obstacles[best]; }
};

SceneResult run_one_obstacle(const synth::Obstacle& o) {
  synth::SynthScene scene;
  scene.seed = 5;
  scene.obstacles.push_back(o);
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 450, 0.12);
  Eigen::Isometry3d prev = Eigen::Isometry3d::Identity(), cur = prev;
  cur.translation() = Eigen::Vector3d(0.4, 0, 0.1);
  const auto a = synth::render_view(scene, cam, prev), b = synth::render_view(scene, cam, cur);
  const auto truth = synth::obstacle_truth(scene, b);
  MonoObstacleDetector det(testkit::fallback_runtime(), pinhole(cam));
  SceneResult s;
  s.result = det.detect(a.image, b.image, prev, cur);
  double best_iou = 0;
  for (const auto& ob : s.result.obstacles) {
    const cv::Rect2d t(truth[0].bbox);
    const double inter = (ob.bbox_px & t).area(), uni = ob.bbox_px.area() + t.area() - inter;
    if (uni > 0 && inter / uni > best_iou) {
      best_iou = inter / uni;
      s.best = int(&ob - s.result.obstacles.data());
    }
  }
  for (const auto& ob : s.result.obstacles)
    std::cout << "obstacle " << ob.id << " " << to_string(ob.kind) << " DM "
              << ob.outline_distance_m << " DS " << ob.interior_distance_m.value_or(-1)
              << " outline " << ob.outline_points << " interior " << ob.interior_points << "\n";
  return s;
}

// The frame's texture has low contrast: with MOPS's paper values (threshold 10, 500 per level,
// ratio 0.6) only 45 of CUR's ~1000 corners lay on it and 11 matched (40 x 40 px windows on its
// 22 px bars straddle the wall, which moves ~33 px relative to the bars), too few for an
// outline; MonoParams' MOPS defaults (threshold 2, 2000 per level, ratio 0.8) find it.
TEST(MonoPipeline, OpenFrameIsOpen) {
  synth::Obstacle f;
  f.kind = synth::ObstacleKind::Frame;
  f.base = Eigen::Vector3d(0, 1.2, 4);
  f.width = 2.0;
  f.height = 2.0;
  f.depth = 0.2;
  f.bar = 0.2;
  f.sill = 0.3;
  f.texture_seed = 7;
  const SceneResult s = run_one_obstacle(f);
  ASSERT_NE(s.obstacle(), nullptr) << "no obstacle found over the frame";
  EXPECT_EQ(s.obstacle()->kind, ObstacleKind::Open);
  EXPECT_NEAR(s.obstacle()->outline_distance_m, 4.0, 0.4);
}

TEST(MonoPipeline, SolidBoxIsClosedOrConvex) {
  synth::Obstacle b;
  b.kind = synth::ObstacleKind::Box;
  b.base = Eigen::Vector3d(0, 1.2, 4.5);
  b.width = 1.6;
  b.height = 1.6;
  b.depth = 1.0;
  b.texture_seed = 9;
  const SceneResult s = run_one_obstacle(b);
  ASSERT_NE(s.obstacle(), nullptr) << "no obstacle found over the box";
  EXPECT_TRUE(s.obstacle()->kind == ObstacleKind::Closed ||
              s.obstacle()->kind == ObstacleKind::Convex)
      << to_string(s.obstacle()->kind);
  EXPECT_NEAR(s.obstacle()->outline_distance_m, 4.0, 0.4);
}

// The concurrency contract, checked without timing (robust on a loaded machine): while both
// branches run each has half the thread budget (one thread on 2 cores), the branch left alone
// gets the whole budget, sequential runs keep half throughout, and the budget is restored
// afterwards.
TEST(MonoScheduler, ConcurrentBranchesSplitTheThreadBudget) {
  const int full = util::thread_budget();
  const int half = std::max(1, full / 2);
  std::atomic<int> started{0};
  std::atomic<bool> a_read{false}, b_read{false};
  int in_a = 0, in_b = 0, b_alone = 0;
  auto both_started = [&] {
    ++started;
    while (started.load() < 2) std::this_thread::yield();
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  run_branches(
      [&] {
        both_started();
        in_a = util::thread_budget();
        a_read = true;
        // Both read their share while both run (on a busy machine b's thread may otherwise
        // read it only after a has returned and its runner left).
        while (!b_read.load() && std::chrono::steady_clock::now() < give_up)
          std::this_thread::yield();
      },
      [&] {
        both_started();
        in_b = util::thread_budget();
        b_read = true;
        while (!a_read.load()) std::this_thread::yield();
        // a's runner leaves once a returns: its threads come to b.
        while (util::thread_budget() != full && std::chrono::steady_clock::now() < give_up)
          std::this_thread::yield();
        b_alone = util::thread_budget();
      },
      true);
  EXPECT_EQ(in_a, half);
  EXPECT_EQ(in_b, half);
  EXPECT_EQ(b_alone, full);
  EXPECT_EQ(util::thread_budget(), full);
  run_branches([&] { in_a = util::thread_budget(); }, [&] { in_b = util::thread_budget(); }, false);
  EXPECT_EQ(in_a, half);
  EXPECT_EQ(in_b, half);
  EXPECT_EQ(util::thread_budget(), full);
}

// Tasks are all run once, in order on each runner, and the first failing task's exception (in
// the order given) comes back after all have ended.
TEST(MonoScheduler, RunTasksRunsEachOnceAndRethrowsTheFirstError) {
  for (const bool concurrent : {true, false}) {
    std::vector<std::atomic<int>> runs(6);
    std::vector<std::function<void()>> tasks;
    for (int i = 0; i < 6; ++i)
      tasks.push_back([&runs, i] {
        ++runs[i];
        if (i == 2 || i == 4) throw std::runtime_error("task " + std::to_string(i));
      });
    try {
      run_tasks(tasks, concurrent);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 2");
    }
    for (int i = 0; i < 6; ++i) EXPECT_EQ(runs[i].load(), 1) << "task " << i;
  }
}

TEST(MonoScheduler, ThreadBudgetNestsAndRestores) {
  const int full = util::thread_budget();
  {
    util::ScopedThreadBudget one(1);
    EXPECT_EQ(util::thread_budget(), 1);
    EXPECT_EQ(util::parallel_threads(), 1);
    {
      util::ScopedThreadBudget many(1000);
      EXPECT_EQ(util::thread_budget(), full);
    }
    EXPECT_EQ(util::thread_budget(), 1);
  }
  EXPECT_EQ(util::thread_budget(), full);
}

// Concurrent and sequential runs give the same points (the split changes no result).
TEST(MonoScheduler, ConcurrentEqualsSequential) {
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 450, 0.12);
  const auto pair = synth::render_mono_pair(synth::random_scene(3), cam, 3);
  MonoParams pc, ps;
  ps.concurrent = false;
  MonoObstacleDetector dc(testkit::fallback_runtime(), pinhole(cam), pc);
  MonoObstacleDetector ds(testkit::fallback_runtime(), pinhole(cam), ps);
  const auto a = to_isometry(pair.prev_pose), b = to_isometry(pair.cur_pose);
  const MonoResult rc = dc.detect(pair.prev.image, pair.cur.image, a, b);
  const MonoResult rs = ds.detect(pair.prev.image, pair.cur.image, a, b);
  std::cout << "concurrent total " << rc.total_ms << " ms (mops " << rc.mops.ms << ", sift "
            << rc.sift.ms << "), sequential " << rs.total_ms << " ms (mops " << rs.mops.ms
            << ", sift " << rs.sift.ms << ")\n";
  ASSERT_EQ(rc.points.size(), rs.points.size());
  for (std::size_t i = 0; i < rc.points.size(); ++i) {
    EXPECT_EQ(rc.points[i].pixel, rs.points[i].pixel);
    EXPECT_EQ(rc.points[i].point, rs.points[i].point);
  }
  EXPECT_EQ(rc.obstacles.size(), rs.obstacles.size());
}

}  // namespace
}  // namespace uav
