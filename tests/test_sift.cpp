// detect_sift: OpenCL vs fallback, blobs of known scale, 90-degree rotation, determinism,
// OpenCV's keypoints as a reference, bad input. (Quality on real images: test_sift_quality.)
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "support/feature_compare.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/sift.hpp"

namespace uav {
namespace {

using testkit::compare_features;
using testkit::fallback_runtime;

// Gaussian blobs of standard deviation sigma[i] centred at c[i] on a flat grey background.
cv::Mat blobs(cv::Size size, const std::vector<cv::Point2f>& c, const std::vector<double>& sigma) {
  cv::Mat f(size, CV_32F, cv::Scalar(40));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double r2 = (x - c[i].x) * (x - c[i].x) + (y - c[i].y) * (y - c[i].y);
        f.at<float>(y, x) += float(180 * std::exp(-r2 / (2 * sigma[i] * sigma[i])));
      }
  cv::Mat u8;
  f.convertTo(u8, CV_8U);
  return u8;
}

TEST(SiftFallback, BlobGivesKeypointOfItsScale) {
  // A blob of variance b^2 (b^2 - 0.5^2 beyond the assumed input blur) has its DoG extremum at
  // sigma^2 = (b^2 - 0.25) / k, k = 2^(1/s): size = 2 sigma.
  const std::vector<cv::Point2f> c{{40.3f, 64.6f}, {120.0f, 63.2f}, {215.7f, 64.0f}};
  const std::vector<double> b{2.5, 4.0, 7.0};
  const Features f = detect_sift(fallback_runtime(), blobs({256, 128}, c, b));
  const double k = std::pow(2.0, 1.0 / 3.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    SCOPED_TRACE("blob sigma " + std::to_string(b[i]));
    const Keypoint* best = nullptr;
    for (const Keypoint& kp : f.keypoints)
      if (std::hypot(kp.x - c[i].x, kp.y - c[i].y) < 2 && (!best || kp.response > best->response))
        best = &kp;
    ASSERT_NE(best, nullptr);
    const double expected = 2 * std::sqrt((b[i] * b[i] - 0.25) / k);
    EXPECT_NEAR(best->size, expected, 0.1 * expected);
    EXPECT_NEAR(best->x, c[i].x, 0.25);
    EXPECT_NEAR(best->y, c[i].y, 0.25);
    // Octave o holds scales sigma 2^((i + di) / s) of its pixels, i = 1..s, |di| <= 0.5.
    const double sigma_octave = best->size / 2 / std::ldexp(1.0, best->octave);
    EXPECT_GE(sigma_octave, 1.6 * std::pow(2.0, 0.5 / 3) - 1e-3);
    EXPECT_LE(sigma_octave, 1.6 * std::pow(2.0, 3.5 / 3) + 1e-3);
  }
}

TEST(SiftFallback, Rotation90GivesRotatedKeypointsAndDescriptors) {
  const cv::Mat img = testkit::scene_image({320, 241}, 5);
  cv::Mat rot;
  cv::rotate(img, rot, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  Runtime& rt = fallback_runtime();
  SiftParams p;
  p.max_features = 300;
  const Features a = detect_sift(rt, img, p);
  const Features b = detect_sift(rt, rot);
  ASSERT_GE(a.keypoints.size(), 200u);
  const float h1 = float(img.rows - 1);
  const auto agree =
      compare_features(a, b, 0.6, 5.0, 90.0, [&](float x, float y, float& mx, float& my) {
        mx = h1 - y;
        my = x;
      });
  SCOPED_TRACE(agree.summary());
  EXPECT_GE(agree.paired, int(0.85 * a.keypoints.size()));
  EXPECT_LT(agree.max_size_rel, 0.2);
  // Same patch: descriptors nearly equal (unit vectors scaled to 512; unrelated ones are
  // typically 300+ apart).
  EXPECT_LT(agree.mean_descriptor, 40.0);
  int nearest = 0;
  for (const auto& [i, j] : agree.pairs) {
    double best = 1e30;
    int arg = -1;
    for (int t = 0; t < b.descriptors.rows; ++t) {
      const double d = cv::norm(a.descriptors.row(i), b.descriptors.row(t), cv::NORM_L2);
      if (d < best) best = d, arg = t;
    }
    nearest += arg == j;
  }
  EXPECT_GE(nearest, int(0.95 * agree.paired));
}

TEST(SiftFallback, DeterministicSortedAndNormalised) {
  const cv::Mat img = testkit::scene_image({320, 240}, 9);
  const Features a = detect_sift(fallback_runtime(), img);
  const Features b = detect_sift(fallback_runtime(), img);
  ASSERT_GT(a.keypoints.size(), 100u);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  EXPECT_EQ(a.descriptors.rows, int(a.keypoints.size()));
  EXPECT_EQ(a.descriptors.cols, kSiftDescriptorSize);
  EXPECT_EQ(a.descriptors.type(), CV_32F);
  EXPECT_EQ(testkit::exact_mismatch(a.descriptors, b.descriptors), "");
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const Keypoint &u = a.keypoints[i], &v = b.keypoints[i];
    ASSERT_TRUE(u.x == v.x && u.y == v.y && u.size == v.size && u.angle == v.angle) << i;
    if (i > 0) {
      EXPECT_GE(a.keypoints[i - 1].response, u.response);
    }
    EXPECT_GE(u.response, 0.04 / 3);
    EXPECT_GE(u.angle, 0);
    EXPECT_LT(u.angle, 360);
    EXPECT_TRUE(u.x >= 0 && u.y >= 0 && u.x < img.cols && u.y < img.rows);
    const cv::Mat d = a.descriptors.row(int(i));
    EXPECT_NEAR(cv::norm(d), 512.0, 0.05);
    double lo = 0, hi = 0;
    cv::minMaxLoc(d, &lo, &hi);
    EXPECT_GE(lo, 0);
    EXPECT_LE(hi, 512 + 1e-3);
  }
}

// The budget's keypoints are the first of the unbudgeted list, position, scale and angle
// included (detect_sift orients only the strongest candidates under a budget).
TEST(SiftFallback, MaxFeaturesKeepsTheStrongest) {
  const cv::Mat img = testkit::scene_image({320, 240}, 3);
  const Features all = detect_sift(fallback_runtime(), img);
  const int n = int(all.keypoints.size());
  ASSERT_GT(n, 200);
  for (int budget : {1, 50, 137, n / 2, n - 1}) {
    SCOPED_TRACE("max_features " + std::to_string(budget));
    SiftParams p;
    p.max_features = budget;
    const Features top = detect_sift(fallback_runtime(), img, p);
    ASSERT_EQ(int(top.keypoints.size()), budget);
    for (int i = 0; i < budget; ++i) {
      const Keypoint &a = top.keypoints[i], &b = all.keypoints[i];
      EXPECT_EQ(a.response, b.response);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.size, b.size);
      EXPECT_EQ(a.angle, b.angle);
      EXPECT_EQ(a.octave, b.octave);
      EXPECT_EQ(testkit::exact_mismatch(top.descriptors.row(i), all.descriptors.row(i)), "");
    }
  }
}

