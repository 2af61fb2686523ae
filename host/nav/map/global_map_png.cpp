// GlobalMap::to_png: top-down picture of the window with track, path, scale bar and legend.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "uav/error.hpp"
#include "uav/global_map.hpp"

namespace uav {

namespace {

constexpr int kLegendPx = 44;
const cv::Scalar kUnknown(40, 40, 40), kTrack(255, 140, 0), kPath(40, 220, 40),
    kText(235, 235, 235);

/// Blue (0) -> cyan -> green -> yellow -> red (1), BGR.
cv::Vec3b ramp(double x) {
  x = std::clamp(x, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * x - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * x - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * x - 1), 0.0, 1.0);
  return {static_cast<uchar>(255 * b), static_cast<uchar>(255 * g), static_cast<uchar>(255 * r)};
}

}  // namespace

cv::Mat GlobalMap::to_png(const PngOptions& o) const {
  if (o.pixels_per_cell < 1 || o.pixels_per_cell > 32)
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::to_png: pixels_per_cell must be 1..32");
  if (!(o.scale_bar_m >= 0) || !std::isfinite(o.scale_bar_m))
    throw Error(ErrorCode::InvalidArgument, "GlobalMap::to_png: scale_bar_m must be >= 0");
  const int ppc = o.pixels_per_cell, side = n_ * ppc;
  cv::Mat img(side + kLegendPx, side, CV_8UC3, cv::Scalar(20, 20, 20));
  const double band_top = params_.flight_band_max_m;
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c < n_; ++c) {
      const cv::Point cell(i0_ + c, j0_ + r);
      cv::Scalar colour = kUnknown;
      if (known(cell)) {
        const double h = robust_height(cell);
        if (occupied(cell)) {
          const double p = occupancy_probability(cell);
          const cv::Vec3b base = ramp(std::isnan(h) ? 0.5 : h / band_top);
          const double k = 0.55 + 0.45 * std::clamp((p - 0.5) / 0.5, 0.0, 1.0);
          colour = cv::Scalar(base[0] * k, base[1] * k, base[2] * k);
        } else {
          const double g = std::isnan(h) ? 95 : 110 + 80 * std::clamp(h / band_top, 0.0, 1.0);
          colour = cv::Scalar(g, g, g);
        }
      }
      const int y = (n_ - 1 - r) * ppc;  // e2 up
      cv::rectangle(img, cv::Rect(c * ppc, y, ppc, ppc), colour, cv::FILLED);
    }
  }
  auto to_px = [&](const cv::Vec3d& w) {
    const cv::Vec2d p = to_plane(w);
    const double u = p[0] / params_.cell_m - i0_, v = p[1] / params_.cell_m - j0_;
    return cv::Point2d(u * ppc, (n_ - v) * ppc);
  };
  auto polyline = [&](const std::vector<cv::Vec3d>& pts, const cv::Scalar& colour, int width) {
    std::vector<cv::Point> px;
    for (const cv::Vec3d& w : pts) {
      const cv::Point2d q = to_px(w);
      if (std::isfinite(q.x) && std::isfinite(q.y))
        px.emplace_back(cvRound(std::clamp(q.x, -1e5, 1e5)), cvRound(std::clamp(q.y, -1e5, 1e5)));
    }
    if (px.size() >= 2) cv::polylines(img, px, false, colour, width, cv::LINE_AA);
    return px;
  };
  const std::vector<cv::Point> track = polyline(o.track_world, kTrack, std::max(1, ppc / 3));
  if (!track.empty()) cv::circle(img, track.back(), std::max(3, ppc), kTrack, 2, cv::LINE_AA);
  const std::vector<cv::Point> path = polyline(o.path_world, kPath, std::max(2, ppc / 2));
  for (const cv::Point& q : path) cv::circle(img, q, std::max(2, ppc / 2), kPath, cv::FILLED);
  if (!path.empty())
    cv::drawMarker(img, path.back(), kPath, cv::MARKER_TILTED_CROSS, std::max(10, 3 * ppc), 2);

  // Legend strip: scale bar, then the colour key.
  const int y0 = side + 14;
  if (o.scale_bar_m > 0) {
    const int len = static_cast<int>(std::lround(o.scale_bar_m / params_.cell_m * ppc));
    cv::line(img, {8, y0}, {8 + len, y0}, kText, 2);
    cv::line(img, {8, y0 - 4}, {8, y0 + 4}, kText, 2);
    cv::line(img, {8 + len, y0 - 4}, {8 + len, y0 + 4}, kText, 2);
    char label[32];
    std::snprintf(label, sizeof label, "%g m", o.scale_bar_m);
    cv::putText(img, label, {12 + len, y0 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kText, 1,
                cv::LINE_AA);
  }
  int x = 8;
  const int y1 = side + 34;
  auto key = [&](const cv::Scalar& colour, const char* text) {
    cv::rectangle(img, cv::Rect(x, y1 - 9, 10, 10), colour, cv::FILLED);
    cv::putText(img, text, {x + 14, y1}, cv::FONT_HERSHEY_SIMPLEX, 0.38, kText, 1, cv::LINE_AA);
    x += 18 + 7 * static_cast<int>(std::char_traits<char>::length(text));
  };
  key(kUnknown + cv::Scalar(25, 25, 25), "unknown");
  key(cv::Scalar(130, 130, 130), "free");
  const cv::Vec3b lo = ramp(0.1), hi = ramp(0.9);
  key(cv::Scalar(lo[0], lo[1], lo[2]), "obstacle low");
  key(cv::Scalar(hi[0], hi[1], hi[2]), "band top");
  key(kTrack, "track");
  key(kPath, "path");
  return img;
}

}  // namespace uav
