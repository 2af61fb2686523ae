// next_waypoint: the path's carrot kept inside a free image region or steered into one.
#include <gtest/gtest.h>

#include <cmath>

#include "support/synthetic_course.hpp"
#include "uav/error.hpp"
#include "uav/next_waypoint.hpp"

namespace uav {
namespace {

const cv::Matx33d kK(200, 0, 160, 0, 200, 120, 0, 0, 1);

Eigen::Vector2d project(const Eigen::Isometry3d& pose, const cv::Vec3d& w) {
  const Eigen::Vector3d p = pose.inverse() * Eigen::Vector3d(w[0], w[1], w[2]);
  return {200 * p.x() / p.z() + 160, 200 * p.y() / p.z() + 120};
}

class PlannerNextWaypoint : public ::testing::Test {
 protected:
  Eigen::Isometry3d pose_ = testkit::look_pose({0, 0, 1.5}, 0.0);  // looking along +x
  std::vector<cv::Vec3d> path_{{0, 0, 1.5}, {10, 0, 1.5}};
};

TEST_F(PlannerNextWaypoint, KeepsTheCarrotInsideAFreeRegion) {
  const std::vector<FreeImageRegion> regions{{{120, 80, 80, 80}, {160, 120}, 4.5}};
  const NextWaypoint w = next_waypoint(path_, pose_, kK, regions);
  EXPECT_EQ(w.status, WaypointStatus::InFreeRegion);
  EXPECT_EQ(w.region, 0);
  EXPECT_NEAR(cv::norm(w.waypoint_world - cv::Vec3d(2, 0, 1.5)), 0, 1e-9);
  EXPECT_EQ(w.waypoint_world, w.carrot_world);
  EXPECT_STREQ(to_string(w.status), "in_free_region");
}

TEST_F(PlannerNextWaypoint, SteersToTheClosestFreeDirectionAtTheBandDistance) {
  // Straight ahead is blocked; free regions left (u ~ 60) and far right (u ~ 300).
  const std::vector<FreeImageRegion> regions{{{20, 60, 80, 120}, {60, 120}, 2.0},
                                             {{270, 60, 50, 120}, {300, 100}, 2.0}};
  NextWaypointParams p;
  p.lookahead_m = 3.0;
  const NextWaypoint w = next_waypoint(path_, pose_, kK, regions, p);
  EXPECT_EQ(w.status, WaypointStatus::Redirected);
  EXPECT_EQ(w.region, 0);
  const Eigen::Vector2d px = project(pose_, w.waypoint_world);
  EXPECT_NEAR(px.x(), 60, 1e-6);
  EXPECT_NEAR(px.y(), 120, 1e-6);
  EXPECT_NEAR(w.waypoint_world[0], 2.0, 1e-9);  // depth = the band distance (carrot at 3 m)
  EXPECT_NEAR(w.turn_deg, std::atan(100.0 / 200.0) * 180 / 3.14159265358979, 1e-6);
}

TEST_F(PlannerNextWaypoint, RegionsNotFreeFarEnoughDoNotCount) {
  // The carrot (3 m) sits in a region free only to 2 m, and in one free to 4.5 m further off.
  const std::vector<FreeImageRegion> regions{{{120, 80, 80, 80}, {160, 120}, 2.0},
                                             {{0, 0, 60, 60}, {30, 30}, 4.5}};
  NextWaypointParams p;
  p.lookahead_m = 3.0;
  const NextWaypoint w = next_waypoint(path_, pose_, kK, regions, p);
  EXPECT_EQ(w.status, WaypointStatus::Redirected);
  EXPECT_EQ(w.region, 1);
  // Beyond every region's distance, the farthest regions are the evidence there is.
  p.lookahead_m = 8.0;
  EXPECT_EQ(next_waypoint(path_, pose_, kK, {regions[0]}, p).status, WaypointStatus::InFreeRegion);
}

TEST_F(PlannerNextWaypoint, CarrotFollowsThePathFromTheNearestPoint) {
  const std::vector<cv::Vec3d> bent{{-5, 0, 1.5}, {1, 0, 1.5}, {1, 6, 1.5}};
  NextWaypointParams p;
  p.lookahead_m = 2.0;
  const Eigen::Isometry3d pose = testkit::look_at({0, 0.1, 1.5}, {1, 1, 1.5});
  const NextWaypoint w = next_waypoint(bent, pose, kK, {{{0, 0, 320, 240}, {160, 120}, 4.5}}, p);
  EXPECT_NEAR(cv::norm(w.carrot_world - cv::Vec3d(1, 1, 1.5)), 0, 1e-9);
  EXPECT_EQ(w.status, WaypointStatus::InFreeRegion);
}

TEST_F(PlannerNextWaypoint, BehindTheCameraOrNothingFree) {
  const Eigen::Isometry3d back = testkit::look_pose({0, 0, 1.5}, 3.14159265358979);
  EXPECT_EQ(next_waypoint(path_, back, kK, {{{0, 0, 320, 240}, {160, 120}, 4.5}}).status,
            WaypointStatus::OutOfView);
  const NextWaypoint none = next_waypoint(path_, pose_, kK, {});
  EXPECT_EQ(none.status, WaypointStatus::NoFreeRegion);
  EXPECT_NEAR(cv::norm(none.waypoint_world - cv::Vec3d(0, 0, 1.5)), 0, 1e-9);  // hold
}

TEST_F(PlannerNextWaypoint, BadInputThrows) {
  EXPECT_THROW(next_waypoint({}, pose_, kK, {}), Error);
  EXPECT_THROW(next_waypoint(path_, pose_, cv::Matx33d::zeros(), {}), Error);
  EXPECT_THROW(next_waypoint(path_, pose_, kK, {{{0, 0, 10, 10}, {5, 5}, 0.0}}), Error);
  NextWaypointParams p;
  p.lookahead_m = 0;
  EXPECT_THROW(next_waypoint(path_, pose_, kK, {}, p), Error);
}

}  // namespace
}  // namespace uav
