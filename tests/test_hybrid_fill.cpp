// The hybrid matcher's low-texture segment fill on a constructed pair: a flat board behind a
// flat pole of almost the same shade, in front of a textured wall.
#include <gtest/gtest.h>

#include "stereo/hybrid_fill.hpp"
#include "support/test_support.hpp"
#include "uav/sad_disparity.hpp"

namespace uav::stereo {
namespace {

// Disparities and extents (left image) of the scene's three surfaces.
constexpr int kWallD = 8, kBoardD = 20, kPoleD = 32;
const cv::Rect kBoard(100, 40, 120, 120);  // flat, grey 120
const cv::Rect kPole(150, 0, 30, 200);     // flat, grey 128: 8 levels brighter, in front

struct Pair {
  cv::Mat left, right;
};

// Renders both views back to front; the wall's texture is fixed to the wall (seeded noise).
Pair board_behind_pole() {
  const cv::Size size(320, 200);
  cv::Mat wall(size.height, size.width + kWallD, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(wall, cv::RNG::UNIFORM, 30, 220);
  Pair p;
  for (int view = 0; view < 2; ++view) {
    const int shift = view == 0 ? 0 : 1;  // right view: a surface at disparity d moves by -d
    cv::Mat img(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const cv::Point pole(x + shift * kPoleD, y), board(x + shift * kBoardD, y);
        if (kPole.contains(pole))
          img.at<uchar>(y, x) = 128;
        else if (kBoard.contains(board))
          img.at<uchar>(y, x) = 120;
        else
          img.at<uchar>(y, x) = wall.at<uchar>(y, x + shift * kWallD);
      }
    cv::Mat noise(size, CV_16SC1);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1.5);
    cv::Mat sum;
    cv::add(img, noise, sum, cv::noArray(), CV_16SC1);
    sum.convertTo(view == 0 ? p.left : p.right, CV_8UC1);
  }
  return p;
}

// Share of the pixels of `area` whose disparity is within 1 px of `d`.
double share_at(const cv::Mat& disparity16, const cv::Rect& area, int d) {
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x)
      n += std::abs(disparity16.at<short>(y, x) - d * 16) <= 16;
  return double(n) / area.area();
}

cv::Mat filled(const Pair& p, int step_threshold) {
  Runtime& rt = testkit::fallback_runtime();
  cv::Mat d;
  SadParams sp;
  sad_disparity(rt, p.left, p.right, d, sp);
  SegmentFillParams fp;
  fp.focal_px = 300;
  fp.step_threshold = step_threshold;
  fill_low_texture_segments(rt, d, p.left, p.right, {}, sp.min_disparity, sp.num_disparities, fp);
  return d;
}

// The pole where it covers the board, and the board left of the pole (insets keep clear of
// the edges, where SAD's own answer stays).
const cv::Rect kPoleOverBoard(156, 50, 18, 100), kBoardLeft(106, 50, 38, 100);

TEST(HybridFillFallback, StepCutKeepsTheBoardBehindThePoleOffThePolesPlane) {
  const Pair p = board_behind_pole();
  const cv::Mat cut = filled(p, 2), uncut = filled(p, 0);
  // The step between board and pole is too weak for the flatness test: without the cut they
  // are one segment, and the board takes the pole's plane (a phantom at the pole's distance).
  EXPECT_GE(share_at(uncut, kBoardLeft, kPoleD), 0.5);
  // Cut, the pole keeps its plane and the board does not take it.
  EXPECT_GE(share_at(cut, kPoleOverBoard, kPoleD), 0.9);
  EXPECT_LE(share_at(cut, kBoardLeft, kPoleD), 0.05);
}

}  // namespace
}  // namespace uav::stereo
