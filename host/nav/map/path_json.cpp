// path_json: a PlanResult as path.json (contracts/path.schema.json).
#include <cmath>
#include <nlohmann/json.hpp>

#include "uav/planner.hpp"

namespace uav {

std::string path_json(const PlanResult& r, int indent) {
  auto vec = [](const cv::Vec3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  nlohmann::json j;
  j["found"] = r.found;
  if (!r.found || !r.goal_reached_exactly) j["reason"] = r.reason;
  j["start"] = vec(r.start);
  j["goal"] = vec(r.goal);
  j["waypoints"] = nlohmann::json::array();
  for (const cv::Vec3d& w : r.waypoints) j["waypoints"].push_back(vec(w));
  j["length_m"] = r.length_m;
  if (std::isfinite(r.min_clearance_m)) j["min_clearance_m"] = r.min_clearance_m;
  if (r.found) {
    j["cost"] = r.cost;
    j["goal_reached_exactly"] = r.goal_reached_exactly;
    j["path_end"] = vec(r.path_end);
  }
  if (r.start_escape) j["start_escape"] = true;
  if (r.goal_clipped) j["goal_clipped"] = true;
  return j.dump(indent);
}

}  // namespace uav
