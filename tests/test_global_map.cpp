// GlobalMap: frames, parameter checks, fusion (hits, height-aware misses, fading, range), the
// rolling window and flat memory.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "map_test_helpers.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"

namespace uav {
namespace {

using testkit::Box;
using testkit::Course;
using testkit::Cylinder;
using testkit::look_pose;
using testkit::render_points;

/// World points -> camera frame of `pose`.
std::vector<cv::Vec3f> to_camera(const std::vector<cv::Vec3d>& world,
                                 const Eigen::Isometry3d& pose) {
  std::vector<cv::Vec3f> out;
  const Eigen::Isometry3d inv = pose.inverse();
  for (const cv::Vec3d& w : world) {
    const Eigen::Vector3d p = inv * Eigen::Vector3d(w[0], w[1], w[2]);
    out.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  }
  return out;
}

/// Points on the plane x = x0 over y in [y0, y1], z in [z0, z1], every `step` metres.
std::vector<cv::Vec3d> face(double x0, double y0, double y1, double z0, double z1,
                            double step = 0.05) {
  std::vector<cv::Vec3d> out;
  for (double y = y0; y <= y1 + 1e-9; y += step)
    for (double z = z0; z <= z1 + 1e-9; z += step) out.emplace_back(x0, y, z);
  return out;
}

/// Ground points z = 0 over x in [x0, x1], y in [y0, y1].
std::vector<cv::Vec3d> ground(double x0, double x1, double y0, double y1, double step = 0.05) {
  std::vector<cv::Vec3d> out;
  for (double x = x0; x <= x1 + 1e-9; x += step)
    for (double y = y0; y <= y1 + 1e-9; y += step) out.emplace_back(x, y, 0.0);
  return out;
}

TEST(GlobalMapFrames, DefaultAxesAndConversions) {
  GlobalMap map;
  EXPECT_EQ(map.axis_e1(), cv::Vec3d(1, 0, 0));
  EXPECT_EQ(map.axis_e2(), cv::Vec3d(0, 1, 0));
  EXPECT_EQ(map.window_cells(), 133);  // round(40 / 0.3)
  const cv::Vec2d p = map.to_plane({1.2, -0.4, 3.0});
  EXPECT_DOUBLE_EQ(p[0], 1.2);
  EXPECT_DOUBLE_EQ(p[1], -0.4);
  EXPECT_DOUBLE_EQ(map.height_above_ground({1.2, -0.4, 3.0}), 3.0);
  EXPECT_EQ(map.cell_of({0.31, -0.01}), cv::Point(1, -1));
  const cv::Vec2d c = map.cell_center({1, -1});
  EXPECT_NEAR(c[0], 0.45, 1e-12);
  EXPECT_NEAR(c[1], -0.15, 1e-12);
  const cv::Vec3d w = map.to_world({2.5, -7.0}, 1.25);
  EXPECT_NEAR(cv::norm(w - cv::Vec3d(2.5, -7.0, 1.25)), 0, 1e-12);
  // The window starts centred on the origin.
  EXPECT_TRUE(map.in_window(map.cell_of({0, 0})));
  EXPECT_FALSE(map.in_window(map.cell_of({25, 0})));
}

TEST(GlobalMapFrames, AnyUpVectorGivesARightHandedFrame) {
  for (const cv::Vec3d& up : {cv::Vec3d(0, -1, 0), cv::Vec3d(1, 0, 0), cv::Vec3d(1, 1, 1),
                              cv::Vec3d(0, 0, -2), cv::Vec3d(0.1, -0.3, 0.9)}) {
    GlobalMapParams p;
    p.up = up;
    p.ground_height_m = 0.7;
    GlobalMap map(p);
    const cv::Vec3d e1 = map.axis_e1(), e2 = map.axis_e2(), u = map.axis_up();
    EXPECT_NEAR(cv::norm(u - up / cv::norm(up)), 0, 1e-12);
    EXPECT_NEAR(e1.dot(e2), 0, 1e-12);
    EXPECT_NEAR(e1.dot(u), 0, 1e-12);
    EXPECT_NEAR(cv::norm(e1.cross(e2) - u), 0, 1e-12);
    const cv::Vec3d w(3.1, -2.2, 5.3);
    EXPECT_NEAR(cv::norm(map.to_world(map.to_plane(w), map.height_above_ground(w)) - w), 0, 1e-12);
  }
  GlobalMapParams p;
  p.up = {0, -1, 0};
  EXPECT_EQ(GlobalMap(p).axis_e1(), cv::Vec3d(1, 0, 0));
  p.up = {1, 0, 0};
  EXPECT_EQ(GlobalMap(p).axis_e1(), cv::Vec3d(0, 1, 0));
}

TEST(GlobalMapBadInput, ParamsThrowNamingTheParameter) {
  const std::vector<std::pair<std::function<void(GlobalMapParams&)>, std::string>> cases = {
      {[](GlobalMapParams& p) { p.cell_m = 0; }, "cell_m"},
      {[](GlobalMapParams& p) { p.window_m = 0.4; }, "window_m"},
      {[](GlobalMapParams& p) {
         p.up = {0, 0, 0};
       },
       "up"},
      {[](GlobalMapParams& p) { p.hist_bins = 33; }, "hist_bins"},
      {[](GlobalMapParams& p) { p.hist_max_m = p.hist_min_m; }, "hist_max_m"},
      {[](GlobalMapParams& p) { p.flight_band_max_m = 0.1; }, "flight_band_max_m"},
      {[](GlobalMapParams& p) { p.log_odds_hit = 0; }, "log_odds_hit"},
      {[](GlobalMapParams& p) { p.log_odds_miss = 0.1; }, "log_odds_miss"},
      {[](GlobalMapParams& p) { p.clamp_max = -1; }, "clamp_min"},
      {[](GlobalMapParams& p) { p.occupied_threshold = 9; }, "occupied_threshold"},
      {[](GlobalMapParams& p) { p.max_range_m = -1; }, "max_range_m"},
      {[](GlobalMapParams& p) { p.min_hit_points = 0; }, "min_hit_points"},
      {[](GlobalMapParams& p) { p.support_fraction = 2; }, "support_fraction"},
      {[](GlobalMapParams& p) { p.ground_height_m = NAN; }, "ground_height_m"},
  };
  for (const auto& [mutate, name] : cases) {
    GlobalMapParams p;
    mutate(p);
    try {
      GlobalMap m(p);
      ADD_FAILURE() << "no throw for " << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  GlobalMap map;
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = NAN;
  EXPECT_THROW(map.integrate({}, bad, 0.0), Error);
  EXPECT_THROW(map.integrate({}, Eigen::Isometry3d::Identity(), INFINITY), Error);
}

TEST(GlobalMapFusion, SurveyedPillarAndWallOccupyTheirFootprints) {
  Course course;
  course.cylinders.push_back({{0, 0}, 0.5, 2.5});
  course.boxes.push_back({{3, -2}, {3.3, 2}, 0, 1.8});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {1, 0}, 8, 12, stamp);
  // Every occupied cell lies within half a cell diagonal of an obstacle footprint.
  const testkit::OccupancyAudit a = testkit::audit(map, course, 0.3 * std::sqrt(0.5) + 1e-9);
  EXPECT_GT(a.near, 30);
  EXPECT_EQ(a.far, 0);
  // The pillar's boundary is covered: the cell of every boundary point is occupied.
  int covered = 0, total = 0;
  for (int k = 0; k < 360; ++k) {
    const double t = k * 3.14159265358979 / 180;
    const cv::Point cell = map.cell_of({0.5 * std::cos(t), 0.5 * std::sin(t)});
    ++total;
    covered += map.occupied(cell);
  }
  EXPECT_EQ(covered, total);
  // Heights: the pillar's top (2.5 m) is inside its cells' highest supported bin, or the bin
  // below it: the top bin [2.4, 2.7) holds 0.1 m of the pillar, seen from 8 m by fewer points
  // than the 20 % of the fullest bin a bin needs.
  const double h = map.robust_height(map.cell_of({0.45, 0.0}));
  EXPECT_GE(h, 2.5 - 0.3 - 1e-9);
  EXPECT_LE(h, 2.5 + 0.3 + 1e-9);
  const double hw = map.robust_height(map.cell_of({3.15, 0.0}));
  EXPECT_GE(hw, 1.8 - 1e-9);
  EXPECT_LE(hw, 1.8 + 0.3 + 1e-9);
  // Open ground is known, free, at ground height.
  const cv::Point g = map.cell_of({-3.0, 2.0});
  EXPECT_TRUE(map.known(g));
  EXPECT_FALSE(map.occupied(g));
  EXPECT_LT(map.occupancy_probability(g), 0.2);
  EXPECT_LE(map.robust_height(g), 0.31);
  EXPECT_NEAR(map.last_update(g), stamp - 0.1, 1.0);
  EXPECT_EQ(map.occupied_cells(), a.near);
}

TEST(GlobalMapFusion, LowBoxSurvivesRaysPassingAboveItButFadesWhenSeenThrough) {
  GlobalMap map;
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  const cv::Point box = map.cell_of({5.05, 0.0});
  const auto box_face = to_camera(face(5.01, -0.3, 0.3, 0.35, 0.85), pose);
  for (int i = 0; i < 5; ++i) map.integrate(box_face, pose, i);
  ASSERT_TRUE(map.occupied(box));
  // A wall behind, seen only above the box: the rays pass over the box's heights.
  const auto high_wall = to_camera(face(10.0, -1, 1, 1.6, 2.6), pose);
  for (int i = 0; i < 30; ++i) map.integrate(high_wall, pose, 10 + i);
  EXPECT_TRUE(map.occupied(box)) << "rays above a low obstacle must not erase it";
  EXPECT_DOUBLE_EQ(map.log_odds(box), map.params().clamp_max);
  const int low_bin_before = map.histogram(box)[3];
  // Ground behind the box seen through its heights: the box has gone; it fades.
  const auto ground_behind = to_camera(ground(9.5, 10.5, -0.3, 0.3), pose);
  int frames = 0;
  while (map.occupied(box) && frames < 50) map.integrate(ground_behind, pose, 100 + frames++);
  EXPECT_GE(frames, 2) << "one frame of free space must not erase a confirmed obstacle";
  EXPECT_LE(frames, 10);
  // Its band evidence decayed with it, also in the bin never seen through ([0.3, 0.6) m).
  const std::vector<int> hist = map.histogram(box);
  EXPECT_LT(hist[4], 3);
  EXPECT_LT(hist[3], low_bin_before / 8);
}

TEST(GlobalMapFusion, PillarThatMovesAwayFadesWithinAFewFrames) {
  Course with, without;
  without.boxes.push_back({{12, -6}, {12.3, 6}, 0, 3.0});
  with = without;
  with.cylinders.push_back({{6, 0}, 0.4, 2.5});
  GlobalMap map;
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0, 0.1);
  for (int i = 0; i < 10; ++i) map.integrate(render_points(with, pose), pose, i);
  const cv::Point pillar = map.cell_of({5.7, 0.0});
  ASSERT_TRUE(map.occupied(pillar));
  const auto after = render_points(without, pose);
  int frames = 0;
  while (map.occupied(pillar) && frames < 50) map.integrate(after, pose, 20 + frames++);
  EXPECT_GE(frames, 2);
  EXPECT_LE(frames, 10);
  // Nothing of the pillar is left, the wall stays.
  const testkit::OccupancyAudit a = testkit::audit(map, without, 0.3);
  EXPECT_EQ(a.far, 0);
  EXPECT_GT(a.near, 20);
}

TEST(GlobalMapFusion, StaticCameraDoesNotGrowTheMap) {
  Course course;
  course.cylinders.push_back({{4, 1}, 0.5, 2.0});
  course.cylinders.push_back({{7, -2}, 0.4, 3.0});
  course.boxes.push_back({{10, -5}, {10.3, 5}, 0, 2.5});
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.4}, 0.0, 0.15);
  const auto pts = render_points(course, pose);
  GlobalMap map;
  int occ10 = 0, known10 = 0;
  for (int i = 0; i < 300; ++i) {
    map.integrate(pts, pose, i * 0.05);
    if (i == 9) {
      occ10 = map.occupied_cells();
      known10 = map.known_cells();
    }
  }
  EXPECT_GT(occ10, 20);
  EXPECT_EQ(map.occupied_cells(), occ10);
  EXPECT_EQ(map.known_cells(), known10);
  // With depth noise (1 % of the depth, as stereo gives) the occupied count stays within 5 %
  // over the last two thirds.
  GlobalMap noisy;
  cv::RNG rng(7);
  int lo = 1 << 30, hi = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<cv::Vec3f> q = pts;
    for (cv::Vec3f& p : q) p *= static_cast<float>(1.0 + rng.gaussian(0.01));
    noisy.integrate(q, pose, i * 0.05);
    if (i >= 100) {
      lo = std::min(lo, noisy.occupied_cells());
      hi = std::max(hi, noisy.occupied_cells());
    }
  }
  EXPECT_GT(lo, 20);
  EXPECT_LE(hi - lo, 0.05 * hi) << lo << " .. " << hi;
}

