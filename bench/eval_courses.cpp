// uav_eval_courses: closed-loop flights through rendered gap courses (tests/support/
// course_flight.hpp) at 320x240 and 640x480, PNG and JPEG q70/80/90 frames, scored against the
// true obstacles: arrival, clearance >= 0.35 m, <= 1.15 x the shortest path with that
// clearance. Usage: uav_eval_courses [FIRST_SEED [COUNT [WIDTHS [Q ...]]]] (default 101 10
// 320,640 0 70 80 90: seeds the map and planner were not tuned on; WIDTHS: image widths at 4:3,
// comma-separated; Q: 0 = PNG, else the JPEG quality). UAV_EVAL_COURSE_MAP="k=v,..." changes the
// map's parameters (bench/map_variant.hpp). UAV_EVAL_COURSE_EXPLAIN=X,Y prints, every frame,
// what the map did to global cell (X, Y) (GlobalMap::describe); UAV_EVAL_COURSE_CELLS=1 prints
// every frame's occupied cells within 3 m of the vehicle.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "map_variant.hpp"
#include "support/course_flight.hpp"
#include "uav/runtime.hpp"

int main(int argc, char** argv) {
  using namespace uav;
  const unsigned first = argc > 1 ? unsigned(std::atoi(argv[1])) : 101u;
  const int count = argc > 2 ? std::atoi(argv[2]) : 10;
  if (count < 1) {
    std::fprintf(stderr, "uav_eval_courses: COUNT must be >= 1\n");
    return 2;
  }
  std::vector<int> widths = {320, 640};
  if (argc > 3) {
    widths.clear();
    std::stringstream list(argv[3]);
    for (std::string w; std::getline(list, w, ',');) widths.push_back(std::atoi(w.c_str()));
  }
  std::vector<int> qualities = {0, 70, 80, 90};
  if (argc > 4) qualities.clear();
  for (int i = 4; i < argc; ++i) qualities.push_back(std::atoi(argv[i]));
  for (const int w : widths)
    if (w < 16 || w % 4 != 0) {
      std::fprintf(stderr, "uav_eval_courses: WIDTHS must be multiples of 4, >= 16\n");
      return 2;
    }
  for (const int q : qualities)
    if (q < 0 || q > 100) {
      std::fprintf(stderr, "uav_eval_courses: Q must be in 0..100\n");
      return 2;
    }
  RuntimeOptions ro;
  ro.backend = Backend::Fallback;
  Runtime rt(ro);
  const char* explain = std::getenv("UAV_EVAL_COURSE_EXPLAIN");
  const bool list_cells = std::getenv("UAV_EVAL_COURSE_CELLS") != nullptr;
  cv::Point watched;
  const bool watch = explain && std::sscanf(explain, "%d,%d", &watched.x, &watched.y) == 2;
  // The cells are printed with their centres in the plane (synth x, z).
  std::function<void(GlobalMap&, int, const cv::Vec3d&, bool)> inspect =
      [&](GlobalMap& map, int frame, const cv::Vec3d& pos, bool after) {
        if (!after) {
          if (watch && !map.watching()) map.watch_cell(watched);
          return;
        }
        if (watch)
          std::printf("   frame %d: %s", frame, GlobalMap::describe(map.last_account()).c_str());
        if (!list_cells) return;
        std::printf("   frame %d at (%.2f %.2f): occupied", frame, pos[0], pos[2]);
        for (const testkit::OccupiedCell& o : testkit::occupied_cells(map))
          if (std::hypot(o.centre.x - pos[0], o.centre.y - pos[2]) <= 3.0)
            std::printf(" (%d,%d)@(%.2f %.2f)", o.cell.x, o.cell.y, o.centre.x, o.centre.y);
        std::printf("\n");
      };
  if (!watch && !list_cells) inspect = nullptr;
  std::printf("%-8s %-8s %5s %8s %7s %9s %8s %6s %5s %7s %7s %6s %s\n", "size", "frames", "seed",
              "arrived", "length", "shortest", "ratio", "clear", "cells", "phantom", "to_trk",
              "near", "end");
  for (const int quality : qualities)
    for (const int width : widths) {
      const cv::Size size(width, width * 3 / 4);
      testkit::CourseFlightOptions o;
      o.size = size;
      o.focal = 225.0 * size.width / 320;
      o.jpeg_quality = quality;
      if (const char* spec = std::getenv("UAV_EVAL_COURSE_MAP"))
        o.tune_map = [s = std::string(spec)](GlobalMapParams& gp) {
          bench::apply_map_variant(s, gp);
        };
      o.inspect_map = inspect;
      int passed = 0, crossed = 0;
      for (int k = 0; k < count; ++k) {
        const testkit::CourseFlight f = testkit::fly_gap_course(rt, first + unsigned(k), o);
        const std::string codec = quality ? "jpeg" + std::to_string(quality) : "png";
        std::printf("%-8s %-8s %5u %8s %7.2f %9.2f %8.3f %6.3f %5d %7d %7.2f %6.2f %s\n",
                    (std::to_string(size.width) + "x" + std::to_string(size.height)).c_str(),
                    codec.c_str(), f.seed, f.arrived ? "yes" : "no", f.length_m, f.shortest_m,
                    f.shortest_m > 0 ? f.length_m / f.shortest_m : 0.0, f.clearance_m,
                    f.occupied_cells, f.phantom_cells, f.phantom_track_m, f.phantom_near_m,
                    f.goal_exact ? "goal" : f.last_reason.c_str());
        if (std::getenv("UAV_EVAL_COURSE_TRACK")) {
          std::printf("   track:");
          for (const cv::Vec3d& t : f.track) std::printf(" (%.2f %.2f)", t[0], t[1]);
          std::printf("\n");
        }
        passed += f.passed(o.clearance_m);
        crossed += f.clearance_m <= 0;
      }
      std::printf("== %dx%d %s: %d of %d pass, %d cross an obstacle\n", size.width, size.height,
                  quality ? ("jpeg q" + std::to_string(quality)).c_str() : "png", passed, count,
                  crossed);
      std::fflush(stdout);
    }
  return 0;
}
