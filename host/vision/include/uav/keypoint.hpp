// Keypoint and Features: what the feature detectors (SIFT, MOPS) return.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace uav {

/// One detected feature, in the pixel frame of the detector's input image (x right, y down,
/// origin at the centre of the top-left pixel, as cv::KeyPoint).
struct Keypoint {
  float x = 0, y = 0;  ///< position, input-image pixels
  float size = 0;      ///< diameter of the meaningful neighbourhood, input-image pixels
  float angle = 0;     ///< orientation in degrees [0, 360), atan2(gy, gx) with y down
                       ///< (clockwise on screen, as cv::KeyPoint)
  float response = 0;  ///< detector strength (SIFT: |DoG| at the extremum on [0, 1]
                       ///< images; MOPS: harmonic-mean corner strength)
  int octave = 0;      ///< pyramid octave / level the feature was found in (0 = finest
                       ///< at the input's resolution; SIFT with upsampling uses -1 for the
                       ///< doubled octave)
};

/// Keypoints and their descriptors: row i of `descriptors` (N x D, CV_32F) describes
/// keypoints[i]. An image without features gives N = 0 and an empty 0 x D matrix.
struct Features {
  std::vector<Keypoint> keypoints;
  cv::Mat descriptors;
};

}  // namespace uav