// A budget spread by octave and over the image (budget_grid): a scene with strong texture on
// its left and weak texture on its right keeps keypoints on the right and in every octave, and
// each kept keypoint is one of the unbudgeted list, every field and its descriptor exact.
TEST(SiftFallback, GridBudgetKeepsWeakRegionsAndOctaves) {
  cv::Mat img = testkit::scene_image({320, 240}, 5);
  cv::Mat right = img.colRange(160, 320);
  right.convertTo(right, CV_8U, 0.5, 64);  // low contrast: weak responses
  const Features all = detect_sift(fallback_runtime(), img);
  const int n = int(all.keypoints.size());
  ASSERT_GT(n, 150);
  auto on_right = [](const Features& f) {
    int k = 0;
    for (const Keypoint& u : f.keypoints) k += u.x >= 160;
    return k;
  };
  auto octaves = [](const Features& f) {
    std::set<int> o;
    for (const Keypoint& u : f.keypoints) o.insert(u.octave);
    return o;
  };
  ASSERT_GT(on_right(all), 30) << n;
  const int budget = n / 4;
  SiftParams strongest;
  strongest.max_features = budget;
  const int right_strongest = on_right(detect_sift(fallback_runtime(), img, strongest));
  SiftParams p = strongest;
  p.budget_grid = 4;
  const Features spread = detect_sift(fallback_runtime(), img, p);
  ASSERT_EQ(int(spread.keypoints.size()), budget);
  EXPECT_GE(on_right(spread), budget / 4) << "strongest-first keeps " << right_strongest;
  EXPECT_GT(on_right(spread), 2 * right_strongest);
  EXPECT_EQ(octaves(spread), octaves(all));
  for (int i = 0; i < budget; ++i) {
    const Keypoint& a = spread.keypoints[i];
    if (i > 0) {
      EXPECT_GE(spread.keypoints[i - 1].response, a.response);  // strongest first
    }
    int j = 0;
    while (j < n && !(all.keypoints[j].x == a.x && all.keypoints[j].y == a.y &&
                      all.keypoints[j].size == a.size && all.keypoints[j].angle == a.angle))
      ++j;
    ASSERT_LT(j, n) << "keypoint " << i << " is not in the unbudgeted list";
    const Keypoint& b = all.keypoints[j];
    EXPECT_EQ(a.response, b.response);
    EXPECT_EQ(a.octave, b.octave);
    EXPECT_EQ(testkit::exact_mismatch(spread.descriptors.row(i), all.descriptors.row(j)), "");
  }
}

