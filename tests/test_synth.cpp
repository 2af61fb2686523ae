// Synthetic renderer: ground truth geometry (analytic depths, d = f B / z), left-right
// photo-consistency, the true obstacle list, moving-camera pairs, flight sequences, speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/disparity_file_eval.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

using namespace uav::synth;

// Is world point p inside the solid of obstacle o (shrunk by `margin` metres of slack)?
bool inside(const Obstacle& o, const Eigen::Vector3d& p, double margin) {
  const Eigen::Vector3d l = obstacle_to_world(o).inverse() * p;
  const double up = -l.y();  // height above the ground
  if (up < -margin || up > o.height + margin) return false;
  if (o.kind == ObstacleKind::Pole) return std::hypot(l.x(), l.z()) < o.width / 2 + margin;
  const bool in_outer =
      std::fabs(l.x()) < o.width / 2 + margin && std::fabs(l.z()) < o.depth / 2 + margin;
  if (!in_outer || o.kind == ObstacleKind::Box) return in_outer;
  const bool between_posts = std::fabs(l.x()) < o.width / 2 - o.bar - margin;
  const bool in_hole = up > o.sill + o.bar + margin && up < o.height - o.bar - margin;
  const bool under_sill = up < o.sill - margin;
  return !(between_posts && (in_hole || under_sill));
}

TEST(SynthRender, DepthIsAnalyticAndDisparityIsFocalBaselineOverDepth) {
  SynthScene scene = random_scene(11);
  const SynthCamera cam = SynthCamera::make({320, 240}, 240, 0.1);
  const SynthStereo s = render_stereo(scene, cam);
  ASSERT_EQ(s.left.image.type(), CV_8UC1);
  ASSERT_EQ(s.disparity.type(), CV_32FC1);
  ASSERT_EQ(s.left.depth.size(), cv::Size(320, 240));
  int ground = 0, wall = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const float z = s.left.depth.at<float>(y, x), d = s.disparity.at<float>(y, x);
      const int label = s.left.labels.at<int>(y, x);
      if (z <= 0) {
        EXPECT_EQ(d, 0.0f);
        continue;
      }
      ASSERT_NEAR(d, 240 * 0.1 / z, 1e-5 * d) << x << "," << y;
      if (label == kLabelGround) {  // the plane y = ground_y: z = fy h / (v - cy)
        ASSERT_NEAR(z, 240 * scene.ground_y / (y - cam.cy), 1e-4 * z) << x << "," << y;
        ++ground;
      } else if (label == kLabelWall) {
        ASSERT_NEAR(z, scene.wall_z, 1e-4) << x << "," << y;
        ++wall;
      }
    }
  EXPECT_GT(ground, 1000);
  EXPECT_GT(wall, 1000);
  // The right view's own ground truth: disparity_right = f B / right depth.
  for (int y = 0; y < 240; y += 7)
    for (int x = 0; x < 320; x += 7) {
      const float z = s.right.depth.at<float>(y, x);
      if (z > 0) {
        EXPECT_NEAR(s.disparity_right.at<float>(y, x), 24 / z, 1e-5 * 24 / z);
      }
    }
}

// Left pixels on a smooth, textured, unoccluded surface; mean and share of |I_l - I_r| <= 3
// with the right image sampled (linearly) at x - d - shift.
struct Consistency {
  int samples = 0;
  double within3 = 0, mean_abs = 0;
};

