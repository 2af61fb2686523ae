// Height grid: a 2-D grid on the ground plane whose cell height is robust to outliers.
#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "uav/stereo_detector.hpp"

namespace uav::stereo {

/// Cells of `cell_m` on the ground plane (x across, z forward; without a plane: the camera's
/// x-z plane with heights from the lowest points). A cell's height is the top of the highest
/// 10 cm histogram bin holding at least max(3, 10 %) of the cell's points, so stray points do
/// not raise it. risk = min(1, height / 1.5 m) * (1 - 0.8 * min(1, distance / max_range)).
/// A cell is occupied when its height exceeds 0.3 m.
GridSummary height_grid(const std::vector<cv::Point3f>& points, const std::optional<GroundPlane>& g,
                        double cell_m, double max_range_m);

}  // namespace uav::stereo