TEST(SiftFallback, BlankAndTinyImagesGiveNoFeatures) {
  for (cv::Size s : {cv::Size(1, 1), cv::Size(7, 5), cv::Size(64, 48)}) {
    const Features f = detect_sift(fallback_runtime(), cv::Mat(s, CV_8UC1, cv::Scalar(128)));
    EXPECT_TRUE(f.keypoints.empty());
    EXPECT_EQ(f.descriptors.rows, 0);
    EXPECT_EQ(f.descriptors.cols, kSiftDescriptorSize);
  }
}

TEST(SiftFallback, FindsOpenCVsKeypoints) {
  // Same method, independent code: most of cv::SIFT's strongest keypoints are ours too.
  const cv::Mat img = testkit::scene_image({400, 300}, 21);
  const Features ours = detect_sift(fallback_runtime(), img);
  std::vector<cv::KeyPoint> ref;
  cv::SIFT::create()->detect(img, ref);
  cv::KeyPointsFilter::retainBest(ref, 200);
  int found = 0;
  for (const cv::KeyPoint& r : ref)
    for (const Keypoint& k : ours.keypoints)
      if (std::hypot(k.x - r.pt.x, k.y - r.pt.y) < 0.1 * r.size + 0.5 &&
          std::fabs(k.size - r.size) < 0.1 * r.size &&
          testkit::angle_difference(k.angle, r.angle) < 10) {
        ++found;
        break;
      }
  EXPECT_GE(found, int(0.85 * ref.size())) << found << " of " << ref.size();
}

TEST(SiftFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  const cv::Mat ok(32, 32, CV_8UC1, cv::Scalar(1));
  auto code_of = [&](const cv::Mat& img, const SiftParams& p, const char* arg) {
    try {
      detect_sift(rt, img, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("detect_sift"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  const SiftParams d;
  EXPECT_EQ(code_of(cv::Mat(), d, "image"), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_32FC1), d, "image"), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_8UC3), d, "image"), ErrorCode::InvalidArgument);
  SiftParams p = d;
  p.intervals = 0;
  EXPECT_EQ(code_of(ok, p, "intervals"), ErrorCode::InvalidArgument);
  p = d;
  p.sigma = 0.4;
  EXPECT_EQ(code_of(ok, p, "sigma"), ErrorCode::InvalidArgument);
  p = d;
  p.contrast_threshold = -1;
  EXPECT_EQ(code_of(ok, p, "contrast_threshold"), ErrorCode::InvalidArgument);
  p = d;
  p.edge_threshold = 0.5;
  EXPECT_EQ(code_of(ok, p, "edge_threshold"), ErrorCode::InvalidArgument);
  p = d;
  p.max_features = -3;
  EXPECT_EQ(code_of(ok, p, "max_features"), ErrorCode::InvalidArgument);
}

// Backends differ only by the scale space's float rounding (1e-5 relative): keypoints far
// from a threshold are the same to 1e-3 px; at most 1 % may appear on one backend only (an
// extremum, contrast, edge or 80 %-peak test decided by a rounding).
void expect_backends_agree(const cv::Mat& img) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const Features a = detect_sift(*cl, img);
  const Features b = detect_sift(fallback_runtime(), img);
  ASSERT_GT(b.keypoints.size(), 50u);
  const auto agree = compare_features(a, b, 1e-3, 0.05);
  SCOPED_TRACE(agree.summary());
  EXPECT_LE(agree.unpaired_fraction(), 0.01);
  EXPECT_LE(agree.max_response_rel, 1e-3);
  EXPECT_LE(agree.max_size_rel, 1e-4);
  EXPECT_LE(agree.max_descriptor, 2.0);  // of 512
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(SiftOpenCL, MatchesFallback) {
  expect_backends_agree(testkit::scene_image({320, 240}, 13));
}

TEST(SiftOpenCL, MatchesFallbackOnPaddedRoi) {
  const cv::Mat big = testkit::scene_image({300, 220}, 17);
  expect_backends_agree(big(cv::Rect(7, 5, 271, 203)));
}

}  // namespace
}  // namespace uav
