// PathPlanner units: exact clearance transform, straight and unknown-space paths, the reasons
// for no path, path.json and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>

#include "map/box_clearance.hpp"
#include "map_test_helpers.hpp"
#include "uav/error.hpp"
#include "uav/planner.hpp"

namespace uav {
namespace {

using testkit::Course;

/// Brute force: distance (cells) from each centre to the union of obstacle squares.
cv::Mat brute_clearance(const cv::Mat& mask) {
  cv::Mat d(mask.size(), CV_32FC1, cv::Scalar(map_detail::kFarCells));
  for (int r = 0; r < mask.rows; ++r)
    for (int c = 0; c < mask.cols; ++c) {
      double best = 1e300;
      for (int y = 0; y < mask.rows; ++y)
        for (int x = 0; x < mask.cols; ++x)
          if (mask.at<uchar>(y, x))
            best = std::min(best, map_detail::point_square_dist2(c + 0.5, r + 0.5, x, y));
      if (best < 1e300) d.at<float>(r, c) = static_cast<float>(std::sqrt(best));
    }
  return d;
}

TEST(PlannerClearance, BoxDistanceTransformIsExact) {
  map_detail::DistanceScratch scratch;
  cv::RNG rng(3);
  for (const cv::Size& s : {cv::Size(1, 1), cv::Size(7, 5), cv::Size(40, 33), cv::Size(3, 50)}) {
    for (double density : {0.0, 0.01, 0.1, 0.5}) {
      cv::Mat mask(s, CV_8UC1);
      for (int r = 0; r < s.height; ++r)
        for (int c = 0; c < s.width; ++c)
          mask.at<uchar>(r, c) = rng.uniform(0.0, 1.0) < density ? 255 : 0;
      cv::Mat d;
      map_detail::box_distance_transform(mask, d, scratch);  // reused: sizes grow and shrink
      const cv::Mat ref = brute_clearance(mask);
      for (int r = 0; r < s.height; ++r)
        for (int c = 0; c < s.width; ++c)
          ASSERT_NEAR(d.at<float>(r, c), ref.at<float>(r, c),
                      1e-5 * std::max(1.0f, ref.at<float>(r, c)))
              << s << " density " << density << " at " << c << "," << r;
    }
  }
  // Hand cases: next to a square 0.5, diagonal sqrt(0.5), two cells away 1.5.
  cv::Mat one = cv::Mat::zeros(5, 5, CV_8UC1);
  one.at<uchar>(2, 2) = 1;
  cv::Mat d;
  map_detail::box_distance_transform(one, d, scratch);
  EXPECT_FLOAT_EQ(d.at<float>(2, 2), 0.0f);
  EXPECT_FLOAT_EQ(d.at<float>(2, 3), 0.5f);
  EXPECT_FLOAT_EQ(d.at<float>(3, 3), std::sqrt(0.5f));
  EXPECT_FLOAT_EQ(d.at<float>(2, 0), 1.5f);
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), std::sqrt(4.5f));
}

TEST(PlannerClearance, SegmentSquareDistance) {
  using map_detail::segment_square_dist2;
  EXPECT_DOUBLE_EQ(segment_square_dist2({-1, 0.5}, {3, 0.5}, 0, 0), 0.0);     // crosses
  EXPECT_DOUBLE_EQ(segment_square_dist2({-1, 2}, {3, 2}, 0, 0), 1.0);         // above
  EXPECT_DOUBLE_EQ(segment_square_dist2({2, 2}, {3, 3}, 0, 0), 2.0);          // corner
  EXPECT_NEAR(segment_square_dist2({0, 2}, {2, 0}, 0, 0), 0.0, 1e-12);        // touches corner
  EXPECT_NEAR(segment_square_dist2({0, 3}, {3, 0}, 0, 0), 0.5, 1e-12);        // diagonal gap
  EXPECT_DOUBLE_EQ(segment_square_dist2({0.5, 0.5}, {0.5, 0.5}, 0, 0), 0.0);  // point inside
}

TEST(PlannerClearance, PlannerFieldIsTheExactDistanceToOccupiedCells) {
  Course course;
  course.cylinders.push_back({{1, 2}, 0.6, 2.0});
  course.boxes.push_back({{-4, -1}, {-3.6, 4}, 0, 2.0});
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, course, {0, 1}, 7, 10, stamp);
  PathPlanner planner;
  planner.plan(map, {0, -4, 1.5}, {0, 6, 1.5});
  const cv::Mat ref = brute_clearance(map.occupied_mask());
  const cv::Mat& got = planner.clearance_m();
  ASSERT_EQ(got.size(), ref.size());
  for (int r = 0; r < ref.rows; r += 3)
    for (int c = 0; c < ref.cols; c += 3)
      ASSERT_NEAR(got.at<float>(r, c), ref.at<float>(r, c) * 0.3, 1e-4) << c << "," << r;
}

