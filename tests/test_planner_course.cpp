// PathPlanner on rendered courses: reaches the goal, keeps radius + margin from the true
// geometry, and is within 15 % of the shortest such path (analytic references).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "map_test_helpers.hpp"
#include "uav/planner.hpp"

namespace uav {
namespace {

using testkit::Box;
using testkit::Course;
using testkit::Cylinder;

constexpr double kNeed = 0.5;  // default radius 0.3 + margin 0.2

/// Found, from start to goal (horizontally) at the start's height, never closer than
/// kNeed to the true obstacles, within 15 % of `ref`; returns length / ref.
double check_path(const PlanResult& r, const Course& course, cv::Vec3d s, cv::Vec3d g, double ref) {
  EXPECT_TRUE(r.found) << r.reason;
  if (!r.found || r.waypoints.size() < 2) return 0;
  EXPECT_NEAR(cv::norm(r.waypoints.front() - s), 0, 1e-9);
  const cv::Vec3d end = r.waypoints.back();
  EXPECT_NEAR(std::hypot(end[0] - g[0], end[1] - g[1]), 0, 1e-9);
  for (const cv::Vec3d& w : r.waypoints) EXPECT_DOUBLE_EQ(w[2], s[2]);
  const double d = course.polyline_distance(r.waypoints, 0.005);
  EXPECT_GE(d, kNeed) << "path comes " << d << " m from an obstacle";
  EXPECT_LE(r.min_clearance_m, d + 1e-9);  // clearance to the map's squares <= to the truth
  EXPECT_GE(r.min_clearance_m, kNeed - 1e-9);
  EXPECT_GT(ref, 0);
  EXPECT_LE(r.length_m, 1.15 * ref) << "length " << r.length_m << " vs shortest " << ref;
  std::printf(
      "[ path ] %zu waypoints, length %.3f m, shortest %.3f m, ratio %.4f, clearance %.3f m\n",
      r.waypoints.size(), r.length_m, ref, r.length_m / ref, d);
  return r.length_m / ref;
}

TEST(PlannerCourse, AroundASinglePillar) {
  Course course;
  course.cylinders.push_back({{0, 0}, 0.5, 2.5});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 0}, 7, 12, stamp);
  const cv::Vec3d s(-7, 0.2, 1.5), g(7, -0.1, 1.5);
  const PlanResult r = plan_path(map, s, g);
  check_path(r, course, s, g,
             testkit::shortest_path_around_cylinders(course, {s[0], s[1]}, {g[0], g[1]}, kNeed));
  EXPECT_GE(r.waypoints.size(), 3u);
}

TEST(PlannerCourse, ThroughAGapInAWall) {
  Course course;
  const Box upper{{-0.15, 0.75}, {0.15, 8}, 0, 2.5}, lower{{-0.15, -8}, {0.15, -0.75}, 0, 2.5};
  course.boxes = {upper, lower};
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 0}, 4, 12, stamp);
  testkit::survey(map, course, {0, 0}, 9, 16, stamp);
  const cv::Vec3d s(-5, 3, 1.5), g(5, 3, 1.5);
  const PlanResult r = plan_path(map, s, g);
  check_path(r, course, s, g,
             testkit::shortest_path_around_convex(testkit::inflated_box(upper, kNeed), {s[0], s[1]},
                                                  {g[0], g[1]}));
}

TEST(PlannerCourse, AroundAWallWhoseGapIsTooNarrow) {
  Course course;
  const Box upper{{-0.15, 0.4}, {0.15, 6}, 0, 2.5}, lower{{-0.15, -6}, {0.15, -0.4}, 0, 2.5};
  course.boxes = {upper, lower};
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 0}, 4, 12, stamp);
  testkit::survey(map, course, {0, 0}, 9, 16, stamp);
  const cv::Vec3d s(-4, 2, 1.5), g(4, 2, 1.5);
  std::vector<cv::Point2d> both = testkit::inflated_box(upper, kNeed);
  for (const cv::Point2d& p : testkit::inflated_box(lower, kNeed)) both.push_back(p);
  const PlanResult r = plan_path(map, s, g);
  check_path(r, course, s, g,
             testkit::shortest_path_around_convex(both, {s[0], s[1]}, {g[0], g[1]}));
}

