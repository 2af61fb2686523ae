// detect_mops and anms: normalised patches, ANMS against brute force, sub-pixel corners,
// 90-degree rotation, OpenCL vs fallback, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "support/feature_compare.hpp"
#include "support/test_support.hpp"
#include "uav/anms.hpp"
#include "uav/error.hpp"
#include "uav/mops.hpp"
#include "util/parallel.hpp"

namespace uav {
namespace {

using testkit::compare_features;
using testkit::fallback_runtime;

// r_i by definition, O(n^2), then the same ordering rule as anms().
std::vector<int> anms_brute_force(const std::vector<cv::Point2f>& pts, const std::vector<float>& f,
                                  int keep, double c) {
  const int n = int(pts.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] > f[b]; });
  std::vector<double> r2(n, INFINITY);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (f[i] < c * f[j]) {
        const double dx = double(pts[i].x) - pts[j].x, dy = double(pts[i].y) - pts[j].y;
        r2[i] = std::min(r2[i], dx * dx + dy * dy);
      }
  std::vector<int> rank(n);
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(),
                   [&](int a, int b) { return r2[order[a]] > r2[order[b]]; });
  std::vector<int> out;
  for (int t = 0; t < std::min(keep, n); ++t) out.push_back(order[rank[t]]);
  return out;
}

TEST(MopsFallback, AnmsMatchesBruteForce) {
  cv::RNG rng(4);
  for (int n : {0, 1, 2, 37, 1500}) {
    std::vector<cv::Point2f> pts(n);
    std::vector<float> f(n);
    for (int i = 0; i < n; ++i) {
      pts[i] = {rng.uniform(0.f, 640.f), rng.uniform(0.f, 480.f)};
      f[i] = float(rng.uniform(0, 50));  // many equal strengths: ties matter
    }
    for (double c : {0.9, 1.0})
      for (int keep : {0, 1, 100, 5000}) {
        SCOPED_TRACE("n " + std::to_string(n) + " c " + std::to_string(c) + " keep " +
                     std::to_string(keep));
        EXPECT_EQ(anms(pts, f, keep, c), anms_brute_force(pts, f, keep, c));
      }
  }
}

TEST(MopsFallback, AnmsKeepsSpreadPoints) {
  // 100 strong points packed in a 20 x 20 corner (each 20 % stronger than the last), 400
  // weaker ones spread over 640 x 480: the 50 strongest all lie in the corner; ANMS spreads
  // its 50 over the image (the corner's points are suppressed within 20 * sqrt(2) px).
  cv::RNG rng(8);
  std::vector<cv::Point2f> pts;
  std::vector<float> f;
  for (int i = 0; i < 100; ++i) {
    pts.push_back({rng.uniform(0.f, 20.f), rng.uniform(0.f, 20.f)});
    f.push_back(float(100 * std::pow(1.2, i)));
  }
  for (int i = 0; i < 400; ++i) {
    pts.push_back({rng.uniform(0.f, 640.f), rng.uniform(0.f, 480.f)});
    f.push_back(float(rng.uniform(10.0, 90.0)));
  }
  const std::vector<int> kept = anms(pts, f, 50, 0.9);
  ASSERT_EQ(kept.size(), 50u);
  EXPECT_EQ(kept[0], int(std::max_element(f.begin(), f.end()) - f.begin()));  // r = infinity
  int in_corner = 0;
  std::vector<int> cells(8 * 6, 0);  // 80 x 80 px cells
  for (int i : kept) {
    in_corner += pts[i].x < 20 && pts[i].y < 20;
    cells[std::min(int(pts[i].y / 80), 5) * 8 + std::min(int(pts[i].x / 80), 7)] = 1;
  }
  EXPECT_EQ(in_corner, 1);  // the strongest: r = infinity
  const int occupied = std::accumulate(cells.begin(), cells.end(), 0);
  EXPECT_GE(occupied, 30) << "of 48 cells";  // the 50 strongest: 1 cell
}

TEST(MopsFallback, AnmsRejectsBadInput) {
  const std::vector<cv::Point2f> p{{1, 2}, {3, 4}};
  auto throws = [](auto fn) {
    try {
      fn();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("anms"), std::string::npos) << e.what();
      return e.code() == ErrorCode::InvalidArgument;
    }
    return false;
  };
  EXPECT_TRUE(throws([&] { anms(p, {1.0f}, 1, 0.9); }));
  EXPECT_TRUE(throws([&] { anms(p, {1.0f, 2.0f}, -1, 0.9); }));
  EXPECT_TRUE(throws([&] { anms(p, {1.0f, 2.0f}, 1, 0.0); }));
  EXPECT_TRUE(throws([&] { anms(p, {1.0f, 2.0f}, 1, 1.5); }));
  EXPECT_TRUE(throws([&] { anms(p, {1.0f, NAN}, 1, 0.9); }));
}

