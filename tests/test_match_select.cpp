// Match selection and two-view helpers: ratio test, mutual check, Sampson distance and the
// fundamental matrix from known poses (hand cases, projected points, bad input).
#include <gtest/gtest.h>

#include <cmath>

#include "support/match_scene.hpp"
#include "uav/error.hpp"
#include "uav/match_select.hpp"

namespace uav {
namespace {

KnnMatch knn(int q, int best, float bd, int second, float sd) {
  KnnMatch m;
  m.query = q;
  m.best = best;
  m.best_dist = bd;
  m.second = second;
  m.second_dist = sd;
  return m;
}

TEST(MatchSelect, RatioTestHandCases) {
  const std::vector<KnnMatch> in{
      knn(0, 4, 0.5f, 2, 1.0f),            // 0.5 < 0.8: kept
      knn(1, 3, 0.9f, 5, 1.0f),            // 0.9 >= 0.8: dropped
      knn(2, 1, 0.8f, 6, 1.0f),            // equal to the bound: dropped (strict)
      knn(3, 7, 2.0f, -1, INFINITY),       // lone candidate: second infinitely far, kept
      knn(4, -1, INFINITY, -1, INFINITY),  // no candidate: dropped
      knn(5, 8, 0.0f, 9, 0.0f),            // duplicated train rows: ambiguous, dropped
      knn(6, 0, 0.0f, 1, 0.3f),            // exact match: kept
  };
  const std::vector<Match> out = ratio_test(in, 0.8f);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].query, 0);
  EXPECT_EQ(out[0].train, 4);
  EXPECT_FLOAT_EQ(out[0].distance, 0.5f);
  EXPECT_EQ(out[1].query, 3);
  EXPECT_EQ(out[1].train, 7);
  EXPECT_EQ(out[2].query, 6);
  EXPECT_EQ(ratio_test(in, 1.0f).size(), 5u);  // 0.9 and 0.8 pass at ratio 1
  EXPECT_TRUE(ratio_test({}, 0.7f).empty());
  for (float bad : {0.0f, -0.5f, 1.5f, NAN}) {
    try {
      ratio_test(in, bad);
      ADD_FAILURE() << "no exception for ratio " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("ratio"), std::string::npos);
    }
  }
}

TEST(MatchSelect, MutualCheckHandCases) {
  // b_to_a[k]: best a row for b row k.
  const std::vector<KnnMatch> b_to_a{knn(0, 2, 0.1f, 1, 0.5f), knn(1, 0, 0.2f, 2, 0.4f),
                                     knn(2, 0, 0.3f, 1, 0.6f), knn(3, -1, INFINITY, -1, INFINITY)};
  const std::vector<Match> a_to_b{{0, 1, 0.2f}, {1, 2, 0.3f}, {2, 0, 0.1f}, {3, 3, 0.9f}};
  const std::vector<Match> out = mutual_check(a_to_b, b_to_a);
  ASSERT_EQ(out.size(), 2u);  // 0<->1 and 2<->0 agree; 1->2 comes back to 0; 3->3 to nothing
  EXPECT_EQ(out[0].query, 0);
  EXPECT_EQ(out[0].train, 1);
  EXPECT_EQ(out[1].query, 2);
  EXPECT_EQ(out[1].train, 0);
  EXPECT_FLOAT_EQ(out[1].distance, 0.1f);
  try {
    mutual_check({{0, 4, 0.1f}}, b_to_a);
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("mutual_check"), std::string::npos);
  }
}

TEST(MatchSelect, SampsonDistanceHandCases) {
  // Rectified pair (pure x translation): x_b^T F x_a = y_a - y_b; both gradients have norm 1,
  // so the Sampson distance is |y_a - y_b| / sqrt(2).
  const cv::Matx33f F(0, 0, 0, 0, 0, -1, 0, 1, 0);
  EXPECT_NEAR(sampson_distance(F, {10, 5}, {30, 8}), 3.0 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(sampson_distance(F, {10, 5}, {-200, 5}), 0.0, 1e-7);
  EXPECT_NEAR(sampson_distance(F * 7.0f, {10, 5}, {30, 8}), 3.0 / std::sqrt(2.0), 1e-6);
  // Degenerate: F = 0 has no residual and no gradient.
  EXPECT_EQ(sampson_distance(cv::Matx33f::zeros(), {1, 2}, {3, 4}), 0.0f);
}

TEST(MatchSelect, FundamentalFromPosesHoldsForProjectedPoints) {
  const testkit::TwoViewScene s = testkit::make_two_view_scene(200, 5);
  const cv::Matx33f F = fundamental_from_poses(s.K, s.R_a, s.t_a, s.R_b, s.t_b);
  EXPECT_NEAR(cv::norm(F), 1.0, 1e-6);
  double worst = 0;
  for (std::size_t i = 0; i < s.pa.size(); ++i) {
    const cv::Vec3d xa(s.pa[i].x, s.pa[i].y, 1), xb(s.pb[i].x, s.pb[i].y, 1);
    const cv::Vec3d l = cv::Matx33d(F) * xa;
    // Point-to-line distance of x_b to F x_a, in pixels (pixels were rounded to float).
    worst = std::max(worst, std::abs(xb.dot(l)) / std::hypot(l[0], l[1]));
    EXPECT_LT(sampson_distance(F, s.pa[i], s.pb[i]), 1e-2f) << i;
  }
  EXPECT_LT(worst, 1e-2);
  // A point moved 5 px off its line gives a Sampson distance of a few pixels.
  const cv::Vec3d l = cv::Matx33d(F) * cv::Vec3d(s.pa[0].x, s.pa[0].y, 1);
  const double n = std::hypot(l[0], l[1]);
  const cv::Point2f off = s.pb[0] + cv::Point2f(float(5 * l[0] / n), float(5 * l[1] / n));
  EXPECT_GT(sampson_distance(F, s.pa[0], off), 2.0f);
  EXPECT_LT(sampson_distance(F, s.pa[0], off), 5.01f);
  // Swapping the views transposes F (up to sign).
  const cv::Matx33f Fba = fundamental_from_poses(s.K, s.R_b, s.t_b, s.R_a, s.t_a);
  EXPECT_LT(std::min(cv::norm(Fba - F.t()), cv::norm(Fba + F.t())), 1e-5);
}

TEST(MatchSelect, FundamentalFromPosesRejectsDegenerateInput) {
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1), I = cv::Matx33d::eye();
  auto code = [](const cv::Matx33d& k, const cv::Vec3d& ta, const cv::Vec3d& tb) {
    try {
      fundamental_from_poses(k, cv::Matx33d::eye(), ta, cv::Matx33d::eye(), tb);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("fundamental_from_poses"), std::string::npos);
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  EXPECT_EQ(code(K, {1, 2, 3}, {1, 2, 3}), ErrorCode::InvalidArgument);  // same centre
  EXPECT_EQ(code(cv::Matx33d::zeros(), {0, 0, 0}, {1, 0, 0}), ErrorCode::InvalidArgument);
  EXPECT_NO_THROW(fundamental_from_poses(K, I, {0, 0, 0}, I, {1, 0, 0}));
}

}  // namespace
}  // namespace uav