GlobalMap open_field() {
  GlobalMap map;
  double stamp = 0;
  testkit::survey(map, Course{}, {0, 0}, 4, 12, stamp);
  return map;
}

TEST(PlannerBasics, OpenFieldGivesTheStraightSegment) {
  const GlobalMap map = open_field();
  const PlanResult r = plan_path(map, {-3, -2, 1.5}, {4, 3, 1.0});
  ASSERT_TRUE(r.found) << r.reason;
  ASSERT_EQ(r.waypoints.size(), 2u);
  EXPECT_NEAR(cv::norm(r.waypoints[0] - cv::Vec3d(-3, -2, 1.5)), 0, 1e-9);
  EXPECT_NEAR(cv::norm(r.waypoints[1] - cv::Vec3d(4, 3, 1.5)), 0, 1e-9);  // at flight height
  EXPECT_NEAR(r.length_m, std::hypot(7, 5), 1e-9);
  EXPECT_NEAR(r.cost, r.length_m, 1e-6);
  EXPECT_EQ(r.expanded, 0);
  EXPECT_TRUE(std::isinf(r.min_clearance_m));
  PlannerParams p;
  p.flight_height_m = 2.0;
  const PlanResult h = plan_path(map, {-3, -2, 1.5}, {4, 3, 1.0}, p);
  for (const cv::Vec3d& w : h.waypoints) EXPECT_DOUBLE_EQ(w[2], 2.0);
}

TEST(PlannerBasics, UnknownSpaceIsPassableAtAHigherCost) {
  GlobalMap empty;
  PlannerParams p;
  const PlanResult r = plan_path(empty, {-5, 0, 1.5}, {5, 1, 1.5}, p);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_EQ(r.waypoints.size(), 2u);  // string pulling makes the A* chain straight
  EXPECT_NEAR(r.length_m, std::hypot(10, 1), 1e-9);
  EXPECT_NEAR(r.cost, r.length_m * (1 + p.unknown_penalty), 1e-4);
  EXPECT_GT(r.expanded, 0);
  p.unknown_passable = false;
  const PlanResult b = plan_path(empty, {-5, 0, 1.5}, {5, 1, 1.5}, p);
  EXPECT_FALSE(b.found);
  EXPECT_EQ(b.reason.rfind("start blocked", 0), 0u) << b.reason;
  // Known start and goal, unknown between: no path when unknown is not passable.
  GlobalMap two;
  double stamp = 0;
  testkit::RenderCamera near;
  near.max_range_m = 3;
  testkit::survey(two, Course{}, {-8, 0}, 1.5, 8, stamp, near);
  testkit::survey(two, Course{}, {8, 0}, 1.5, 8, stamp, near);
  two.recenter({0, 0, 0});
  const PlanResult u = plan_path(two, {-8, 0, 1.5}, {8, 0, 1.5}, p);
  EXPECT_FALSE(u.found);
  EXPECT_EQ(u.reason, "no path: goal unreachable");
}

class PlannerReasons : public ::testing::Test {
 protected:
  void SetUp() override {
    course_.cylinders.push_back({{0, 0}, 0.5, 2.5});
    // A closed room of walls around (8, 0).
    course_.boxes.push_back({{6, -2}, {10, -1.7}, 0, 2.5});
    course_.boxes.push_back({{6, 1.7}, {10, 2}, 0, 2.5});
    course_.boxes.push_back({{6, -2}, {6.3, 2}, 0, 2.5});
    course_.boxes.push_back({{9.7, -2}, {10, 2}, 0, 2.5});
    double stamp = 0;
    testkit::survey(map_, course_, {4, 0}, 8, 16, stamp);
  }
  PlanResult plan(cv::Vec3d s, cv::Vec3d g) { return plan_path(map_, s, g); }
  Course course_;
  GlobalMap map_;
};

TEST_F(PlannerReasons, GoalInsideAnObstacle) {
  // On the pillar's surface (its unseen interior is unknown, not an obstacle).
  const cv::Vec3d g(0.0, -0.45, 1.5);
  PlannerParams exact;
  exact.goal_tolerance_m = 0;
  const PlanResult r = plan_path(map_, {-5, 0, 1.5}, g, exact);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, "goal inside an obstacle");
  EXPECT_TRUE(r.waypoints.empty());
  // Tolerance 0.6 m: no point of the pillar's 0.5 m clearance ring is that close.
  PlannerParams short_reach;
  short_reach.goal_tolerance_m = 0.6;
  const PlanResult n = plan_path(map_, {-5, 0, 1.5}, g, short_reach);
  EXPECT_FALSE(n.found);
  EXPECT_EQ(n.reason, "goal inside an obstacle; no point within 0.60 m of it keeps 0.50 m")
      << n.reason;
}

