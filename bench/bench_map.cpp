// map_update_and_plan/320x240: one frame of a forward flight through a rendered course (points
// of a 320x240 view every 2nd pixel, as the stereo pipeline subsamples) integrated into a
// GlobalMap with a 40 m window, then a plan 18 m ahead. map_update/... and map_plan/... time
// the two halves. .../sensor_model: the same with the stereo sensor model (sigma_d 0.4 px,
// f B = 54 px m as a 640x480 rig at f 450, B 0.12: points spread over their cells, dropped past
// 4.5 m, 3 points and the hit area: stereo_map_params). Counters: points per frame, per-frame p50 /
// p95 in microseconds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "bench_support.hpp"
#include "support/synthetic_course.hpp"
#include "uav/global_map.hpp"
#include "uav/planner.hpp"

namespace uav::bench {
namespace {

struct Frame {
  Eigen::Isometry3d pose;
  std::vector<cv::Vec3f> points;
  cv::Vec3d position, goal;
};

/// 40 frames of a flight along +x through pillars and walls, flown by the planner itself
/// (0.5 m per frame along its path, camera looking along the flight direction).
const std::vector<Frame>& flight() {
  static const std::vector<Frame> frames = [] {
    testkit::Course course;
    const double pillars[][3] = {{5, 0.3, 0.5},  {8, -1.2, 0.4},  {9, 1.4, 0.5},  {12, -0.2, 0.6},
                                 {15, 1.0, 0.4}, {17, -1.5, 0.5}, {20, 1.8, 0.5}, {23, -2, 0.4},
                                 {26, 2.5, 0.5}, {29, -1, 0.6}};
    for (const auto& p : pillars) course.cylinders.push_back({{p[0], p[1]}, p[2], 2.5});
    course.boxes.push_back({{20, 1.0}, {20.3, 6}, 0, 3});
    course.boxes.push_back({{24, -6}, {24.3, -1.0}, 0, 3});
    std::vector<Frame> out;
    GlobalMap map;
    PathPlanner planner;
    cv::Vec3d pos(0, 0, 1.5);
    double yaw = 0;
    for (int k = 0; k < 40; ++k) {
      Frame f;
      f.position = pos;
      f.goal = {pos[0] + 18, 0, 1.5};
      f.pose = testkit::look_pose(pos, yaw, 0.1);
      f.points = testkit::render_points(course, f.pose);
      map.integrate(f.points, f.pose, 0.1 * k);
      const PlanResult r = planner.plan(map, f.position, f.goal);
      out.push_back(std::move(f));
      if (!r.found) continue;
      const cv::Vec3d step = r.waypoints[1] - pos;
      const double len = std::hypot(step[0], step[1]);
      if (len < 1e-6) continue;
      pos += step * (std::min(0.5, len) / len);
      yaw = std::atan2(step[1], step[0]);
    }
    return out;
  }();
  return frames;
}

void report(benchmark::State& state, std::vector<double>& us, std::size_t points, int found,
            int plans) {
  std::sort(us.begin(), us.end());
  state.counters["points"] = static_cast<double>(points);
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p95_us"] = us[us.size() * 95 / 100];
  if (plans > 0) state.counters["found"] = static_cast<double>(found) / plans;
  state.SetLabel("CPU, 40 m window, 0.3 m cells");
}

GlobalMapParams map_params(bool sensor_model) {
  const testkit::RenderCamera cam;  // the points' spacing: every step-th pixel at fx
  return sensor_model ? stereo_map_params(0.4, 54, cam.step / cam.fx) : GlobalMapParams{};
}

/// mode: 0 update + plan, 1 update only, 2 plan only (map filled by all frames first).
void run(benchmark::State& state, int mode, bool sensor_model = false) {
  const std::vector<Frame>& frames = flight();
  GlobalMap map(map_params(sensor_model));
  PathPlanner planner;
  std::size_t points = 0;
  for (const Frame& f : frames) points += f.points.size();
  if (mode == 2)
    for (std::size_t k = 0; k < frames.size(); ++k)
      map.integrate(frames[k].points, frames[k].pose, 0.1 * k);
  std::vector<double> us;
  int found = 0, plans = 0;
  std::size_t k = 0;
  double stamp = 100;
  const std::optional<CpuTimes> start = cpu_times();
  for (auto _ : state) {
    const Frame& f = frames[k++ % frames.size()];
    const auto t0 = std::chrono::steady_clock::now();
    if (mode != 2) map.integrate(f.points, f.pose, stamp += 0.05);
    if (mode != 1) {
      const PlanResult r = planner.plan(map, f.position, f.goal);
      found += r.found;
      ++plans;
      benchmark::DoNotOptimize(r.length_m);
    }
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  report(state, us, points / frames.size(), found, plans);
  report_steal(state, start);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("map_update_and_plan/320x240",
                               [](benchmark::State& s) { run(s, 0); })
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("map_update_and_plan/320x240/sensor_model",
                               [](benchmark::State& s) { run(s, 0, true); })
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("map_update/320x240", [](benchmark::State& s) { run(s, 1); })
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("map_plan/320x240", [](benchmark::State& s) { run(s, 2); })
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  return true;
}();

}  // namespace
}  // namespace uav::bench
