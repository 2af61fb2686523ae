// SIFT scale-space extrema: 26-neighbour candidates, 3-D quadratic refinement, contrast and
// edge tests (Lowe 2004, sections 3 and 4; the maths is in uav/sift.hpp).
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav::features {

/// A refined extremum of one octave, in that octave's pixels.
struct SiftCandidate {
  int octave;      ///< index into ScaleSpace::dogs (0 = the first, possibly doubled, octave)
  int layer;       ///< DoG / Gaussian level i, 1..s
  float x, y;      ///< refined position, octave pixels
  float sigma;     ///< sigma 2^((i + di) / s), octave pixels
  float response;  ///< |D(v^)| on the [0, 1] image scale
};

/// Thresholds and shape of the search, all in the units of sift.hpp.
struct SiftExtremaConfig {
  int intervals = 3;
  double sigma = 1.6;
  double contrast_threshold = 0.04;
  double edge_threshold = 10;
  double value_scale = 1;  ///< multiplies DoG values to bring them to the [0, 1] image scale
  int border = 5;          ///< candidates keep at least this many pixels from the border
};

/// Appends to `out` the refined extrema of DoG level `layer` (1..s) of `dogs` (one octave's
/// s + 2 DoG images, CV_32F, same size) whose rows lie in [row_begin, row_end), in row-major
/// order. Refinement may move a candidate to another row or level of the same octave.
void find_sift_extrema(const std::vector<cv::Mat>& dogs, int octave, int layer, int row_begin,
                       int row_end, const SiftExtremaConfig& c, std::vector<SiftCandidate>& out);

}  // namespace uav::features
