// fly_gap_course: render -> detect -> map -> plan -> step, then the analytic score.
#include "support/course_flight.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "uav/global_map.hpp"
#include "uav/ground_height.hpp"
#include "uav/planner.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::testkit {

namespace {

cv::Mat jpeg_round_trip(const cv::Mat& img, int quality) {
  std::vector<uchar> bytes;
  cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
}

// The point nearest to `goal` whose footprint distance is >= clearance (the goal itself when it
// has it): rings of 2 cm up to 2 m, 360 directions each.
cv::Point2d clear_goal(const Course& course, cv::Point2d goal, double clearance) {
  if (course.footprint_distance(goal) >= clearance) return goal;
  for (int ring = 1; ring <= 100; ++ring)
    for (int i = 0; i < 360; ++i) {
      const double a = i * CV_PI / 180, r = 0.02 * ring;
      const cv::Point2d p = goal + cv::Point2d(std::cos(a), std::sin(a)) * r;
      if (course.footprint_distance(p) >= clearance) return p;
    }
  return goal;
}

// Centres (x, z) of the map's occupied cells >= 0.6 m from every true footprint and the wall.
std::vector<cv::Point2d> phantom_cells(const GlobalMap& map, const Course& truth, double wall_z) {
  std::vector<cv::Point2d> out;
  for (const OccupiedCell& o : occupied_cells(map)) {
    const cv::Point2d p = o.centre;
    if (truth.footprint_distance(p) >= 0.6 && wall_z - p.y >= 0.6) out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<OccupiedCell> occupied_cells(const GlobalMap& map) {
  std::vector<OccupiedCell> out;
  const cv::Point o = map.window_origin();
  for (int r = 0; r < map.window_cells(); ++r)
    for (int c = 0; c < map.window_cells(); ++c) {
      const cv::Point cell(o.x + c, o.y + r);
      if (!map.occupied(cell)) continue;
      const cv::Vec3d w = map.to_world(map.cell_center(cell), 1.0);
      out.push_back({cell, cv::Point2d(w[0], w[2])});
    }
  return out;
}

Course plane_course(const synth::SynthScene& scene) {
  Course c;
  for (const synth::Obstacle& o : scene.obstacles) {
    const double x = o.base.x(), z = o.base.z();
    if (o.kind == synth::ObstacleKind::Pole) {
      c.cylinders.push_back({{x, z}, 0.5 * o.width, o.height});
    } else if (o.kind == synth::ObstacleKind::Box && o.yaw == 0) {
      c.boxes.push_back({{x - 0.5 * o.width, z - 0.5 * o.depth},
                         {x + 0.5 * o.width, z + 0.5 * o.depth},
                         0,
                         o.height});
    } else {
      throw std::invalid_argument("plane_course: only boxes of yaw 0 and poles");
    }
  }
  return c;
}

CourseFlight fly_gap_course(Runtime& rt, unsigned seed, const CourseFlightOptions& o) {
  synth::CourseOptions co;
  co.layout = synth::CourseLayout::GapRow;
  co.frames = 20;  // the row's front lies 2 m past where those frames would end: 4.85 m ahead
  co.fps = 10;
  co.low_texture_fraction = o.low_texture_fraction;
  synth::RenderOptions ro;
  ro.noise_sigma = 1.0;
  ro.supersample = 1;  // one ray per pixel: the render is most of a frame's time
  ro.noise_seed = seed;
  synth::SynthCamera cam = synth::SynthCamera::make(o.size, o.focal, 0.12);
  const synth::FlightSequence seq(seed, cam, co, ro);
  CourseFlight out;
  out.seed = seed;
  out.phantom_near_m = std::numeric_limits<double>::infinity();
  out.truth = plane_course(seq.scene());
  out.goal = {seq.goal().x(), seq.goal().z()};

  StereoObstacleDetector det(rt, synth::rectified_calibration(cam), StereoParams{});
  const cv::Vec3d up(0, -1, 0);  // synth world: y down
  GroundHeightFilter ground;
  std::unique_ptr<GlobalMap> map;
  PlannerParams pp;
  pp.clip_goal_to_window = true;
  PathPlanner planner(pp);
  const cv::Vec3d goal(seq.goal().x(), 0, seq.goal().z());
  cv::Vec3d pos(0, 0, 0);
  double yaw = 0;  // turns +z towards +x
  out.track.push_back({0, 0, 0});
  for (int k = 0; k < o.max_frames && !out.arrived; ++k) {
    ++out.frames;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    cam.pose = pose;
    const synth::SynthStereo st = synth::render_stereo(seq.scene(), cam, ro);
    const cv::Mat left =
        o.jpeg_quality > 0 ? jpeg_round_trip(st.left.image, o.jpeg_quality) : st.left.image;
    const cv::Mat right =
        o.jpeg_quality > 0 ? jpeg_round_trip(st.right.image, o.jpeg_quality) : st.right.image;
    const StereoResult r = det.detect(left, right);
    if (r.ground) ground.add(pos.dot(up) - r.ground->d);
    if (!map && ground.value()) {
      GlobalMapParams gp = stereo_map_params(
          det.disparity_sigma_px(), det.rig().fx * det.rig().baseline, det.point_spacing_rad());
      gp.up = up;
      gp.ground_height_m = *ground.value();
      if (o.tune_map) o.tune_map(gp);
      map = std::make_unique<GlobalMap>(gp);
    } else if (map && r.ground) {
      map->set_ground_height(*ground.value());
    }
    if (!map) continue;
    const std::vector<cv::Vec3f> pts(r.points.begin(), r.points.end());
    if (o.inspect_map) o.inspect_map(*map, k, pos, false);
    map->integrate(pts, pose, 0.1 * k);
    map->clear_footprint(pos, pp.uav_radius_m, 0.1 * k);
    for (const cv::Point2d& p : phantom_cells(*map, out.truth, seq.scene().wall_z))
      out.phantom_near_m = std::min(out.phantom_near_m, cv::norm(p - cv::Point2d(pos[0], pos[2])));
    const PlanResult plan = planner.plan(*map, pos, goal);
    if (o.inspect_map) o.inspect_map(*map, k, pos, true);
    out.last_reason = plan.reason;
    if (!plan.found || plan.waypoints.size() < 2) continue;  // hover and look again
    out.goal_exact = plan.goal_reached_exactly;
    const cv::Vec3d d = plan.waypoints[1] - pos;
    const double len = std::hypot(d[0], d[2]);
    const bool last_leg = plan.waypoints.size() == 2;
    if (len > 1e-9) {
      pos += d * (std::min(o.step_m, len) / len);
      yaw = std::atan2(d[0], d[2]);
    }
    out.track.push_back({pos[0], pos[2], 0});
    out.arrived = last_leg && len <= o.step_m && !plan.goal_clipped;
  }
  out.phantom_track_m = std::numeric_limits<double>::infinity();
  if (map) {
    const std::vector<cv::Point2d> phantoms = phantom_cells(*map, out.truth, seq.scene().wall_z);
    out.occupied_cells = map->occupied_cells();
    out.phantom_cells = static_cast<int>(phantoms.size());
    for (const cv::Point2d& p : phantoms)
      for (const cv::Vec3d& t : out.track)
        out.phantom_track_m = std::min(out.phantom_track_m, cv::norm(p - cv::Point2d(t[0], t[1])));
  }
  for (std::size_t k = 1; k < out.track.size(); ++k)
    out.length_m += cv::norm(out.track[k] - out.track[k - 1]);
  out.clearance_m = out.truth.polyline_distance(out.track, 0.01);
  out.shortest_m = shortest_path_with_clearance(
      out.truth, {0, 0}, clear_goal(out.truth, out.goal, o.clearance_m), o.clearance_m);
  return out;
}

}  // namespace uav::testkit
