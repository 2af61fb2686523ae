// The rays of a plane sweep placed at one depth and projected into PREV: the silhouette and
// interior sweeps do this at every one of their depths, so the rays are kept one array per
// axis and the pinhole projection runs several rays at a time.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/triangulation.hpp"

namespace uav::mono {

/// CUR rays (normalised, z = 1) turned into PREV's axes, R ray, one array per axis: a point
/// at depth z of CUR's camera is then z R ray + t in PREV's camera frame.
struct TurnedRays {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
};

/// R (rx, ry, 1) for each ray of `rays` (their z is taken as 1).
TurnedRays turned_rays(const std::vector<cv::Point3d>& rays, const cv::Matx33d& R);

/// PREV pixels of the rays at depth z: qx, qy (resized to the rays' count) = the projection by
/// `cam` (K, and D where not empty) of z R ray + t; (-1, -1) where that point lies less than
/// 5 cm in front of PREV's camera.
void project_at_depth(const TurnedRays& rays, double z, const cv::Vec3d& t,
                      const PinholeCamera& cam, std::vector<float>& qx, std::vector<float>& qy);

/// Offsets y step + x (into an image of `size`, `step` bytes a row) of the PREV pixels nearest
/// to the rays at depth z, (x, y) = floor(q + 0.5) of project_at_depth's q; -1 where that
/// pixel lies outside the image or the point less than 5 cm in front of PREV's camera.
void pixels_at_depth(const TurnedRays& rays, double z, const cv::Vec3d& t, const PinholeCamera& cam,
                     cv::Size size, int step, std::vector<int>& offset);

}  // namespace uav::mono