// Mismatched points on the vehicle itself are wiped by its footprint; obstacles beyond the
// radius stay.
TEST(GlobalMapFusion, FootprintClearingFreesOnlyTheVehicleDisc) {
  Course course;
  course.cylinders.push_back({{0.1, 0.1}, 0.15, 2.0});  // "on" the vehicle at (0, 0)
  course.cylinders.push_back({{3, 1.5}, 0.3, 2.0});
  GlobalMap map;
  const Eigen::Isometry3d pose = look_pose({-2, 0, 1.5}, 0.0, 0.2);
  for (int i = 0; i < 3; ++i) map.integrate(render_points(course, pose), pose, i);
  const cv::Point own = map.cell_of({0.05, 0.05});
  ASSERT_TRUE(map.occupied(own));
  const int occupied = map.occupied_cells();
  map.clear_footprint({0.05, 0.05, 1.5}, 0.3, 5.0);
  EXPECT_FALSE(map.occupied(own));
  EXPECT_TRUE(map.known(own));
  EXPECT_DOUBLE_EQ(map.log_odds(own), map.params().clamp_min);
  EXPECT_DOUBLE_EQ(map.last_update(own), 5.0);
  EXPECT_LT(map.occupied_cells(), occupied);
  // The other pillar keeps its cells, and cells whose centre is beyond the radius keep their
  // evidence.
  const testkit::OccupancyAudit a = testkit::audit(map, course, 0.3);
  EXPECT_GT(a.near, 2);
  EXPECT_EQ(a.far, 0);
  for (int dj = -3; dj <= 3; ++dj)
    for (int di = -3; di <= 3; ++di) {
      const cv::Point c(own.x + di, own.y + dj);
      const cv::Vec2d m = map.cell_center(c);
      if (std::hypot(m[0] - 0.05, m[1] - 0.05) > 0.3 && (di || dj)) {
        EXPECT_NE(map.last_update(c), 5.0) << di << "," << dj;
      }
    }
  EXPECT_THROW(map.clear_footprint({0, 0, 0}, -1, 0), Error);
  EXPECT_THROW(map.clear_footprint({NAN, 0, 0}, 0.3, 0), Error);
  EXPECT_THROW(map.clear_footprint({0, 0, 0}, 0.3, INFINITY), Error);
}

