// morphology: OpenCL vs fallback parity, hand-computed cases, OpenCV reference, bad input.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/morphology.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::parity_sizes;
using testkit::random_image;

const int kSizes[] = {1, 2, 3, 4, 5, 8, 15};
const MorphOp kOps[] = {MorphOp::Erode, MorphOp::Dilate, MorphOp::Open, MorphOp::Close};

cv::Mat run(Runtime& rt, const cv::Mat& src, MorphOp op, int k) {
  cv::Mat dst;
  MorphParams p;
  p.op = op;
  p.ksize = k;
  morphology(rt, src, dst, p);
  return dst;
}

std::string name(MorphOp op, int k) {
  const char* n[] = {"erode", "dilate", "open", "close"};
  return std::string(n[int(op)]) + " k=" + std::to_string(k);
}

// Grey noise and a sparse binary mask (the stereo pipeline's case).
std::vector<cv::Mat> inputs(const testkit::GridSize& s, unsigned seed) {
  cv::Mat grey = random_image(s, CV_8UC1, seed);
  cv::Mat mask = random_image(s, CV_8UC1, seed + 1);
  cv::Mat binary = mask > 170;
  return {grey, binary};
}

TEST(MorphologyOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const auto& s : parity_sizes())
    for (const cv::Mat& src : inputs(s, 3))
      for (MorphOp op : kOps)
        for (int k : kSizes) {
          SCOPED_TRACE(s.name() + " " + name(op, k));
          EXPECT_EQ(
              testkit::exact_mismatch(run(*cl, src, op, k), run(fallback_runtime(), src, op, k)),
              "");
        }
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(MorphologyFallback, HandComputedDeltaHoleAndBorders) {
  Runtime& rt = fallback_runtime();
  // Dilating a delta at (10, 8) gives the window reflected: x in [10 - b, 10 + a].
  cv::Mat delta = cv::Mat::zeros(17, 21, CV_8UC1);
  delta.at<uchar>(8, 10) = 200;
  for (int k : {3, 4}) {
    const int a = k / 2, b = k - 1 - a;
    cv::Mat d = run(rt, delta, MorphOp::Dilate, k);
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        const bool in = x >= 10 - b && x <= 10 + a && y >= 8 - b && y <= 8 + a;
        ASSERT_EQ(d.at<uchar>(y, x), in ? 200 : 0) << "k=" << k << " " << x << "," << y;
      }
    // Opening removes a speck smaller than the window; erosion of the delta is empty.
    EXPECT_EQ(cv::countNonZero(run(rt, delta, MorphOp::Open, k)), 0);
    EXPECT_EQ(cv::countNonZero(run(rt, delta, MorphOp::Erode, k)), 0);
  }
  // Eroding a constant image with one hole: the hole grows to the 3 x 3 window; the image
  // border does not erode (outside is ignored).
  cv::Mat hole(9, 12, CV_8UC1, cv::Scalar(90));
  hole.at<uchar>(4, 6) = 10;
  cv::Mat e = run(rt, hole, MorphOp::Erode, 3);
  EXPECT_EQ(cv::countNonZero(e == 10), 9);
  EXPECT_EQ(e.at<uchar>(0, 0), 90);
  EXPECT_EQ(e.at<uchar>(8, 11), 90);
  // Closing fills the hole; a corner pixel dilates into the corner only.
  EXPECT_EQ(cv::countNonZero(run(rt, hole, MorphOp::Close, 3) != 90), 0);
  cv::Mat corner = cv::Mat::zeros(6, 6, CV_8UC1);
  corner.at<uchar>(0, 0) = 255;
  cv::Mat c = run(rt, corner, MorphOp::Dilate, 3);
  EXPECT_EQ(cv::countNonZero(c), 4);
  EXPECT_EQ(c.at<uchar>(1, 1), 255);
  // k = 1 is the identity.
  cv::Mat g = random_image({13, 7, false}, CV_8UC1, 9);
  for (MorphOp op : kOps) EXPECT_EQ(testkit::exact_mismatch(run(rt, g, op, 1), g), "");
}

// OpenCV with the same rectangle, default anchor and border; the ROI is cloned so that OpenCV
// does not read outside it (the op treats an ROI as an image of its own).
cv::Mat opencv_morphology(const cv::Mat& src, MorphOp op, int k) {
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  const int cv_op[] = {cv::MORPH_ERODE, cv::MORPH_DILATE, cv::MORPH_OPEN, cv::MORPH_CLOSE};
  cv::Mat ref;
  cv::morphologyEx(src.clone(), ref, cv_op[int(op)], kernel);
  return ref;
}

void expect_matches_opencv(Runtime& rt) {
  for (const auto& s : parity_sizes())
    for (const cv::Mat& src : inputs(s, 11))
      for (MorphOp op : kOps)
        for (int k : kSizes) {
          SCOPED_TRACE(s.name() + " " + name(op, k));
          EXPECT_EQ(testkit::exact_mismatch(run(rt, src, op, k), opencv_morphology(src, op, k)),
                    "");
        }
}

TEST(MorphologyFallback, MatchesOpenCV) {
  expect_matches_opencv(fallback_runtime());
}

TEST(MorphologyOpenCL, MatchesOpenCV) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_opencv(*cl);
}

// An ROI is isolated: same result as OpenCV told BORDER_ISOLATED, and as on a copy.
TEST(MorphologyFallback, RoiIsIsolated) {
  cv::Mat src = random_image({64, 48, true}, CV_8UC1, 2);
  for (MorphOp op : {MorphOp::Erode, MorphOp::Dilate}) {
    cv::Mat ref;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
    if (op == MorphOp::Erode)
      cv::erode(src, ref, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
    else
      cv::dilate(src, ref, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
    EXPECT_EQ(testkit::exact_mismatch(run(fallback_runtime(), src, op, 5), ref), "") << name(op, 5);
  }
}

TEST(MorphologyFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  cv::Mat ok(8, 8, CV_8UC1, cv::Scalar(1));
  auto expect_rejected = [&](const cv::Mat& src, MorphParams p, const char* arg,
                             cv::Mat* out = nullptr) {
    cv::Mat dst;
    try {
      morphology(rt, src, out ? *out : dst, p);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("morphology"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  expect_rejected(cv::Mat(), {}, "src");
  expect_rejected(cv::Mat(8, 8, CV_32FC1), {}, "src");
  expect_rejected(cv::Mat(8, 8, CV_8UC3), {}, "src");
  expect_rejected(ok, {MorphOp::Erode, 0}, "ksize");
  expect_rejected(ok, {MorphOp::Dilate, 16}, "ksize");
  expect_rejected(ok, {static_cast<MorphOp>(4), 3}, "op");
  cv::Mat same = ok;
  expect_rejected(ok, {}, "dst", &same);
}

}  // namespace
}  // namespace uav
