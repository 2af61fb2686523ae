// Harris corner strength (three variants) and its 3x3 non-maximum suppression.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/runtime.hpp"

namespace uav {

/// Which corner strength harris_response computes.
enum class HarrisMode {
  Harris,        ///< det(M) - k trace(M)^2 of the Gaussian structure tensor
  HarmonicMean,  ///< det(M) / trace(M) (Brown, Szeliski & Winder's MOPS), 0 where trace is 0
  OpenCV,        ///< cv::cornerHarris: 3x3 Sobel, unnormalised block_size box, Harris formula
};

/// Harris parameters. Harris and HarmonicMean use sigma_d, sigma_i (and k for Harris); OpenCV
/// uses block_size, aperture and k.
struct HarrisParams {
  HarrisMode mode = HarrisMode::HarmonicMean;
  double sigma_d = 1.0;  ///< derivative (pre-smoothing) scale in pixels, (0, 100]
  double sigma_i = 1.5;  ///< integration scale in pixels, (0, 100]
  double k = 0.04;       ///< Harris constant, [0, 1]
  int block_size = 2;    ///< OpenCV mode: box side 1..31
  int aperture = 3;      ///< OpenCV mode: Sobel aperture; only 3 is supported
};

/// Corner strength of a CV_32FC1 image, CV_32FC1 out, same size.
///
/// Harris and HarmonicMean (border replicate at every stage):
///   L  = gaussian_blur(src, sigma_d)                    (kernel side gaussian_ksize(sigma_d))
///   Ix = 0.5 (L(x+1, y) - L(x-1, y)),  Iy = 0.5 (L(x, y+1) - L(x, y-1))   (central differences
///        of the smoothed image, not derivative-of-Gaussian kernels)
///   A, B, C = gaussian_blur(Ix^2, Ix Iy, Iy^2; sigma_i)
///   Harris:       R = (A C - B^2) - k (A + C)^2
///   HarmonicMean: R = (A C - B^2) / (A + C), and 0 where A + C = 0
/// OpenCV mode (border reflect-101, cv::cornerHarris's default BORDER_DEFAULT), s = 1/(4 b):
///   Dx = ((S(x+1,y-1) - S(x-1,y-1)) + 2 (S(x+1,y) - S(x-1,y)) + (S(x+1,y+1) - S(x-1,y+1))) s,
///   Dy likewise with x and y swapped (3x3 Sobel scaled as cv::cornerHarris scales it),
///   A, B, C = unnormalised b x b box sums of Dx^2, Dx Dy, Dy^2 over offsets -(b/2) .. b-1-b/2
///   (OpenCV's default anchor), rows first, then columns;  R = (A C - B^2) - k (A + C)^2.
///   Within 1e-4 relative (or 1e-4 of the response's range) of
///   cv::cornerHarris(src, dst, b, 3, k, BORDER_REFLECT_101 | BORDER_ISOLATED).
/// Single precision, the same order of arithmetic on both backends. An ROI is processed as an
/// image of its own. `dst` must not alias `src`.
/// Throws Error{InvalidArgument} for an empty image, another type, or a parameter out of range.
void harris_response(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const HarrisParams& p);

/// One corner: pixel column x, row y (pixel centres at integers) and its response.
struct Corner {
  float x, y, score;
};

/// 3x3 non-maximum suppression of a CV_32FC1 response. Pixel p = (x, y) is a corner when
///   R(p) > threshold,
///   R(p) >= R(q) for the neighbours q before p in raster order: (x-1,y-1) (x,y-1) (x+1,y-1)
///   (x-1,y), R(p) >  R(q) for the neighbours q after p:                   (x+1,y) (x-1,y+1)
///   (x,y+1) (x+1,y+1),
/// ignoring neighbours outside the image. Of two equal adjacent values the later one in raster
/// order wins: no two corners are 8-adjacent, a two-pixel plateau gives one corner, and any
/// plateau above the threshold gives its last pixel(s) in raster order (a flat image: its
/// bottom-right pixel).
/// Returned sorted by score descending, ties by y then x ascending (deterministic; the same on
/// both backends). Throws Error{InvalidArgument} for an empty or non-CV_32FC1 response or a
/// NaN threshold.
std::vector<Corner> harris_nms(Runtime& rt, const cv::Mat& response, float threshold);

}  // namespace uav