TEST(GlobalMapFusion, PointsBeyondMaxRangeOnlyClear) {
  Course course;
  course.boxes.push_back({{12, -4}, {12.3, 4}, 0, 3.0});
  GlobalMapParams p;
  p.max_range_m = 10;
  GlobalMap map(p);
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  const auto pts = render_points(course, pose);
  for (int i = 0; i < 3; ++i) map.integrate(pts, pose, i);
  EXPECT_FALSE(map.occupied(map.cell_of({12.1, 0})));
  EXPECT_FALSE(map.known(map.cell_of({12.1, 0})));
  EXPECT_TRUE(map.known(map.cell_of({8.0, 0})));  // the wall rays clear up to 10 m
  EXPECT_FALSE(map.occupied(map.cell_of({8.0, 0})));
  EXPECT_EQ(map.occupied_cells(), 0);
}

TEST(GlobalMapWindow, RecenterKeepsTheOverlapAndDropsTheRest) {
  Course course;
  course.cylinders.push_back({{-12, 0}, 0.5, 2.0});
  course.cylinders.push_back({{2, 0}, 0.5, 2.0});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {-5, 0}, 5, 12, stamp);
  const cv::Point west = map.cell_of({-11.55, 0}), east = map.cell_of({1.55, 0});
  ASSERT_TRUE(map.occupied(west));
  ASSERT_TRUE(map.occupied(east));
  map.recenter({12, 0, 0});  // window now spans x in about [-8, 32]: west pillar leaves
  EXPECT_FALSE(map.in_window(west));
  EXPECT_FALSE(map.known(west));
  EXPECT_TRUE(map.occupied(east));
  map.recenter({-5, 0, 0});  // back: the dropped cells stay forgotten
  EXPECT_TRUE(map.in_window(west));
  EXPECT_FALSE(map.known(west));
  EXPECT_TRUE(map.occupied(east));
  map.recenter({500, 500, 0});  // a jump beyond the window forgets everything
  EXPECT_EQ(map.known_cells(), 0);
}

