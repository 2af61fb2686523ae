// band_masks: OpenCL vs fallback parity, equality with the chain of single ops, a hand-computed
// scene, OpenCV's chain of calls, bad input.
#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgproc.hpp>

#include "support/synthetic_depth.hpp"
#include "support/test_support.hpp"
#include "uav/band_mask.hpp"
#include "uav/box_filter.hpp"
#include "uav/error.hpp"
#include "uav/morphology.hpp"
#include "uav/threshold.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::synthetic_depth;

const std::vector<float> kBands{2.0f, 4.5f};

BandMaskParams make(int mean_k, int thr, int erode_k, int dilate_k) {
  BandMaskParams p;
  p.mean_ksize = mean_k;
  p.mean_threshold = std::uint8_t(thr);
  p.erode_ksize = erode_k;
  p.dilate_ksize = dilate_k;
  return p;
}

// Window shapes are kernel build options (a cold PoCL build costs seconds), so the OpenCL grid
// keeps to three shapes: the default; box mean and erosion skipped with an even dilation; the
// largest box and dilation with an even erosion. The mean threshold (a run-time argument)
// varies within them, extremes included.
const std::vector<BandMaskParams>& opencl_grid() {
  static const std::vector<BandMaskParams> v{
      make(5, 128, 3, 3), make(5, 0, 3, 3),      make(5, 255, 3, 3),   make(1, 128, 1, 2),
      make(1, 1, 1, 2),   make(31, 255, 14, 15), make(31, 100, 14, 15)};
  return v;
}

// The fallback, cheap to run, also gets mixed odd / even and skipped stages.
const std::vector<BandMaskParams>& fallback_grid() {
  static const std::vector<BandMaskParams> v = [] {
    std::vector<BandMaskParams> g = opencl_grid();
    for (const auto& p : {make(3, 200, 5, 7), make(9, 77, 1, 6), make(5, 128, 3, 1),
                          make(11, 40, 8, 2), make(7, 1, 2, 4), make(1, 128, 1, 1)})
      g.push_back(p);
    return g;
  }();
  return v;
}

std::string describe(const BandMaskParams& p) {
  return "mean=" + std::to_string(p.mean_ksize) + " thr=" + std::to_string(p.mean_threshold) +
         " erode=" + std::to_string(p.erode_ksize) + " dilate=" + std::to_string(p.dilate_ksize);
}

std::vector<cv::Mat> run(Runtime& rt, const cv::Mat& depth, const std::vector<float>& bands,
                         const BandMaskParams& p) {
  std::vector<cv::Mat> masks;
  band_masks(rt, depth, bands, masks, p);
  return masks;
}

// The definition: threshold -> box_filter -> threshold -> erode -> dilate, op by op.
cv::Mat op_sequence(Runtime& rt, const cv::Mat& depth, float t, const BandMaskParams& p) {
  cv::Mat m0, m1, m2, m3, mask;
  ThresholdParams closer;
  closer.mode = ThresholdMode::ValidCloser;
  closer.thresh = t;
  threshold(rt, depth, m0, closer);
  box_filter(rt, m0, m1, BoxFilterParams{p.mean_ksize});
  ThresholdParams keep;
  keep.thresh = float(p.mean_threshold) - 0.5f;
  threshold(rt, m1, m2, keep);
  MorphParams erode, dilate;
  erode.op = MorphOp::Erode;
  erode.ksize = p.erode_ksize;
  dilate.op = MorphOp::Dilate;
  dilate.ksize = p.dilate_ksize;
  morphology(rt, m2, m3, erode);
  morphology(rt, m3, mask, dilate);
  return mask;
}

