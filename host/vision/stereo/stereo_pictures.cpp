// Pictures of a stereo result: the overlay and the top-down height grid.
#include <opencv2/imgproc.hpp>

#include "uav/stereo_output.hpp"

namespace uav {

namespace {

// Band colours (BGR), nearest band first: red, orange, yellow, then grey.
cv::Scalar band_colour(std::size_t i) {
  static const cv::Scalar c[] = {{40, 40, 230}, {0, 140, 255}, {0, 220, 240}};
  return i < 3 ? c[i] : cv::Scalar(180, 180, 180);
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  int base = 0;
  const cv::Size s = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
  at.x = std::clamp(at.x, 0, std::max(0, img.cols - s.width - 2));
  at.y = std::clamp(at.y, s.height + 2, img.rows - 2);
  cv::rectangle(img, {at.x - 1, at.y - s.height - 2}, {at.x + s.width + 1, at.y + base - 1},
                cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat stereo_overlay(const StereoResult& r) {
  cv::Mat base = r.rectified_left;
  if (base.empty()) {
    // No picture given (depth/disparity input): shade by depth instead.
    cv::Mat z;
    r.depth.convertTo(z, CV_8U, 25.0);
    base = z;
  }
  cv::Mat img;
  cv::cvtColor(base, img, cv::COLOR_GRAY2BGR);
  // Ground tinted blue.
  cv::Mat tint(img.size(), CV_8UC3, cv::Scalar(160, 80, 0));
  cv::Mat blended;
  cv::addWeighted(img, 0.7, tint, 0.3, 0, blended);
  blended.copyTo(img, r.ground_mask);
  // Farthest band first so nearer obstacles are drawn on top.
  for (std::size_t b = r.bands.size(); b-- > 0;) {
    const auto& band = r.bands[b];
    for (const auto& o : band.obstacles) {
      cv::rectangle(img, o.bbox_px, band_colour(b), 2);
      char text[64];
      std::snprintf(text, sizeof text, "#%d %.1fm", o.id, o.median_distance_m);
      label(img, text, {o.bbox_px.x + 2, o.bbox_px.y + 14}, band_colour(b));
    }
  }
  // Feasible regions of the nearest band: green centres sized by clearance; steering arrow.
  if (!r.bands.empty()) {
    const auto& near = r.bands.front();
    for (const auto& f : near.feasible) {
      cv::rectangle(img, f.bbox_px, cv::Scalar(60, 200, 60), 1);
      cv::circle(img, f.center_px, std::max(3, int(f.clearance_px)), cv::Scalar(60, 220, 60), 1,
                 cv::LINE_AA);
      cv::drawMarker(img, f.center_px, cv::Scalar(60, 255, 60), cv::MARKER_CROSS, 10, 2);
    }
  }
  // Legend.
  int y = 16;
  for (std::size_t b = 0; b < r.bands.size(); ++b, y += 16) {
    char text[96];
    std::snprintf(text, sizeof text, "< %.1f m: %zu obstacle(s)%s", r.bands[b].max_distance_m,
                  r.bands[b].obstacles.size(), r.bands[b].blocked ? ", BLOCKED" : "");
    label(img, text, {4, y}, band_colour(b));
  }
  label(img, "green: feasible (nearest band)", {4, y}, cv::Scalar(60, 220, 60));
  label(img, "blue: ground", {4, y + 16}, cv::Scalar(230, 160, 60));
  if (!r.bands.empty() && r.bands.front().steer_deg) {
    const auto s = *r.bands.front().steer_deg;
    char text[64];
    std::snprintf(text, sizeof text, "steer az %.1f el %.1f deg", s[0], s[1]);
    label(img, text, {4, y + 32}, cv::Scalar(60, 255, 60));
  }
  return img;
}

cv::Mat grid_picture(const GridSummary& g) {
  constexpr int kPx = 12;  // pixels per cell
  const int w = std::max(1, g.size.width) * kPx, h = std::max(1, g.size.height) * kPx;
  cv::Mat img(h + 20, w, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::Mat heights(std::max(1, g.size.height), std::max(1, g.size.width), CV_8UC1, cv::Scalar(0));
  for (int iz = 0; iz < g.size.height; ++iz)
    for (int ix = 0; ix < g.size.width; ++ix) {
      const float hgt = g.height_m.at<float>(iz, ix);
      if (std::isnan(hgt)) continue;
      heights.at<uchar>(iz, ix) = cv::saturate_cast<uchar>(40 + hgt * 80);
    }
  cv::Mat colour;
  cv::applyColorMap(heights, colour, cv::COLORMAP_TURBO);
  for (int iz = 0; iz < g.size.height; ++iz)
    for (int ix = 0; ix < g.size.width; ++ix) {
      const float hgt = g.height_m.at<float>(iz, ix);
      if (std::isnan(hgt)) continue;
      const cv::Vec3b c = colour.at<cv::Vec3b>(iz, ix);
      const float risk = g.risk.at<float>(iz, ix);
      const cv::Scalar s(c[0] * (0.5 + 0.5 * risk), c[1] * (0.5 + 0.5 * risk),
                         c[2] * (0.5 + 0.5 * risk));
      // z forward is up in the picture.
      const int py = h - (iz + 1) * kPx;
      cv::rectangle(img, {ix * kPx, py, kPx - 1, kPx - 1}, s, cv::FILLED);
    }
  // Camera position (x = 0, z = 0) and 1 m rings.
  const cv::Point cam(int(-g.origin_m[0] / g.cell_m * kPx),
                      int(h + g.origin_m[1] / g.cell_m * kPx));
  for (int m = 1; m <= 20; ++m)
    cv::circle(img, cam, int(m / g.cell_m * kPx), cv::Scalar(70, 70, 70), 1, cv::LINE_AA);
  cv::drawMarker(img, cam, cv::Scalar(255, 255, 255), cv::MARKER_TRIANGLE_UP, 14, 2);
  cv::putText(img, "top view, 1 m rings; colour = height, brightness = risk", {4, h + 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(220, 220, 220), 1, cv::LINE_AA);
  return img;
}

}  // namespace uav