Consistency left_right_consistency(const SynthScene& scene, const SynthStereo& s, double shift) {
  Consistency c;
  int within = 0;
  double sum = 0;
  const cv::Mat& L = s.left.image;
  const cv::Mat& R = s.right.image;
  for (int y = 2; y < L.rows - 2; y += 2)
    for (int x = 2; x < L.cols - 2; x += 2) {
      const int label = s.left.labels.at<int>(y, x);
      const bool textured = label >= 0              ? scene.obstacles[std::size_t(label)].textured
                            : label == kLabelGround ? scene.textured_ground
                            : label == kLabelWall   ? scene.textured_wall
                                                    : false;
      if (!textured) continue;
      double lo = 1e9, hi = -1e9;
      bool same = true;
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i) {
          const float d = s.disparity.at<float>(y + j, x + i);
          lo = std::min(lo, double(d));
          hi = std::max(hi, double(d));
          same &= s.left.labels.at<int>(y + j, x + i) == label;
        }
      if (!same || hi - lo > 0.5) continue;
      const double d = s.disparity.at<float>(y, x);
      const double xr = x - d - shift;
      const int x0 = int(std::floor(xr));
      if (x0 < 2 || x0 + 3 >= R.cols) continue;
      // Not occluded in the right view: its ground truth there matches.
      if (std::fabs(s.disparity_right.at<float>(y, x0) - d) > 0.25 ||
          std::fabs(s.disparity_right.at<float>(y, x0 + 1) - d) > 0.25)
        continue;
      const double a = xr - x0;
      const double r = (1 - a) * R.at<uchar>(y, x0) + a * R.at<uchar>(y, x0 + 1);
      const double e = std::fabs(L.at<uchar>(y, x) - r);
      sum += e;
      within += e <= 3.0;
      ++c.samples;
    }
  if (c.samples > 0) {
    c.within3 = double(within) / c.samples;
    c.mean_abs = sum / c.samples;
  }
  return c;
}

TEST(SynthRender, TexturedPointsMatchAcrossTheStereoPairAtTrueDisparity) {
  const SynthScene scene = random_scene(5);
  const SynthCamera cam = SynthCamera::make({640, 480}, 450, 0.12);
  const SynthStereo s = render_stereo(scene, cam);
  const Consistency at_truth = left_right_consistency(scene, s, 0);
  const Consistency off = left_right_consistency(scene, s, 3);
  std::cout << "[          ] |I_l - I_r| at GT disparity: mean " << at_truth.mean_abs << ", "
            << 100 * at_truth.within3 << "% <= 3 over " << at_truth.samples
            << " samples; 3 px off: mean " << off.mean_abs << "\n";
  ASSERT_GT(at_truth.samples, 10000);
  EXPECT_GT(at_truth.within3, 0.97);
  EXPECT_LT(at_truth.mean_abs, 1.0);
  EXPECT_GT(off.mean_abs, 4 * at_truth.mean_abs);  // the texture does pin the disparity down
}

TEST(SynthTruth, HandPlacedBoxHasExactBoxAndDepths) {
  SynthScene scene;
  Obstacle box;
  box.kind = ObstacleKind::Box;
  box.width = box.height = box.depth = 1;
  box.base = Eigen::Vector3d(0, scene.ground_y, 4.5);  // front face at z = 4
  scene.obstacles.push_back(box);
  SynthCamera cam = SynthCamera::make({640, 480}, 400, 0.12);
  const SynthView v = render_view(scene, cam, cam.pose);
  const auto truth = obstacle_truth(scene, v);
  ASSERT_EQ(truth.size(), 1u);
  const ObstacleTruth& t = truth[0];
  EXPECT_TRUE(t.visible());
  // Front face x in [-0.5, 0.5] at z = 4: columns cx -+ 50; its top edge y = 0.2 at z = 4
  // (row cy + 20), its bottom on the ground (row cy + 120). The top face (seen from above)
  // reaches back to z = 5: row cy + 16.
  EXPECT_NEAR(t.bbox.x, 319.5 - 50, 1.0);
  EXPECT_NEAR(t.bbox.x + t.bbox.width - 1, 319.5 + 50, 1.0);
  EXPECT_NEAR(t.bbox.y, 239.5 + 400 * 0.2 / 5, 1.0);
  EXPECT_NEAR(t.bbox.y + t.bbox.height - 1, 239.5 + 400 * 1.2 / 4, 1.0);
  EXPECT_NEAR(t.min_depth, 4.0, 1e-4);
  EXPECT_NEAR(t.median_depth, 4.0, 1e-4);  // the front face dominates
  EXPECT_NEAR(t.area_px, 100 * 100 + 100 * 4, 300);
  EXPECT_TRUE(t.within(4.5));
  EXPECT_FALSE(t.within(4.0));
  EXPECT_NEAR(t.aabb_min.z(), 4.0, 1e-12);
  EXPECT_NEAR(t.aabb_max.z(), 5.0, 1e-12);
  EXPECT_NEAR(t.aabb_min.y(), 0.2, 1e-12);
  EXPECT_NEAR(t.aabb_max.y(), 1.2, 1e-12);
  EXPECT_NEAR(t.visible_centroid.x(), 0, 0.01);
}