TEST(BandMaskOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes()) {
    cv::Mat depth = synthetic_depth(s, 31);
    for (const auto& p : opencl_grid()) {
      SCOPED_TRACE(s.name() + " " + describe(p));
      auto a = run(*cl, depth, kBands, p), b = run(fallback_runtime(), depth, kBands, p);
      ASSERT_EQ(a.size(), kBands.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(testkit::exact_mismatch(a[i], b[i]), "") << "band " << kBands[i];
    }
  }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

// More bands than one rows launch takes (8), including one below and one above every depth.
TEST(BandMaskOpenCL, ManyBandsParity) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const std::vector<float> bands{0.5f, 1.0f, 1.5f, 2.0f, 2.5f, 3.0f, 3.5f, 4.0f, 4.5f, 100.0f};
  cv::Mat depth = synthetic_depth({97, 61, true}, 5);
  auto a = run(*cl, depth, bands, BandMaskParams{}), b = run(fallback_runtime(), depth, bands, {});
  ASSERT_EQ(a.size(), bands.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(testkit::exact_mismatch(a[i], b[i]), "") << "band " << bands[i];
}

void expect_equals_op_sequence(Runtime& rt, const std::vector<BandMaskParams>& grid) {
  for (const auto& s : parity_sizes()) {
    cv::Mat depth = synthetic_depth(s, 7);
    for (const auto& p : grid) {
      SCOPED_TRACE(s.name() + " " + describe(p));
      auto masks = run(rt, depth, kBands, p);
      for (std::size_t i = 0; i < kBands.size(); ++i)
        EXPECT_EQ(testkit::exact_mismatch(masks[i], op_sequence(rt, depth, kBands[i], p)), "")
            << "band " << kBands[i];
    }
  }
}

TEST(BandMaskFallback, EqualsOpSequence) {
  expect_equals_op_sequence(fallback_runtime(), fallback_grid());
}

TEST(BandMaskOpenCL, EqualsOpSequence) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_equals_op_sequence(*cl, opencl_grid());
}

// A 20 x 20 box at 1.5 m on a 6 m background, with a one-pixel hole and a 2 x 2 speck at 1 m.
// Default cleaning, band 2 m: the 5 x 5 mean needs 13 of 25 in-band pixels, which a corner
// (9) and its two edge neighbours (12) lack; erode 3 then dilate 3 give back the rest of the
// box, so the mask is the box less three pixels at each corner. Hole filled, speck removed.
TEST(BandMaskFallback, HandComputedBox) {
  cv::Mat depth(40, 50, CV_32FC1, cv::Scalar(6.0f));
  depth(cv::Rect(10, 5, 20, 20)).setTo(1.5f);
  depth.at<float>(15, 20) = 0.0f;
  depth(cv::Rect(40, 30, 2, 2)).setTo(1.0f);
  cv::Mat expected = cv::Mat::zeros(depth.size(), CV_8UC1);
  expected(cv::Rect(10, 5, 20, 20)).setTo(255);
  for (int cx : {10, 29})
    for (int cy : {5, 24}) {
      const int dx = cx == 10 ? 1 : -1, dy = cy == 5 ? 1 : -1;
      expected.at<uchar>(cy, cx) = expected.at<uchar>(cy, cx + dx) = 0;
      expected.at<uchar>(cy + dy, cx) = 0;
    }
  cv::Mat mask;
  band_mask(fallback_runtime(), depth, 2.0f, mask, BandMaskParams{});
  EXPECT_EQ(testkit::exact_mismatch(mask, expected), "");
  auto masks = run(fallback_runtime(), depth, {1.0f, 10.0f}, BandMaskParams{});
  EXPECT_EQ(cv::countNonZero(masks[0]), 0);                   // nothing is closer than 1 m
  EXPECT_EQ(cv::countNonZero(masks[1]), int(depth.total()));  // the hole is filled
}

// OpenCV's chain of calls gives the same masks: cv::boxFilter rounds the mean of a 0 / 255
// image exactly as box_filter does (for every odd k <= 31 and every count), so even pixels at
// the mean threshold agree.
void expect_matches_opencv(Runtime& rt, const std::vector<BandMaskParams>& grid) {
  for (const auto& s : parity_sizes()) {
    cv::Mat depth = synthetic_depth(s, 13).clone();  // OpenCV would read outside an ROI
    for (const auto& p : grid) {
      SCOPED_TRACE(s.name() + " " + describe(p));
      auto masks = run(rt, depth, kBands, p);
      for (std::size_t i = 0; i < kBands.size(); ++i) {
        cv::Mat m0, m1, m2, m3, ref;
        m0 = (depth > 0) & (depth < kBands[i]);
        cv::boxFilter(m0, m1, -1, cv::Size(p.mean_ksize, p.mean_ksize), cv::Point(-1, -1), true,
                      cv::BORDER_REPLICATE);
        cv::threshold(m1, m2, p.mean_threshold - 0.5, 255, cv::THRESH_BINARY);
        cv::erode(m2, m3,
                  cv::getStructuringElement(cv::MORPH_RECT, {p.erode_ksize, p.erode_ksize}));
        cv::dilate(m3, ref,
                   cv::getStructuringElement(cv::MORPH_RECT, {p.dilate_ksize, p.dilate_ksize}));
        EXPECT_EQ(testkit::exact_mismatch(masks[i], ref), "") << "band " << kBands[i];
      }
    }
  }
}

