// MonoResult -> result.json, points.csv, points.ply, matches.png, overlay.png.
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "uav/formats.hpp"
#include "uav/image_io.hpp"
#include "uav/mono_output.hpp"

namespace uav {

namespace {

using nlohmann::json;

json branch(const BranchStats& s) {
  return {{"keypoints", {s.keypoints_prev, s.keypoints_cur}},
          {"matches", s.matches},
          {"points", s.points},
          {"time_ms", s.ms}};
}

cv::Mat bgr(const cv::Mat& g) {
  cv::Mat out;
  if (g.channels() == 1)
    cv::cvtColor(g, out, cv::COLOR_GRAY2BGR);
  else
    out = g.clone();
  return out;
}

cv::Mat overlay(const MonoResult& r, const cv::Mat& cur) {
  cv::Mat img = bgr(cur);
  for (const auto& p : r.points)
    cv::circle(img, p.pixel, 2, p.from_mops ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 160, 255),
               cv::FILLED);
  for (const auto& o : r.obstacles) {
    const cv::Scalar c =
        o.kind == ObstacleKind::Open ? cv::Scalar(255, 200, 0) : cv::Scalar(40, 40, 230);
    std::vector<cv::Point> poly(o.outline.begin(), o.outline.end());
    cv::polylines(img, poly, true, c, 2, cv::LINE_AA);
    char text[96];
    if (o.interior_distance_m)
      std::snprintf(text, sizeof text, "#%d %s DM %.1fm DS %.1fm", o.id, to_string(o.kind),
                    o.outline_distance_m, *o.interior_distance_m);
    else
      std::snprintf(text, sizeof text, "#%d %s DM %.1fm", o.id, to_string(o.kind),
                    o.outline_distance_m);
    cv::Point at(int(o.bbox_px.x), std::max(12, int(o.bbox_px.y) - 4));
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
  }
  cv::putText(img, "green: MOPS points, orange: SIFT points", {4, img.rows - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return img;
}

}  // namespace

std::string mono_result_json(const MonoResult& r, int indent) {
  json j;
  j["backend"] = r.backend;
  j["concurrent"] = r.concurrent;
  j["timing_ms"] = {{"mops", r.mops.ms},         {"sift", r.sift.ms},
                    {"merge", r.merge_ms},       {"total", r.total_ms},
                    {"mops_cpu", r.mops.cpu_ms}, {"sift_cpu", r.sift.cpu_ms}};
  j["mops"] = branch(r.mops);
  j["sift"] = branch(r.sift);
  j["frame"] = "cur";
  if (!r.note.empty()) j["note"] = r.note;
  j["obstacles"] = json::array();
  for (const auto& o : r.obstacles)
    j["obstacles"].push_back(
        {{"id", o.id},
         {"kind", to_string(o.kind)},
         {"bbox_px", {o.bbox_px.x, o.bbox_px.y, o.bbox_px.width, o.bbox_px.height}},
         {"outline_distance_m", o.outline_distance_m},
         {"interior_distance_m",
          o.interior_distance_m ? json(*o.interior_distance_m) : json(nullptr)},
         {"centroid_m", {o.centroid_m[0], o.centroid_m[1], o.centroid_m[2]}},
         {"size_m", {o.size_m[0], o.size_m[1], o.size_m[2]}},
         {"outline_points", o.outline_points},
         {"interior_points", o.interior_points},
         {"beside_points", o.beside_points},
         {"near_epipole_points", o.near_epipole_points},
         {"outline_from", o.silhouette ? "silhouette" : "mops"},
         {"interior_from", o.interior_from_sweep   ? "sweep"
                           : o.interior_distance_m ? "points"
                                                   : "none"}});
  return j.dump(indent);
}

cv::Mat matches_picture(const cv::Mat& a, const cv::Mat& b,
                        const std::vector<std::pair<cv::Point2f, cv::Point2f>>& green,
                        const std::vector<std::pair<cv::Point2f, cv::Point2f>>& orange) {
  cv::Mat ca = bgr(a), cb = bgr(b);
  cv::Mat img(std::max(ca.rows, cb.rows), ca.cols + cb.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  ca.copyTo(img(cv::Rect(0, 0, ca.cols, ca.rows)));
  cb.copyTo(img(cv::Rect(ca.cols, 0, cb.cols, cb.rows)));
  const cv::Point2f off(float(ca.cols), 0);
  for (const auto& m : green)
    cv::line(img, m.first, m.second + off, cv::Scalar(60, 220, 60), 1, cv::LINE_AA);
  for (const auto& m : orange)
    cv::line(img, m.first, m.second + off, cv::Scalar(0, 160, 255), 1, cv::LINE_AA);
  return img;
}

void write_mono_outputs(const std::string& dir, const MonoResult& r, const cv::Mat& prev,
                        const cv::Mat& cur) {
  const std::string d = dir + "/";
  std::ostringstream csv;
  csv << "source,u,v,x,y,z\n";
  std::vector<cv::Point3f> pts;
  std::vector<cv::Vec3b> colours;
  for (const auto& p : r.points) {
    csv << (p.from_mops ? "mops" : "sift") << "," << p.pixel.x << "," << p.pixel.y << ","
        << p.point.x << "," << p.point.y << "," << p.point.z << "\n";
    pts.emplace_back(float(p.point.x), float(p.point.y), float(p.point.z));
    colours.push_back(p.from_mops ? cv::Vec3b(60, 220, 60) : cv::Vec3b(0, 160, 255));  // BGR
  }
  write_file(d + "points.csv", csv.str());
  write_ply(d + "points.ply", pts, colours);
  write_image(d + "matches.png", matches_picture(prev, cur, r.mops_matches, r.sift_matches));
  write_image(d + "overlay.png", overlay(r, cur));
  write_file(d + "result.json", mono_result_json(r) + "\n");
}

}  // namespace uav