TEST(PlannerCourse, SlalomThroughPillars) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    cv::RNG rng(seed);
    Course course;
    while (course.cylinders.size() < 7) {
      const Cylinder c{
          {rng.uniform(-5.0, 5.0), rng.uniform(-2.5, 2.5)}, rng.uniform(0.25, 0.6), 2.5};
      bool apart = true;
      for (const Cylinder& o : course.cylinders)
        apart &= cv::norm(o.centre - c.centre) > o.radius + c.radius + 0.4;
      if (apart) course.cylinders.push_back(c);
    }
    GlobalMap map;
    double stamp = 0;
    testkit::survey(map, course, {0, 0}, 4, 12, stamp);
    testkit::survey(map, course, {0, 0}, 9, 16, stamp);
    const cv::Vec3d s(-9, rng.uniform(-1.0, 1.0), 1.5), g(9, rng.uniform(-1.0, 1.0), 1.5);
    const double ref =
        testkit::shortest_path_around_cylinders(course, {s[0], s[1]}, {g[0], g[1]}, kNeed);
    check_path(plan_path(map, s, g), course, s, g, ref);
  }
}

TEST(PlannerCourse, RiskWeightBuysClearanceWhereItIsCheap) {
  Course course;
  course.cylinders.push_back({{0, 0}, 0.5, 2.5});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 0}, 7, 12, stamp);
  const cv::Vec3d s(-6, 0.3, 1.5), g(6, 0.3, 1.5);
  PlannerParams tight;
  tight.risk_weight = 0;
  PlannerParams careful;
  careful.risk_weight = 4;
  careful.safe_clearance_m = 1.5;
  const PlanResult a = plan_path(map, s, g, tight), b = plan_path(map, s, g, careful);
  ASSERT_TRUE(a.found && b.found);
  EXPECT_GT(course.polyline_distance(b.waypoints), course.polyline_distance(a.waypoints) + 0.1);
  EXPECT_GE(course.polyline_distance(a.waypoints), kNeed);
  EXPECT_GT(b.length_m, a.length_m);
}

TEST(PlannerCourse, ForwardFlightReplansEveryFrameAndArrives) {
  Course course;
  course.cylinders = {{{4, 0.2}, 0.5, 2.5},
                      {{7, -1.5}, 0.4, 2.5},
                      {{8, 1.2}, 0.5, 2.5},
                      {{11, 0}, 0.6, 2.5},
                      {{14, -0.8}, 0.4, 2.5}};
  GlobalMap map;
  PathPlanner planner;
  const cv::Vec3d goal(18, 0, 1.5);
  cv::Vec3d pos(0, 0, 1.5);
  double yaw = 0;
  std::vector<cv::Vec3d> track{pos};
  int frames = 0;
  for (; frames < 120 && std::hypot(pos[0] - goal[0], pos[1] - goal[1]) > 0.3; ++frames) {
    const Eigen::Isometry3d pose = testkit::look_pose(pos, yaw, 0.1);
    map.integrate(testkit::render_points(course, pose), pose, frames * 0.1);
    const PlanResult r = planner.plan(map, pos, goal);
    ASSERT_TRUE(r.found) << "frame " << frames << ": " << r.reason;
    const cv::Vec3d next = r.waypoints[1];
    const cv::Vec3d step = next - pos;
    const double len = std::hypot(step[0], step[1]);
    pos += step * (std::min(0.4, len) / len);
    if (len > 1e-6) yaw = std::atan2(step[1], step[0]);
    track.push_back(pos);
  }
  EXPECT_LT(frames, 120) << "did not arrive";
  const double d = course.polyline_distance(track, 0.01);
  EXPECT_GE(d, kNeed) << "flown track comes " << d << " m from an obstacle";
  double flown = 0;
  for (std::size_t k = 1; k < track.size(); ++k) flown += cv::norm(track[k] - track[k - 1]);
  const double ref =
      testkit::shortest_path_around_cylinders(course, {0, 0}, {goal[0], goal[1]}, kNeed);
  std::printf("[ flight ] %d frames, flown %.2f m, shortest %.2f m, clearance %.3f m\n", frames,
              flown, ref, d);
  EXPECT_LE(flown, 1.25 * ref);
}

}  // namespace
}  // namespace uav