TEST(BandMaskFallback, MatchesOpenCVChain) {
  expect_matches_opencv(fallback_runtime(), fallback_grid());
}

TEST(BandMaskOpenCL, MatchesOpenCVChain) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl, opencl_grid());
}

TEST(BandMaskFallback, CountThresholdMatchesBoxRounding) {
  // mean 5 x 5, threshold 128: 255 c / 25 + 0.5 >= 128 first at c = 13 (127.5 at 12.5).
  cv::Mat depth(30, 30, CV_32FC1, cv::Scalar(9.0f));
  cv::Mat mask;
  for (int c : {12, 13}) {
    depth.setTo(9.0f);
    for (int i = 0; i < c; ++i) depth.at<float>(13 + i / 5, 13 + i % 5) = 1.0f;
    band_mask(fallback_runtime(), depth, 2.0f, mask, make(5, 128, 1, 1));
    EXPECT_EQ(mask.at<uchar>(15, 15), c >= 13 ? 255 : 0) << "count " << c;
  }
}

TEST(BandMaskFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat ok(8, 8, CV_32FC1, cv::Scalar(1));
  auto expect_rejected = [&](const cv::Mat& depth, const std::vector<float>& bands,
                             const BandMaskParams& p, const char* arg,
                             std::vector<cv::Mat>* out = nullptr) {
    std::vector<cv::Mat> masks;
    try {
      band_masks(rt, depth, bands, out ? *out : masks, p);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("band_masks"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  const BandMaskParams good;
  expect_rejected(cv::Mat(), kBands, good, "depth");
  expect_rejected(cv::Mat(8, 8, CV_8UC1), kBands, good, "depth");
  expect_rejected(cv::Mat(8, 8, CV_16SC1), kBands, good, "depth");
  expect_rejected(ok, {}, good, "max_distances_m");
  expect_rejected(ok, {2.0f, 0.0f}, good, "max_distances_m[1]");
  expect_rejected(ok, {-1.0f}, good, "max_distances_m[0]");
  expect_rejected(ok, {std::numeric_limits<float>::quiet_NaN()}, good, "max_distances_m[0]");
  expect_rejected(ok, {std::numeric_limits<float>::infinity()}, good, "max_distances_m[0]");
  expect_rejected(ok, kBands, make(4, 128, 3, 3), "mean_ksize");
  expect_rejected(ok, kBands, make(33, 128, 3, 3), "mean_ksize");
  expect_rejected(ok, kBands, make(-1, 128, 3, 3), "mean_ksize");
  expect_rejected(ok, kBands, make(5, 128, 0, 3), "erode_ksize");
  expect_rejected(ok, kBands, make(5, 128, 3, 16), "dilate_ksize");
  cv::Mat shared(8, 8, CV_8UC1);
  std::vector<cv::Mat> aliased{shared, shared};
  expect_rejected(ok, kBands, good, "share memory", &aliased);
}

// Outputs that already have the right size and type are written in place, ROIs included
// (pixels around them untouched); band_mask agrees with band_masks.
void expect_reuses_outputs(Runtime& rt) {
  cv::Mat depth = synthetic_depth({80, 60, false}, 3);
  cv::Mat canvas(70, 100, CV_8UC1, cv::Scalar(7));
  std::vector<cv::Mat> masks{cv::Mat(60, 80, CV_8UC1), canvas(cv::Rect(11, 4, 80, 60))};
  const uchar* first = masks[0].data;
  const uchar* second = masks[1].data;
  band_masks(rt, depth, kBands, masks, BandMaskParams{});
  EXPECT_EQ(masks[0].data, first);
  EXPECT_EQ(masks[1].data, second);
  cv::Mat outside = canvas.clone();
  outside(cv::Rect(11, 4, 80, 60)).setTo(7);
  EXPECT_EQ(cv::countNonZero(outside != 7), 0);
  for (std::size_t i = 0; i < kBands.size(); ++i) {
    cv::Mat single;
    band_mask(rt, depth, kBands[i], single, BandMaskParams{});
    EXPECT_EQ(testkit::exact_mismatch(single, masks[i]), "");
    EXPECT_EQ(testkit::exact_mismatch(
                  single, op_sequence(fallback_runtime(), depth, kBands[i], BandMaskParams{})),
              "");
  }
}

TEST(BandMaskFallback, ReusesOutputsAndSingleBandAgrees) {
  expect_reuses_outputs(fallback_runtime());
}

TEST(BandMaskOpenCL, ReusesOutputsAndSingleBandAgrees) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_reuses_outputs(*cl);
}

}  // namespace
}  // namespace uav
