// stereo_fan_depth / stereo_view_columns / obstacle_distance_from_stereo: a stereo result as
// the obstacle fan reads it.
#include "uav/stereo_fan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "stereo/speckles.hpp"
#include "uav/error.hpp"
#include "uav/sad_disparity.hpp"

namespace uav {

cv::Mat stereo_fan_depth(const StereoResult& r, const RectifiedStereo& rig) {
  if (r.depth.empty()) return r.depth;
  // Speckles of the disparity (x16): the result's own where it carries one (pixels of invalid
  // depth count as invalid), else the one the depth implies (a result made from depth).
  const bool own = !r.disparity16.empty() && r.disparity16.type() == CV_16SC1 &&
                   r.disparity16.size() == r.depth.size();
  const double fb16 = 16.0 * rig.fx * rig.baseline;
  cv::Mat d16(r.depth.size(), CV_16SC1);
  for (int v = 0; v < r.depth.rows; ++v) {
    const float* z = r.depth.ptr<float>(v);
    const short* given = own ? r.disparity16.ptr<short>(v) : nullptr;
    short* d = d16.ptr<short>(v);
    for (int u = 0; u < r.depth.cols; ++u) {
      if (!(z[u] > 0) || !std::isfinite(z[u]))
        d[u] = -16;
      else
        d[u] = given ? given[u] : cv::saturate_cast<short>(fb16 / z[u]);
    }
  }
  stereo::remove_speckles(d16, stereo::auto_speckle_px(r.depth.size()), -16);
  cv::Mat depth = r.depth.clone();
  depth.setTo(0.0f, d16 < 0);
  if (!r.ground_mask.empty() && r.ground_mask.size() == depth.size())
    depth.setTo(0.0f, r.ground_mask);
  return depth;
}

cv::Range stereo_view_columns(int w, const StereoParams& stereo) {
  if (stereo.matcher.kind != StereoMatcher::Sgm) return sad_valid_columns(w, stereo.matcher.sad);
  // Some disparity reaches x when 0 <= x - d <= W - 1 for a searched d.
  const int m = stereo.matcher.sgm.min_disparity;
  return cv::Range(std::clamp(m, 0, w),
                   std::clamp(w + m + stereo.matcher.sgm.num_disparities - 1, 0, w));
}

ObstacleDistance obstacle_distance_from_stereo(const StereoResult& r, const RectifiedStereo& rig,
                                               const StereoParams& stereo,
                                               ObstacleDistanceParams p) {
  if (r.ground) p.ground = r.ground;
  if (!r.rectified_right.empty()) {
    p.view_columns = stereo_view_columns(r.depth.cols, stereo);
    if (p.view_columns.empty())
      throw Error(ErrorCode::InvalidArgument,
                  "obstacle_distance_from_stereo: the matcher measures no column of a " +
                      std::to_string(r.depth.cols) + "-pixel-wide image");
  }
  return obstacle_distance_from_depth(stereo_fan_depth(r, rig), rig.fx, rig.fy, rig.cx, rig.cy, p);
}

}  // namespace uav
