// StereoResult -> JSON, following ../shared/contracts/stereo-result.schema.json.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "uav/stereo_output.hpp"

namespace uav {

namespace {

using nlohmann::json;

json box(const cv::Rect& r) {
  return json::array({r.x, r.y, r.width, r.height});
}

double finite_or_zero(double v) {
  return std::isfinite(v) ? v : 0.0;
}

}  // namespace

std::string stereo_result_json(const StereoResult& r, const StereoParams& p, int indent) {
  json j;
  j["backend"] = r.backend;
  j["image_size"] = {r.image_size.width, r.image_size.height};
  j["pixel_frame"] = "rectified_left";
  j["timing_ms"] = {{"rectify", r.timing.rectify},   {"disparity", r.timing.disparity},
                    {"ground", r.timing.ground},     {"obstacles", r.timing.obstacles},
                    {"feasible", r.timing.feasible}, {"reconstruct", r.timing.reconstruct},
                    {"total", r.timing.total}};
  const DisparityRange& dr = r.disparity_range;
  const int ndisp = dr.num_disparities > 0 ? dr.num_disparities : p.matcher.sad.num_disparities;
  j["disparity"] = {{"num_disparities", ndisp},
                    {"block_size", p.matcher.kind == StereoMatcher::Sgm ? p.matcher.sgm.census_width
                                                                        : p.matcher.sad.block_size},
                    {"valid_fraction", r.valid_fraction}};
  if (!r.matcher.empty()) j["disparity"]["matcher"] = r.matcher;
  j["disparity_range"] = {{"min_disparity", dr.min_disparity},
                          {"num_disparities", ndisp},
                          {"min_range_m", finite_or_zero(dr.min_range_m)}};
  if (r.ground)
    j["ground_plane"] = {
        {"normal", {r.ground->normal[0], r.ground->normal[1], r.ground->normal[2]}},
        {"d", r.ground->d},
        {"inliers", r.ground->inliers},
        {"camera_height_m", r.ground->d},
        // Angle between the plane's normal and the camera's -y (the camera's tilt to it).
        {"tilt_deg",
         std::acos(std::clamp(-r.ground->normal[1] / cv::norm(r.ground->normal), -1.0, 1.0)) * 180 /
             CV_PI},
        {"source", r.ground_source}};
  else
    j["ground_plane"] = nullptr;
  j["ground_source"] = r.ground_source.empty() ? json(nullptr) : json(r.ground_source);
  j["uav"] = {{"diameter_m", p.vehicle.diameter_m}, {"margin_m", p.vehicle.margin_m}};
  j["bands"] = json::array();
  for (const auto& b : r.bands) {
    json jb;
    jb["max_distance_m"] = b.max_distance_m;
    jb["min_area_px"] = b.min_area_px;
    jb["obstacles"] = json::array();
    for (const auto& o : b.obstacles)
      jb["obstacles"].push_back(
          {{"id", o.id},
           {"bbox_px", box(o.bbox_px)},
           {"area_px", o.area_px},
           {"min_distance_m", o.min_distance_m},
           {"median_distance_m", o.median_distance_m},
           {"centroid_m", {o.centroid_m[0], o.centroid_m[1], o.centroid_m[2]}},
           {"size_m", {o.size_m[0], o.size_m[1]}}});
    jb["feasible"] = json::array();
    for (const auto& f : b.feasible)
      jb["feasible"].push_back({{"bbox_px", box(f.bbox_px)},
                                {"center_px", {f.center_px.x, f.center_px.y}},
                                {"direction_deg", {f.direction_deg[0], f.direction_deg[1]}},
                                {"size_m", {f.size_m[0], f.size_m[1]}},
                                {"clearance_px", f.clearance_px}});
    if (b.steer_deg)
      jb["steer_deg"] = {(*b.steer_deg)[0], (*b.steer_deg)[1]};
    else
      jb["steer_deg"] = nullptr;
    jb["blocked"] = b.blocked;
    j["bands"].push_back(jb);
  }
  j["grid"] = {
      {"cell_m", r.grid.cell_m},
      {"origin_m", {finite_or_zero(r.grid.origin_m[0]), finite_or_zero(r.grid.origin_m[1])}},
      {"size", {r.grid.size.width, r.grid.size.height}},
      {"occupied_cells", r.grid.occupied_cells}};
  return j.dump(indent);
}

}  // namespace uav