// The default goal tolerance (1 m): the path ends at the nearest point that keeps the
// clearance, and says so.
TEST_F(PlannerReasons, BlockedGoalIsReplacedByTheNearestClearPoint) {
  for (const cv::Vec3d& g : {cv::Vec3d(0.0, -0.45, 1.5), cv::Vec3d(-0.85, 0, 1.5)}) {
    SCOPED_TRACE(g);
    const PlanResult r = plan({-5, 0, 1.5}, g);
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_FALSE(r.goal_reached_exactly);
    EXPECT_NE(r.reason.find("; planned to the nearest clear point, "), std::string::npos)
        << r.reason;
    const cv::Vec3d end = r.waypoints.back();
    EXPECT_EQ(r.path_end, end);
    const double off = std::hypot(end[0] - g[0], end[1] - g[1]);
    EXPECT_LE(off, 1.0);
    // The nearest clear point: the pillar's cells reach ~0.6 m from its centre, so the end lies
    // just outside 0.6 + 0.5 m of it, on the goal's side.
    const double from_axis = std::hypot(end[0], end[1]);
    EXPECT_GT(from_axis, 1.0);
    EXPECT_LT(from_axis, 1.35);
    EXPECT_GE(course_.polyline_distance(r.waypoints), 0.5);
    const nlohmann::json j = nlohmann::json::parse(path_json(r));
    EXPECT_FALSE(j.at("goal_reached_exactly").get<bool>());
    EXPECT_EQ(j.at("reason").get<std::string>(), r.reason);
    EXPECT_EQ(j.at("path_end").size(), 3u);
  }
  // A free goal is reached exactly.
  const PlanResult free = plan({-5, 0, 1.5}, {-2, 1, 1.5});
  ASSERT_TRUE(free.found);
  EXPECT_TRUE(free.goal_reached_exactly);
  EXPECT_TRUE(free.reason.empty());
  EXPECT_TRUE(nlohmann::json::parse(path_json(free)).at("goal_reached_exactly").get<bool>());
}

TEST_F(PlannerReasons, GoalTooCloseToAnObstacle) {
  PlannerParams exact;
  exact.goal_tolerance_m = 0;
  const PlanResult r = plan_path(map_, {-5, 0, 1.5}, {-0.85, 0, 1.5}, exact);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason.rfind("goal too close to an obstacle", 0), 0u) << r.reason;
}

TEST_F(PlannerReasons, StartBlocked) {
  const PlanResult r = plan({0.45, 0.0, 1.5}, {-5, 0, 1.5});
  EXPECT_EQ(r.reason, "start blocked: inside an obstacle");
  PlannerParams strict;
  strict.escape_start = false;
  const PlanResult c = plan_path(map_, {0.0, 0.8, 1.5}, {-5, 0, 1.5}, strict);
  EXPECT_EQ(c.reason.rfind("start blocked: clearance", 0), 0u) << c.reason;
}

TEST_F(PlannerReasons, StartInsideTheInflatedZoneEscapes) {
  const cv::Vec3d s(0.0, 0.8, 1.5);  // 0.3 m from the pillar, 0.2 m from its cells
  const PlanResult r = plan(s, {-5, 0, 1.5});
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_TRUE(r.start_escape);
  EXPECT_GT(r.min_clearance_m, 0.19);
  EXPECT_LT(r.min_clearance_m, 0.5);
  EXPECT_GE(course_.polyline_distance(r.waypoints),
            course_.footprint_distance({s[0], s[1]}) - 1e-6);
  // Past the first waypoint the path keeps radius + margin again.
  EXPECT_GE(course_.polyline_distance({r.waypoints.begin() + 1, r.waypoints.end()}), 0.5);
  EXPECT_NE(path_json(r).find("\"start_escape\": true"), std::string::npos);
}

TEST_F(PlannerReasons, OutsideTheWindow) {
  EXPECT_EQ(plan({-5, 0, 1.5}, {40, 0, 1.5}).reason, "goal outside the map window");
  EXPECT_EQ(plan({-40, 0, 1.5}, {-5, 0, 1.5}).reason, "start outside the map window");
}