TEST(SynthScene, RandomScenesAreDeterministicAndPlausible) {
  const SynthScene a = random_scene(3), b = random_scene(3), c = random_scene(4);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i)
    EXPECT_EQ(a.obstacles[i].base, b.obstacles[i].base);
  EXPECT_TRUE(c.obstacles.size() != a.obstacles.size() ||
              c.obstacles[0].base != a.obstacles[0].base);
  int side_by_side = 0, low_texture = 0, kinds[3] = {0, 0, 0};
  const SceneOptions opt;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const SynthScene s = random_scene(seed, opt);
    ASSERT_GE(int(s.obstacles.size()), opt.min_obstacles) << seed;
    ASSERT_LE(int(s.obstacles.size()), opt.max_obstacles) << seed;
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const Obstacle& o = s.obstacles[i];
      EXPECT_EQ(o.id, int(i));
      const double front = o.base.z() - o.depth / 2;
      EXPECT_GE(front, opt.min_distance - 1e-9) << seed;
      EXPECT_LE(front, opt.max_distance + 1e-9) << seed;
      EXPECT_EQ(o.base.y(), s.ground_y);
      EXPECT_FALSE(inside(o, Eigen::Vector3d::Zero(), 0.3));  // the camera is free
      ++kinds[int(o.kind)];
      low_texture += !o.textured;
      for (std::size_t j = 0; j < i; ++j) {
        const Obstacle& q = s.obstacles[j];
        const double gap = std::hypot(o.base.x() - q.base.x(), o.base.z() - q.base.z());
        EXPECT_GT(gap, 0.5 * (std::hypot(o.width, o.depth) + std::hypot(q.width, q.depth)))
            << "seed " << seed << ": obstacles " << i << " and " << j << " overlap";
        const double dz = std::fabs((o.base.z() - o.depth / 2) - (q.base.z() - q.depth / 2));
        const double dx = std::fabs(o.base.x() - q.base.x());
        side_by_side += dz > 0.5 && dx < 0.5 * (o.width + q.width) + 0.6;
      }
    }
    // Every obstacle is (at least partly) in view.
    const SynthCamera cam = SynthCamera::make({160, 120}, 112, 0.12);
    for (const ObstacleTruth& t : obstacle_truth(s, render_view(s, cam, cam.pose)))
      EXPECT_GT(t.aabb_max.z(), 0.0);
  }
  EXPECT_GT(side_by_side, 5);
  EXPECT_GT(low_texture, 5);
  EXPECT_GT(kinds[0], 5);
  EXPECT_GT(kinds[1], 5);
  EXPECT_GT(kinds[2], 5);
}

TEST(SynthTruth, ObstacleListAgreesWithTheLabelAndDepthMaps) {
  const SynthScene scene = random_scene(21);
  const SynthCamera cam = SynthCamera::make({320, 240}, 225, 0.12);
  const SynthStereo s = render_stereo(scene, cam);
  ASSERT_EQ(s.obstacles.size(), scene.obstacles.size());
  int visible = 0;
  for (const ObstacleTruth& t : s.obstacles) {
    SCOPED_TRACE(t.id);
    EXPECT_EQ(t.kind, scene.obstacles[std::size_t(t.id)].kind);
    if (!t.visible()) {
      EXPECT_TRUE(t.bbox.empty());
      continue;
    }
    ++visible;
    const cv::Mat mask = s.left.labels == t.id;
    EXPECT_EQ(cv::countNonZero(mask), t.area_px);
    EXPECT_EQ(cv::boundingRect(mask), t.bbox);
    double lo = 0, hi = 0;
    cv::minMaxLoc(s.left.depth, &lo, &hi, nullptr, nullptr, mask);
    EXPECT_FLOAT_EQ(float(t.min_depth), float(lo));
    EXPECT_LE(t.min_depth, t.median_depth);
    EXPECT_LE(t.median_depth, hi);
    EXPECT_GE(t.min_depth, t.aabb_min.z() - 1e-4);
    EXPECT_LE(hi, t.aabb_max.z() + 1e-4);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(t.visible_centroid[k], t.aabb_min[k] - 0.01);
      EXPECT_LE(t.visible_centroid[k], t.aabb_max[k] + 0.01);
    }
    EXPECT_EQ(t.within(2.0), t.min_depth < 2.0);
  }
  EXPECT_GE(visible, 2);
}

