// Epipolar match refinement (sub-pixel position, ZNCC rejection) and the triangulation's depth
// uncertainty check.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mono/epipolar_refine.hpp"
#include "support/test_support.hpp"
#include "uav/triangulation.hpp"
#include "util/parallel.hpp"

namespace uav {
namespace {

// Horizontal epipolar lines (x_cur^T F x_prev = 0 <=> y_cur = y_prev).
const cv::Matx33f kRowsF(0, 0, 0, 0, 0, -1, 0, 1, 0);

// A textured scene and the same scene moved right by `shift` px (bilinear resampling).
std::pair<cv::Mat, cv::Mat> shifted_pair(float shift) {
  cv::Mat a;
  testkit::scene_image({320, 240}, 4).convertTo(a, CV_32F);
  cv::GaussianBlur(a, a, {0, 0}, 1.0);
  cv::Mat b;
  const cv::Matx23f m(1, 0, shift, 0, 1, 0);
  cv::warpAffine(a, b, m, a.size(), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return {a, b};
}

TEST(EpipolarRefine, RecoversSubPixelShiftOnTheLine) {
  const auto [a, b] = shifted_pair(2.3f);
  std::vector<cv::Point2f> pa{{100, 80}, {200, 150}, {60, 190}};
  std::vector<cv::Point2f> pb;
  for (auto& p : pa) pb.push_back(p + cv::Point2f(3.1f, 0.7f));  // off the line and 0.8 px off
  const auto keep = mono::refine_along_epipolar(a, b, kRowsF, pa, pb, {}, {});
  for (std::size_t i = 0; i < pa.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_TRUE(keep[i]);
    EXPECT_NEAR(pb[i].x, pa[i].x + 2.3f, 0.05);
    EXPECT_NEAR(pb[i].y, pa[i].y, 1e-3);
  }
}

// CUR is PREV magnified 1.4x about (160, 120) (a forward step towards a near surface): with the
// scale given, the windows match and the position is found on the row through the centre.
TEST(EpipolarRefine, FollowsTheLocalScale) {
  cv::Mat a;
  testkit::scene_image({320, 240}, 4).convertTo(a, CV_32F);
  cv::GaussianBlur(a, a, {0, 0}, 1.0);
  cv::Mat b;
  const float k = 1.4f;
  const cv::Matx23f m(k, 0, 160 * (1 - k), 0, k, 120 * (1 - k));
  cv::warpAffine(a, b, m, a.size(), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  std::vector<cv::Point2f> pa{{140, 120}, {185, 120}}, pb;
  for (auto& p : pa) pb.push_back({160 + k * (p.x - 160) + 1.5f, 120.6f});
  const auto keep = mono::refine_along_epipolar(a, b, kRowsF, pa, pb, {k, k}, {});
  for (std::size_t i = 0; i < pa.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_TRUE(keep[i]);
    EXPECT_NEAR(pb[i].x, 160 + k * (pa[i].x - 160), 0.1);
  }
}

// The matches are refined as tasks on the caller's thread budget: one thread and all of them
// give the same positions and decisions.
TEST(EpipolarRefine, OneThreadAndAllThreadsAgree) {
  const auto [a, b] = shifted_pair(1.7f);
  std::vector<cv::Point2f> pa, pb_all;
  for (int i = 0; i < 300; ++i) {
    pa.emplace_back(20.0f + float(i % 20) * 14.0f, 20.0f + float(i / 20) * 13.0f);
    pb_all.push_back(pa.back() + cv::Point2f(i % 3 == 0 ? 40.0f : 2.5f, 0.4f));
  }
  std::vector<cv::Point2f> pb_one = pb_all;
  const auto keep_all = mono::refine_along_epipolar(a, b, kRowsF, pa, pb_all, {}, {});
  std::vector<bool> keep_one;
  {
    util::ScopedThreadBudget single(1);
    keep_one = mono::refine_along_epipolar(a, b, kRowsF, pa, pb_one, {}, {});
  }
  EXPECT_EQ(keep_one, keep_all);
  EXPECT_EQ(pb_one, pb_all);
  int kept = 0;
  for (bool k : keep_all) kept += k;
  EXPECT_GT(kept, 150);  // the 2.5 px offsets are refined and kept
  EXPECT_LT(kept, 300);  // the 40 px ones are not
}

TEST(EpipolarRefine, RejectsAWrongMatch) {
  const auto [a, b] = shifted_pair(2.0f);
  std::vector<cv::Point2f> pa{{100, 80}}, pb{{220, 80}};  // same row, another place
  const auto keep = mono::refine_along_epipolar(a, b, kRowsF, pa, pb, {}, {});
  EXPECT_FALSE(keep[0]);
}

TEST(EpipolarRefine, KeepsFlatWindowsUnrefined) {
  const cv::Mat flat(60, 60, CV_32F, cv::Scalar(100));
  std::vector<cv::Point2f> pa{{30, 30}}, pb{{33, 31}};
  const auto keep = mono::refine_along_epipolar(flat, flat, kRowsF, pa, pb, {}, {});
  EXPECT_TRUE(keep[0]);
  EXPECT_FLOAT_EQ(pb[0].x, 33);
  EXPECT_FLOAT_EQ(pb[0].y, 30);
}

// A 0.3 m sideways step at f = 450 px: disparity d = f B / z, so 1 px changes the depth by
// z / (f B): 3.7 % at 5 m, 8.9 % at 12 m (limit 5 % here).
TEST(Triangulation, DepthUncertaintyRejectsFarPointsForTheBaseline) {
  const PinholeCamera cam{cv::Matx33d(450, 0, 320, 0, 450, 240, 0, 0, 1), cv::Mat()};
  Eigen::Isometry3d pa = Eigen::Isometry3d::Identity(), pb = pa;
  pb.translation() = Eigen::Vector3d(0.3, 0, 0);
  std::vector<cv::Point2f> a, b;
  for (double z : {5.0, 12.0}) {
    a.push_back({float(320 + 450 * 0.3 / z), 240});  // X = (0, 0, z) in B, (0.3, 0, z) in A
    b.push_back({320, 240});
  }
  TriangulationParams p;
  p.max_depth_uncertainty = 0.05;
  const auto t = triangulate_points(cam, pa, pb, a, b, p);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].status, TriangulationStatus::Ok);
  EXPECT_NEAR(t[0].point.z, 5.0, 1e-3);
  EXPECT_NEAR(t[0].depth_uncertainty, 5.0 / (450 * 0.3), 1e-4);
  EXPECT_EQ(t[1].status, TriangulationStatus::Uncertain) << to_string(t[1].status);
  EXPECT_NEAR(t[1].depth_uncertainty, 12.0 / (450 * 0.3), 1e-4);
}

}  // namespace
}  // namespace uav