TEST_F(PlannerReasons, FarGoalIsClippedToTheWindowWhenAsked) {
  PlannerParams p;
  p.clip_goal_to_window = true;
  const cv::Vec3d s(-5, 0.5, 1.5), g(-60, 0.5, 1.5);
  const PlanResult r = plan_path(map_, s, g, p);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_TRUE(r.goal_clipped);
  const cv::Vec3d end = r.waypoints.back();
  EXPECT_NEAR(end[1], 0.5, 1e-9);  // on the line to the goal
  EXPECT_TRUE(map_.in_window(map_.cell_of_world(end)));
  EXPECT_LT(end[0], -14.0);  // near the window's west edge (about x = -16)
  EXPECT_EQ(r.goal, g);
  EXPECT_NE(path_json(r).find("\"goal_clipped\": true"), std::string::npos);
}

// The reason names the walls: their cells' count and world box (the room spans x 6..10,
// y -2..2).
TEST_F(PlannerReasons, GoalInAClosedRoomIsUnreachable) {
  const PlanResult r = plan({-5, 0, 1.5}, {8, 0, 1.5});
  EXPECT_FALSE(r.found);
  EXPECT_GT(r.expanded, 100);
  const std::string head = "no path: goal unreachable; blocked by ";
  ASSERT_EQ(r.reason.rfind(head, 0), 0u) << r.reason;
  int cells = 0;
  double x0, y0, z0, x1, y1, z1;
  ASSERT_EQ(std::sscanf(r.reason.c_str() + head.size(),
                        "%d occupied cells between (%lf, %lf, %lf) and (%lf, %lf, %lf)", &cells,
                        &x0, &y0, &z0, &x1, &y1, &z1),
            7)
      << r.reason;
  EXPECT_GT(cells, 20);
  EXPECT_NEAR(x0, 6.0, 0.35);
  EXPECT_NEAR(x1, 10.0, 0.35);
  EXPECT_NEAR(y0, -2.0, 0.35);
  EXPECT_NEAR(y1, 2.0, 0.35);
  EXPECT_DOUBLE_EQ(z0, 1.5);
}

TEST(PlannerJson, FollowsThePathSchema) {
  const GlobalMap map = open_field();
  const PlanResult ok = plan_path(map, {-3, -2, 1.5}, {4, 3, 1.5});
  const nlohmann::json j = nlohmann::json::parse(path_json(ok));
  EXPECT_TRUE(j.at("found").get<bool>());
  ASSERT_TRUE(j.at("waypoints").is_array());
  for (const auto& w : j["waypoints"]) {
    ASSERT_TRUE(w.is_array());
    ASSERT_EQ(w.size(), 3u);
    for (const auto& v : w) EXPECT_TRUE(v.is_number());
  }
  EXPECT_EQ(j.at("start").size(), 3u);
  EXPECT_EQ(j.at("goal").size(), 3u);
  EXPECT_GE(j.at("length_m").get<double>(), 0.0);
  EXPECT_FALSE(j.contains("min_clearance_m"));  // no obstacle: infinite, left out
  EXPECT_FALSE(j.contains("reason"));
  const PlanResult bad = plan_path(map, {-3, -2, 1.5}, {60, 3, 1.5});
  const nlohmann::json k = nlohmann::json::parse(path_json(bad, -1));
  EXPECT_FALSE(k.at("found").get<bool>());
  EXPECT_EQ(k.at("reason").get<std::string>(), "goal outside the map window");
  EXPECT_TRUE(k.at("waypoints").empty());
}

TEST(PlannerBadInput, ParamsAndPointsThrow) {
  const std::vector<std::pair<std::function<void(PlannerParams&)>, std::string>> cases = {
      {[](PlannerParams& p) { p.uav_radius_m = 0; }, "uav_radius_m"},
      {[](PlannerParams& p) { p.margin_m = -1; }, "margin_m"},
      {[](PlannerParams& p) { p.safe_clearance_m = 0.1; }, "safe_clearance_m"},
      {[](PlannerParams& p) { p.risk_weight = -1; }, "risk_weight"},
      {[](PlannerParams& p) { p.unknown_penalty = NAN; }, "unknown_penalty"},
      {[](PlannerParams& p) { p.flight_height_m = INFINITY; }, "flight_height_m"},
      {[](PlannerParams& p) { p.goal_tolerance_m = -0.5; }, "goal_tolerance_m"},
  };
  for (const auto& [mutate, name] : cases) {
    PlannerParams p;
    mutate(p);
    try {
      PathPlanner planner(p);
      ADD_FAILURE() << "no throw for " << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  GlobalMap map;
  PathPlanner planner;
  EXPECT_THROW(planner.plan(map, {NAN, 0, 0}, {1, 1, 1}), Error);
}

}  // namespace
}  // namespace uav
