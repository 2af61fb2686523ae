// Surfaces that straddle a band's far edge: a depth-continuous surface whose depths all lie
// near the edge is one obstacle read with noise on either side of it, and is judged whole.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::stereo {

/// The pixels of one surface label over the whole frame: their box and depths (any distance).
struct SurfaceDepths {
  int label = 0;
  cv::Rect box;           ///< bounding box of the label's pixels with depth
  std::vector<float> zs;  ///< their depths, m (any order)
};

/// The depths of each label of `labels` in `surfaces` (CV_32SC1, surface_labels) where
/// `depth` (CV_32FC1 m, 0 = invalid) is valid: one scan of the frame, out[i] for labels[i].
std::vector<SurfaceDepths> surface_depths(const cv::Mat& surfaces, const cv::Mat& depth,
                                          const std::vector<int>& labels);

/// What a surface's depths say about a band ending at `band_m`.
enum class EdgeVerdict {
  Apart,   ///< not a surface at the edge: its parts are judged on their own
  Inside,  ///< at the edge, median nearer than it: the whole surface is one obstacle
  Beyond,  ///< at the edge, median at or beyond it: none of it is in the band
};

/// A surface is at the edge when its 10th and 90th depth percentiles both lie within
/// `tolerance` (relative) of band_m, at least one of them on either side: a face whose depth
/// spread is the matcher's noise around the edge. It is then Inside or Beyond by its median.
/// `zs` is reordered.
EdgeVerdict edge_verdict(std::vector<float>& zs, double band_m, double tolerance);

}  // namespace uav::stereo