TEST(GlobalMapWindow, MemoryStaysFlatOverA2kmFlight) {
  Course course;
  course.cylinders.push_back({{6, 1.5}, 0.5, 2.0});
  course.cylinders.push_back({{9, -2}, 0.5, 2.5});
  course.boxes.push_back({{13, -6}, {13.3, 6}, 0, 2.5});
  testkit::RenderCamera cam;
  cam.step = 4;
  const Eigen::Isometry3d first = look_pose({0, 0, 1.5}, 0.0, 0.1);
  const auto pts = render_points(course, first, cam);  // the same view all along the flight
  GlobalMap map;
  std::size_t mem200 = 0;
  int known200 = 0;
  const int n = map.window_cells();
  for (int i = 1; i <= 2000; ++i) {
    Eigen::Isometry3d pose = first;
    pose.translation().x() = i * 1.0;                  // 1 m per frame, 2 km in all
    pose.translation().y() = 20 * std::sin(i * 0.01);  // and some weaving
    map.integrate(pts, pose, i * 0.1);
    if (i == 200) {
      mem200 = map.memory_bytes();
      known200 = map.known_cells();
    }
  }
  EXPECT_LE(map.memory_bytes(), mem200 * 1.1);
  EXPECT_GE(map.memory_bytes(), mem200 * 0.9);
  EXPECT_LE(map.known_cells(), n * n);
  EXPECT_NEAR(map.known_cells(), known200, 0.25 * known200);
  EXPECT_FALSE(map.known(map.cell_of({6, 1.5})));
  EXPECT_GT(map.occupied_cells(), 0);
}

}  // namespace
}  // namespace uav