TEST(MopsFallback, DescriptorsAreBiasGainNormalised) {
  const cv::Mat img = testkit::scene_image({320, 240}, 2);
  const Features f = detect_mops(fallback_runtime(), img);
  ASSERT_GT(f.keypoints.size(), 100u);
  ASSERT_EQ(f.descriptors.rows, int(f.keypoints.size()));
  ASSERT_EQ(f.descriptors.cols, kMopsDescriptorSize);
  for (int i = 0; i < f.descriptors.rows; ++i) {
    cv::Scalar mean, sd;
    cv::meanStdDev(f.descriptors.row(i), mean, sd);
    EXPECT_NEAR(mean[0], 0.0, 1e-5) << i;
    EXPECT_NEAR(sd[0], 1.0, 1e-5) << i;
  }
}

// The per-point steps run as tasks on the caller's thread budget: one thread and all of them
// give the same features, in the same order.
TEST(MopsFallback, OneThreadAndAllThreadsGiveTheSameFeatures) {
  const cv::Mat img = testkit::scene_image({320, 240}, 3);
  const Features all = detect_mops(fallback_runtime(), img);
  Features one;
  {
    util::ScopedThreadBudget single(1);
    one = detect_mops(fallback_runtime(), img);
  }
  ASSERT_GT(all.keypoints.size(), 100u);
  ASSERT_EQ(one.keypoints.size(), all.keypoints.size());
  for (std::size_t i = 0; i < all.keypoints.size(); ++i) {
    EXPECT_EQ(one.keypoints[i].x, all.keypoints[i].x) << i;
    EXPECT_EQ(one.keypoints[i].y, all.keypoints[i].y) << i;
    EXPECT_EQ(one.keypoints[i].angle, all.keypoints[i].angle) << i;
  }
  EXPECT_EQ(cv::norm(one.descriptors, all.descriptors, cv::NORM_INF), 0.0);
}

TEST(MopsFallback, LevelsSizesAndCounts) {
  const cv::Mat img = testkit::scene_image({640, 480}, 6);
  MopsParams p;
  p.keep_per_level = 120;
  const Features f = detect_mops(fallback_runtime(), img, p);
  std::vector<int> per_level(p.levels, 0);
  int last = 0;
  for (const Keypoint& k : f.keypoints) {
    ASSERT_GE(k.octave, last);  // ordered by level
    ASSERT_LT(k.octave, p.levels);
    last = k.octave;
    ++per_level[k.octave];
    EXPECT_EQ(k.size, 40.0f * float(1 << k.octave));
    EXPECT_GT(k.response, p.threshold);
    EXPECT_TRUE(k.x >= 0 && k.y >= 0 && k.x <= img.cols - 1 && k.y <= img.rows - 1);
  }
  for (int l = 0; l < p.levels; ++l) {
    EXPECT_LE(per_level[l], p.keep_per_level);
    EXPECT_GT(per_level[l], 10) << "level " << l;
  }
  // A budget per level: the given levels keep at most theirs (level 1 none), the rest
  // keep_per_level, and level 0's points are the same ones as without the list.
  p.keep_by_level = {60, 0};
  const Features g = detect_mops(fallback_runtime(), img, p);
  std::vector<int> by_level(p.levels, 0);
  for (const Keypoint& k : g.keypoints) ++by_level[k.octave];
  EXPECT_EQ(by_level[0], 60);
  EXPECT_EQ(by_level[1], 0);
  EXPECT_EQ(by_level[2], per_level[2]);
  for (int i = 0; i < by_level[0]; ++i) {
    EXPECT_EQ(g.keypoints[i].x, f.keypoints[i].x);
    EXPECT_EQ(g.keypoints[i].y, f.keypoints[i].y);
  }
}

// Anti-aliased rectangles (erf edges of 1 px) on a grey ground, the scene moved by `shift`.
cv::Mat rectangles(cv::Size size, cv::Point2f shift) {
  const cv::Vec4f rects[] = {
      {20.2f, 15.7f, 61.4f, 48.9f}, {80.6f, 22.3f, 118.1f, 70.5f}, {35.9f, 66.4f, 70.2f, 91.8f}};
  const float amp[] = {120, -70, 90};
  cv::Mat img(size, CV_8UC1);
  auto step = [](float a, float b, float v) { return 0.5f * (std::erf(v - a) - std::erf(v - b)); };
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float u = float(x) - shift.x, v = float(y) - shift.y;
      float value = 100;
      for (int i = 0; i < 3; ++i)
        value += amp[i] * step(rects[i][0], rects[i][2], u) * step(rects[i][1], rects[i][3], v);
      img.at<uchar>(y, x) = cv::saturate_cast<uchar>(value);
    }
  return img;
}

