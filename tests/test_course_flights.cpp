// Closed-loop flights through rendered gap courses (synth --course gap): a row of boxes with a
// gap under 2 m, a post behind it, the goal 1.5 m past the post, weak-texture faces, PNG and
// JPEG frames. Scored against the true obstacles: arrival (at the goal or the tolerance point
// the planner named), clearance >= 0.35 m and <= 1.15 x the shortest path with that
// clearance, on >= 9 of 10 courses; no track enters an obstacle.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/course_flight.hpp"
#include "support/test_support.hpp"

namespace uav {
namespace {

using testkit::CourseFlight;
using testkit::CourseFlightOptions;

TEST(GapCourse, RowWithANarrowGapAPostBehindAndTheGoalPastIt) {
  synth::CourseOptions co;
  co.layout = synth::CourseLayout::GapRow;
  co.frames = 20;
  co.fps = 10;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const synth::FlightSequence seq(seed, synth::SynthCamera::make({64, 48}, 45, 0.12), co);
    const testkit::Course c = testkit::plane_course(seq.scene());
    ASSERT_EQ(c.cylinders.size(), 1u);
    ASSERT_GE(c.boxes.size(), 6u);
    // The gap: the widest free run along the row's front line, |x| < 4.5.
    const double front = 1.5 * 19 / 10 + 2.0;
    double best = 0, run = 0, gap_centre = 0;
    for (double x = -4.5; x <= 4.5; x += 0.005) {
      bool blocked = false;
      for (const testkit::Box& b : c.boxes) blocked |= x >= b.min.x && x <= b.max.x;
      run = blocked ? 0 : run + 0.005;
      if (run > best) {
        best = run;
        gap_centre = x - 0.5 * run;
      }
      for (const testkit::Box& b : c.boxes) EXPECT_NEAR(b.min.y, front, 1e-9);
    }
    EXPECT_GT(best, 1.5);
    EXPECT_LT(best, 2.0);
    const testkit::Cylinder& post = c.cylinders.front();
    double row_back = 0;
    for (const testkit::Box& b : c.boxes) row_back = std::max(row_back, b.max.y);
    EXPECT_GE(post.centre.y - post.radius - row_back, 1.0 - 1e-9);
    EXPECT_LE(std::abs(post.centre.x - gap_centre), 0.7 + 0.01);
    EXPECT_NEAR(seq.goal().z(), post.centre.y + post.radius + 1.5, 1e-9);
    EXPECT_NEAR(seq.goal().x(), gap_centre, 0.01);
    EXPECT_EQ(seq.pose(19).p.x(), 0.0);  // straight towards the row
  }
}

void print(const CourseFlight& f, const char* variant) {
  std::printf(
      "[ course %u %s ] %s in %d frames: length %.2f m, shortest %.2f m (ratio %.3f), clearance "
      "%.3f m%s%s\n",
      f.seed, variant, f.arrived ? "arrived" : "did not arrive", f.frames, f.length_m, f.shortest_m,
      f.shortest_m > 0 ? f.length_m / f.shortest_m : 0.0, f.clearance_m,
      f.goal_exact ? "" : ", at the tolerance point: ", f.last_reason.c_str());
}

// Seeds 101-110 were never looked at while the map and planner were tuned (that used 1-5).
TEST(GapCourse, FlightsThroughTheGapOnNineOfTenUnseenCourses) {
  int passed = 0;
  for (unsigned seed = 101; seed <= 110; ++seed) {
    CourseFlightOptions o;
    o.jpeg_quality = seed <= 105 ? 0 : 70 + 10 * int(seed % 3);  // 106..110: q 80, 90, 70, ...
    const CourseFlight f = testkit::fly_gap_course(testkit::fallback_runtime(), seed, o);
    const std::string variant =
        o.jpeg_quality ? "320x240 jpeg q" + std::to_string(o.jpeg_quality) : "320x240 png";
    print(f, variant.c_str());
    EXPECT_GT(f.clearance_m, 0.0) << "seed " << seed << ": the track enters an obstacle";
    if (!f.goal_exact) {
      EXPECT_NE(f.last_reason.find("planned to the nearest clear point"), std::string::npos)
          << f.last_reason;
    }
    passed += f.passed(o.clearance_m);
  }
  EXPECT_GE(passed, 9);
}

}  // namespace
}  // namespace uav