TEST(SynthMono, PairHasTheStepAndConsistentDepths) {
  const SynthScene scene = random_scene(8);
  const SynthCamera cam = SynthCamera::make({320, 240}, 225, 0.12);
  const SynthMonoPair p = render_mono_pair(scene, cam, 8);
  const double step = (p.cur_pose.p - p.prev_pose.p).norm();
  EXPECT_GE(step, 0.2);
  EXPECT_LE(step, 0.5);
  EXPECT_EQ(p.prev_pose.p, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(p.cur_pose.t - p.prev_pose.t, 0.5);
  EXPECT_LT(p.cur_pose.q.angularDistance(p.prev_pose.q), 1e-12);
  EXPECT_EQ(p.cur_obstacles.size(), scene.obstacles.size());
  // A PREV pixel's 3-D point, seen from CUR, has CUR's ground-truth depth (when not occluded).
  const Eigen::Isometry3d cur_from_prev =
      to_isometry(p.cur_pose).inverse() * to_isometry(p.prev_pose);
  int tried = 0, agreed = 0;
  for (int y = 5; y < 235; y += 5)
    for (int x = 5; x < 315; x += 5) {
      const double z = p.prev.depth.at<float>(y, x);
      if (z <= 0) continue;
      const Eigen::Vector3d X((x - cam.cx) / cam.fx * z, (y - cam.cy) / cam.fy * z, z);
      const Eigen::Vector3d Y = cur_from_prev * X;
      const double u = cam.fx * Y.x() / Y.z() + cam.cx, v = cam.fy * Y.y() / Y.z() + cam.cy;
      const int iu = int(std::lround(u)), iv = int(std::lround(v));
      if (iu < 0 || iv < 0 || iu >= 320 || iv >= 240) continue;
      if (std::fabs(u - iu) > 0.1 || std::fabs(v - iv) > 0.1) continue;  // near a pixel centre
      ++tried;
      agreed += std::fabs(p.cur.depth.at<float>(iv, iu) - Y.z()) < 0.01 * Y.z();
    }
  ASSERT_GT(tried, 20);
  EXPECT_GT(double(agreed) / tried, 0.8) << agreed << " of " << tried;
}

TEST(SynthSequence, LazyFlightPassesThroughTheFramesWithoutHittingAnything) {
  CourseOptions course;
  course.frames = 200;
  const SynthCamera cam = SynthCamera::make({160, 120}, 112, 0.12);
  const FlightSequence seq(9, cam, course);
  ASSERT_EQ(seq.size(), 200);
  EXPECT_GT(seq.scene().obstacles.size(), 5u);
  const Pose p0 = seq.pose(0);
  EXPECT_EQ(p0.p, Eigen::Vector3d::Zero());
  EXPECT_LT(p0.q.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_EQ(seq.timestamp_ns(1) - seq.timestamp_ns(0), 50000000);
  const auto poses = seq.poses();
  ASSERT_EQ(poses.size(), 200u);
  int frames = 0, passed_through = 0;
  for (const Obstacle& o : seq.scene().obstacles) frames += o.kind == ObstacleKind::Frame;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(poses[i].p.z(), course.speed * double(i) / course.fps, 1e-9);
    EXPECT_NEAR(poses[i].p.x(), course_path_x(course, poses[i].p.z()), 1e-9);
    if (i > 0) {
      EXPECT_GT(poses[i].t, poses[i - 1].t);
    }
  }
  // Densely along the path (with a UAV-sized margin): no solid, and every frame's plane is
  // crossed inside its hole.
  const double end = poses.back().p.z();
  for (double z = 0; z <= end; z += 0.02) {
    const Eigen::Vector3d c(course_path_x(course, z), 0, z);
    for (const Obstacle& o : seq.scene().obstacles) {
      ASSERT_FALSE(inside(o, c, 0.25)) << "path at z " << z << " hits obstacle " << o.id;
      if (o.kind == ObstacleKind::Frame && std::fabs(z - o.base.z()) < 0.01) ++passed_through;
    }
  }
  EXPECT_GT(frames, 0);
  EXPECT_GE(passed_through, 1);
  // Frames render on demand, with ground truth in the frame's own camera.
  const SynthFrame f = seq.frame(120);
  EXPECT_EQ(f.index, 120);
  EXPECT_EQ(f.timestamp_ns, seq.timestamp_ns(120));
  EXPECT_LT((to_isometry(f.pose).translation() - poses[120].p).norm(), 1e-9);
  EXPECT_EQ(f.stereo.left.image.size(), cv::Size(160, 120));
  EXPECT_GT(cv::countNonZero(f.stereo.disparity > 0), 160 * 120 / 2);
  testkit::expect_error([&] { seq.frame(200); }, ErrorCode::InvalidArgument, {"frame index 200"});
}

TEST(SynthRender, StereoPair640x480RendersInUnderASecondOnOneCore) {
  // CPU time of a one-thread render (robust to other processes on the machine); the default
  // renders with every core.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(NDEBUG)
  GTEST_SKIP() << "timing is meaningless in a sanitizer or unoptimised build";
#endif
  const SynthScene scene = random_scene(2);
  const SynthCamera cam = SynthCamera::make({640, 480}, 450, 0.12);
  RenderOptions one;
  one.threads = 1;
  const std::clock_t c0 = std::clock();
  const SynthStereo s = render_stereo(scene, cam, one);
  const double cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  const auto t0 = std::chrono::steady_clock::now();
  const SynthStereo p = render_stereo(scene, cam);
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[          ] 640x480 stereo pair with ground truth: " << cpu_ms
            << " ms CPU on one thread, " << wall_ms << " ms wall with all threads\n";
  EXPECT_EQ(testkit::max_abs_diff(s.left.image, p.left.image), 0);  // threads do not matter
  EXPECT_LT(cpu_ms, 1000.0);
}

TEST(SynthRender, BadParametersAreInvalidArguments) {
  const SynthScene scene = random_scene(1);
  SynthCamera cam = SynthCamera::make({64, 48}, 50, 0.1);
  cam.fx = 0;
  testkit::expect_error([&] { render_view(scene, cam, cam.pose); }, ErrorCode::InvalidArgument,
                        {"focal"});
  cam = SynthCamera::make({64, 48}, 50, 0);
  testkit::expect_error([&] { render_stereo(scene, cam); }, ErrorCode::InvalidArgument,
                        {"baseline"});
  cam = SynthCamera::make({64, 48}, 50, 0.1);
  RenderOptions ro;
  ro.supersample = 9;
  testkit::expect_error([&] { render_view(scene, cam, cam.pose, ro); }, ErrorCode::InvalidArgument,
                        {"supersample"});
  SceneOptions so;
  so.max_obstacles = 1;
  testkit::expect_error([&] { random_scene(1, so); }, ErrorCode::InvalidArgument,
                        {"max_obstacles"});
  CourseOptions co;
  co.frames = 0;
  testkit::expect_error([&] { FlightSequence(1, cam, co); }, ErrorCode::InvalidArgument,
                        {"frames"});
}

// OpenCV's SAD block matcher as a reference: textured scenes are matchable, low-texture
// obstacles are not (which the stereo pipeline's tests rely on).
TEST(SynthRender, BlockMatchingRecoversTexturedButNotLowTextureObstacles) {
  const SynthCamera cam = SynthCamera::make({640, 480}, 450, 0.12);
  SceneOptions textured;
  textured.low_texture_fraction = 0;
  SceneOptions flat;
  flat.low_texture_fraction = 1;
  auto score = [&](const SceneOptions& o, unsigned seed) {
    const SynthScene scene = random_scene(seed, o);
    RenderOptions noisy;
    noisy.noise_sigma = 1.5;  // sensor noise: what makes faint texture unmatchable
    const SynthStereo s = render_stereo(scene, cam, noisy);
    auto bm = cv::StereoBM::create(64, 11);
    cv::Mat d16, d;
    bm->compute(s.left.image, s.right.image, d16);
    d16.convertTo(d, CV_32F, 1.0 / 16);
    cv::Mat gt = s.disparity.clone();
    gt.setTo(0, s.left.labels < 0);  // obstacles only
    return evaluate_disparity_maps(d, gt, 64);
  };
  const DisparityFileScore t = score(textured, 5), f = score(flat, 5);
  std::cout << "[          ] StereoBM on obstacles: textured bad-2 " << t.bad2 << " density "
            << t.density << "; low-texture bad-2 " << f.bad2 << " density " << f.density << "\n";
  EXPECT_LT(t.bad2, 0.1);
  EXPECT_GT(t.density, 0.6);
  EXPECT_LT(f.density, 0.5 * t.density);
}

}  // namespace
}  // namespace uav