// Moving the scene by a fraction of a pixel moves the corners by that fraction: integer
// positions would be off by the whole fraction.
TEST(MopsFallback, SubPixelPositionsFollowASubPixelShift) {
  const cv::Point2f shift(0.5f, 0.3f);
  MopsParams p;
  p.levels = 1;
  const Features a = detect_mops(fallback_runtime(), rectangles({140, 110}, {0, 0}), p);
  const Features b = detect_mops(fallback_runtime(), rectangles({140, 110}, shift), p);
  ASSERT_GE(a.keypoints.size(), 10u);
  const auto agree =
      compare_features(a, b, 0.6, 10, 0, [&](float x, float y, float& mx, float& my) {
        mx = x + shift.x;
        my = y + shift.y;
      });
  SCOPED_TRACE(agree.summary());
  EXPECT_GE(agree.paired, int(0.9 * a.keypoints.size()));
  double sum = 0;
  for (const auto& [i, j] : agree.pairs)
    sum += std::hypot(b.keypoints[j].x - a.keypoints[i].x - shift.x,
                      b.keypoints[j].y - a.keypoints[i].y - shift.y);
  EXPECT_LT(sum / agree.paired, 0.1);
  EXPECT_LT(agree.max_pos, 0.3);
}

TEST(MopsFallback, Rotation90GivesRotatedFeatures) {
  // H - 1 divisible by 2^(levels - 1): the even-pixel subsampling commutes with the rotation,
  // so the pyramid of the rotated image is the rotated pyramid (up to float summation order).
  const cv::Mat img = testkit::scene_image({400, 321}, 11);
  cv::Mat rot;
  cv::rotate(img, rot, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  const Features a = detect_mops(fallback_runtime(), img);
  const Features b = detect_mops(fallback_runtime(), rot);
  ASSERT_GT(a.keypoints.size(), 300u);
  const float h1 = float(img.rows - 1);
  const auto agree =
      compare_features(a, b, 0.02, 0.5, 90.0, [&](float x, float y, float& mx, float& my) {
        mx = h1 - y;
        my = x;
      });
  SCOPED_TRACE(agree.summary());
  EXPECT_LE(agree.unpaired_fraction(), 0.03);
  EXPECT_LT(agree.max_descriptor, 0.05);  // |d| = 8
}

TEST(MopsFallback, BlankAndTinyImagesGiveNoFeatures) {
  for (cv::Size s : {cv::Size(1, 1), cv::Size(7, 5), cv::Size(64, 48)}) {
    const Features f = detect_mops(fallback_runtime(), cv::Mat(s, CV_8UC1, cv::Scalar(77)));
    EXPECT_TRUE(f.keypoints.empty());
    EXPECT_EQ(f.descriptors.rows, 0);
    EXPECT_EQ(f.descriptors.cols, kMopsDescriptorSize);
  }
}

TEST(MopsFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  const cv::Mat ok(32, 32, CV_8UC1, cv::Scalar(1));
  auto code_of = [&](const cv::Mat& img, const MopsParams& p, const char* arg) {
    try {
      detect_mops(rt, img, p);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("detect_mops"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  const MopsParams d;
  EXPECT_EQ(code_of(cv::Mat(), d, "image"), ErrorCode::InvalidArgument);
  EXPECT_EQ(code_of(cv::Mat(8, 8, CV_32FC1), d, "image"), ErrorCode::InvalidArgument);
  MopsParams p = d;
  p.levels = 0;
  EXPECT_EQ(code_of(ok, p, "levels"), ErrorCode::InvalidArgument);
  p = d;
  p.sigma_o = 0;
  EXPECT_EQ(code_of(ok, p, "sigma_o"), ErrorCode::InvalidArgument);
  p = d;
  p.threshold = -1;
  EXPECT_EQ(code_of(ok, p, "threshold"), ErrorCode::InvalidArgument);
  p = d;
  p.keep_per_level = -1;
  EXPECT_EQ(code_of(ok, p, "keep_per_level"), ErrorCode::InvalidArgument);
  p = d;
  p.keep_by_level = {10, -1};
  EXPECT_EQ(code_of(ok, p, "keep_by_level"), ErrorCode::InvalidArgument);
  p = d;
  p.c_robust = 1.5;
  EXPECT_EQ(code_of(ok, p, "c_robust"), ErrorCode::InvalidArgument);
}

// Backends differ only by the ops' float rounding (1e-5 relative): same points to 1e-3 level
// pixels; at most 1 % on one backend only (a threshold, 3 x 3 maximum or ANMS cut-off decided
// by a rounding).
void expect_backends_agree(const cv::Mat& img) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const Features a = detect_mops(*cl, img);
  const Features b = detect_mops(fallback_runtime(), img);
  ASSERT_GT(b.keypoints.size(), 100u);
  const auto agree = compare_features(a, b, 8e-3, 0.05);  // 1e-3 px at level 3 = 8e-3 px
  SCOPED_TRACE(agree.summary());
  EXPECT_LE(agree.unpaired_fraction(), 0.01);
  EXPECT_LE(agree.max_response_rel, 1e-3);
  EXPECT_LE(agree.max_descriptor, 0.01);
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

TEST(MopsOpenCL, MatchesFallback) {
  expect_backends_agree(testkit::scene_image({320, 240}, 13));
}

TEST(MopsOpenCL, MatchesFallbackOnPaddedRoi) {
  const cv::Mat big = testkit::scene_image({300, 220}, 19);
  expect_backends_agree(big(cv::Rect(5, 3, 283, 211)));
}

}  // namespace
}  // namespace uav
