// Goal tolerance points, reachability after a failed search and the blocking cells' area.
#include "map/goal_tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace uav::map_detail {

namespace {

constexpr unsigned char kClosed = 2;  // PathPlanner's A* node state

}  // namespace

std::vector<cv::Point2d> goal_candidates(const PlanGrid& grid, const PlanBuffers& b, cv::Point2d g,
                                         double tol, bool need_known) {
  const int n = grid.size();
  const double need = grid.need();
  const int steps = static_cast<int>(std::floor(tol * 4));
  std::vector<std::pair<double, cv::Point2d>> found;
  for (int j = -steps; j <= steps; ++j)
    for (int i = -steps; i <= steps; ++i) {
      const cv::Point2d p = g + cv::Point2d(0.25 * i, 0.25 * j);
      const double d = std::hypot(0.25 * i, 0.25 * j);
      if (d > tol || p.x < 0 || p.y < 0 || p.x >= n || p.y >= n) continue;
      const int c = static_cast<int>(p.x), r = static_cast<int>(p.y);
      if (grid.obstacle(r * n + c) || (need_known && !b.known.at<uchar>(r, c))) continue;
      if (grid.point_clearance(p, need) < need) continue;
      found.emplace_back(d, p);
    }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<cv::Point2d> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

bool reachable_from_searched(const PlanGrid& grid, const PlanBuffers& b, cv::Point2d e) {
  const int n = grid.size();
  const int ec = static_cast<int>(std::floor(e.x)), er = static_cast<int>(std::floor(e.y));
  for (int r = er - 1; r <= er + 1; ++r)
    for (int c = ec - 1; c <= ec + 1; ++c) {
      if (!grid.inside(c, r) || b.state[r * n + c] != kClosed) continue;
      if (grid.segment_clear(grid.node_pos(r * n + c), e)) return true;
    }
  return false;
}

BlockingCells blocking_cells(const PlanBuffers& b, cv::Point2d g, int reach) {
  const int n = b.obstacle.rows;
  cv::Mat closed(n, n, CV_8UC1), open(n, n, CV_8UC1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const bool cl = b.state[r * n + c] == kClosed;
      closed.at<uchar>(r, c) = cl ? 255 : 0;
      open.at<uchar>(r, c) = !cl && !b.obstacle.at<uchar>(r, c) ? 255 : 0;
    }
  // The goal's side: flood from its cell through open cells (its cell alone when closed).
  const cv::Point gc(static_cast<int>(std::floor(g.x)), static_cast<int>(std::floor(g.y)));
  cv::Mat side = cv::Mat::zeros(n + 2, n + 2, CV_8UC1);
  if (open.at<uchar>(gc)) {
    cv::floodFill(open, side, gc, 0, nullptr, 0, 0, 8 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
  } else {
    side.at<uchar>(gc.y + 1, gc.x + 1) = 255;
  }
  side = side(cv::Rect(1, 1, n, n)).clone();
  const cv::Mat k = cv::Mat::ones(2 * reach + 1, 2 * reach + 1, CV_8UC1);
  cv::dilate(closed, closed, k);
  cv::dilate(side, side, k);
  cv::Mat blocking = closed & side & b.obstacle;
  BlockingCells out;
  out.count = cv::countNonZero(blocking);
  if (out.count > 0) {
    std::vector<cv::Point> pts;
    cv::findNonZero(blocking, pts);
    out.box = cv::boundingRect(pts);
  }
  return out;
}

}  // namespace uav::map_detail
