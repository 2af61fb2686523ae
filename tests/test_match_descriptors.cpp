// match_descriptors: OpenCL (both kernel variants) vs fallback parity, hand cases, the tie
// rule, cv::BFMatcher reference, the epipolar filter, empty and bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <sstream>

#include "support/fresh_runtime.hpp"
#include "support/match_scene.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::random_mops_descriptors;
using testkit::random_sift_descriptors;

const int kCounts[] = {0, 1, 7, 500, 2000};
const int kDims[] = {64, 128, 3};

std::vector<KnnMatch> run(Runtime& rt, const cv::Mat& q, const cv::Mat& t,
                          const MatchParams& p = {}) {
  std::vector<KnnMatch> out;
  match_descriptors(rt, q, t, out, p);
  return out;
}

bool close(float a, float b, float rel) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

// Empty when the indices agree exactly and the distances within `rel`; else the first
// mismatching queries.
std::string knn_mismatch(const std::vector<KnnMatch>& a, const std::vector<KnnMatch>& b,
                         float rel = 1e-5f) {
  std::ostringstream s;
  if (a.size() != b.size()) {
    s << "sizes " << a.size() << " vs " << b.size();
    return s.str();
  }
  int bad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const KnnMatch &x = a[i], &y = b[i];
    if (x.query == y.query && x.best == y.best && x.second == y.second &&
        close(x.best_dist, y.best_dist, rel) && close(x.second_dist, y.second_dist, rel))
      continue;
    if (bad++ < 5)
      s << "query " << i << ": (" << x.query << ": " << x.best << " " << x.best_dist << ", "
        << x.second << " " << x.second_dist << ") vs (" << y.query << ": " << y.best << " "
        << y.best_dist << ", " << y.second << " " << y.second_dist << ")\n";
  }
  if (bad) s << bad << " of " << a.size() << " queries differ";
  return s.str();
}

struct EnvGuard {
  std::string name;
  EnvGuard(const char* n, const char* v) : name(n) { setenv(n, v, 1); }
  ~EnvGuard() { unsetenv(name.c_str()); }
};

cv::Mat descriptors(bool sift, int n, int dim, unsigned seed) {
  return sift ? random_sift_descriptors(n, dim, seed) : random_mops_descriptors(n, dim, seed);
}

void expect_parity_grid(Runtime& cl, const std::vector<int>& counts) {
  for (bool sift : {true, false})
    for (int dim : kDims)
      for (int nq : counts)
        for (int nt : counts) {
          SCOPED_TRACE(std::string(sift ? "sift" : "mops") + " D=" + std::to_string(dim) +
                       " Nq=" + std::to_string(nq) + " Nt=" + std::to_string(nt));
          const cv::Mat q = descriptors(sift, nq, dim, 11 + nq + dim);
          const cv::Mat t = descriptors(sift, nt, dim, 5 + nt * 3 + dim);
          EXPECT_EQ(knn_mismatch(run(cl, q, t), run(fallback_runtime(), q, t)), "");
        }
}

TEST(MatchOpenCL, ParityVectorKernel) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  EnvGuard g("UAV_MATCH_VARIANT", "vector");
  const auto vector = testkit::fresh_runtime(Backend::OpenCL);  // reads UAV_MATCH_VARIANT
  expect_parity_grid(*vector, std::vector<int>(std::begin(kCounts), std::end(kCounts)));
  EXPECT_GT(vector->stats().opencl_ops, 0u);
  EXPECT_EQ(vector->stats().fallback_ops, 0u);
}

// The GPU kernel (local-memory tiles), run on whatever device there is; smaller grid, since a
// CPU device runs it slowly.
TEST(MatchOpenCL, ParityTiledKernel) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  EnvGuard g("UAV_MATCH_VARIANT", "tiled");
  const auto tiled = testkit::fresh_runtime(Backend::OpenCL);  // reads UAV_MATCH_VARIANT
  expect_parity_grid(*tiled, {0, 1, 7, 300});
}

TEST(MatchOpenCL, ParityDefaultKernelPaddedRows) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  // Rows with a stride (ROIs of wider matrices) on the kernel the device picks.
  const cv::Mat qfull = random_sift_descriptors(613, 140, 3),
                tfull = random_sift_descriptors(777, 131, 4);
  const cv::Mat q = qfull(cv::Rect(5, 0, 128, 613)), t = tfull(cv::Rect(2, 0, 128, 777));
  ASSERT_FALSE(q.isContinuous());
  EXPECT_EQ(knn_mismatch(run(*cl, q, t), run(fallback_runtime(), q, t)), "");
}

// Ties: train rows 3, 7 and 9 equal the query; lower train row wins, the next is second.
void expect_ties_to_lower_row(Runtime& rt) {
  for (int dim : kDims) {
    cv::Mat t = random_mops_descriptors(40, dim, 9), q = t.row(3).clone();
    t.row(3).copyTo(t.row(7));
    t.row(3).copyTo(t.row(9));
    const std::vector<KnnMatch> m = run(rt, q, t);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].best, 3) << "D=" << dim;
    EXPECT_EQ(m[0].second, 7) << "D=" << dim;
    EXPECT_EQ(m[0].best_dist, 0.0f);
    EXPECT_EQ(m[0].second_dist, 0.0f);
  }
}

TEST(MatchFallback, TiesGoToTheLowerTrainRow) {
  expect_ties_to_lower_row(fallback_runtime());
}

TEST(MatchOpenCL, TiesGoToTheLowerTrainRow) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const char* variant : {"vector", "tiled"}) {
    SCOPED_TRACE(variant);
    EnvGuard g("UAV_MATCH_VARIANT", variant);
    expect_ties_to_lower_row(*cl);
  }
}

TEST(MatchFallback, IdenticalSetsMatchThemselves) {
  Runtime& rt = fallback_runtime();
  const cv::Mat d = random_sift_descriptors(300, 128, 21);
  const std::vector<KnnMatch> m = run(rt, d, d);
  ASSERT_EQ(m.size(), 300u);
  for (int i = 0; i < 300; ++i) {
    EXPECT_EQ(m[i].query, i);
    EXPECT_EQ(m[i].best, i);
    EXPECT_EQ(m[i].best_dist, 0.0f);
    EXPECT_NE(m[i].second, i);
    EXPECT_GT(m[i].second_dist, 0.0f);
  }
}

// Hand-built: train rows are far-apart spikes; query i is train row 2i+1 moved by 0.5 along one
// axis (planted nearest at distance 0.5); the second nearest is found in double by hand.
TEST(MatchFallback, PlantedNearestAndHandDistances) {
  Runtime& rt = fallback_runtime();
  const int dim = 64, n = 50;
  cv::Mat t = cv::Mat::zeros(2 * n, dim, CV_32FC1), q = cv::Mat::zeros(n, dim, CV_32FC1);
  for (int j = 0; j < 2 * n; ++j) t.at<float>(j, j % dim) = 10.0f + j;  // far apart
  for (int i = 0; i < n; ++i) {
    t.row(2 * i + 1).copyTo(q.row(i));
    q.at<float>(i, 63) += 0.5f;  // planted nearest at distance 0.5
  }
  const std::vector<KnnMatch> m = run(rt, q, t);
  for (int i = 0; i < n; ++i) {
    const int j = 2 * i + 1;
    EXPECT_EQ(m[i].best, j) << i;
    EXPECT_FLOAT_EQ(m[i].best_dist, 0.5f) << i;
    // Second: the train row with the smallest spike value other than j.
    double best2 = INFINITY;
    int arg2 = -1;
    for (int k = 0; k < 2 * n; ++k) {
      if (k == j) continue;
      double s = 0;
      for (int d = 0; d < dim; ++d) {
        const double e = double(q.at<float>(i, d)) - t.at<float>(k, d);
        s += e * e;
      }
      if (s < best2) best2 = s, arg2 = k;
    }
    EXPECT_EQ(m[i].second, arg2) << i;
    EXPECT_NEAR(m[i].second_dist, std::sqrt(best2), 1e-5 * std::sqrt(best2)) << i;
  }
}

void expect_matches_bfmatcher(Runtime& rt) {
  struct Case {
    bool sift;
    int nq, nt, dim;
  };
  for (const Case& c : {Case{true, 500, 700, 128}, Case{false, 300, 400, 64},
                        Case{true, 100, 120, 3}, Case{false, 20, 1, 64}}) {
    SCOPED_TRACE("Nq=" + std::to_string(c.nq) + " Nt=" + std::to_string(c.nt) +
                 " D=" + std::to_string(c.dim));
    const cv::Mat q = descriptors(c.sift, c.nq, c.dim, 31),
                  t = descriptors(c.sift, c.nt, c.dim, 32);
    const std::vector<KnnMatch> m = run(rt, q, t);
    std::vector<std::vector<cv::DMatch>> ref;
    cv::BFMatcher(cv::NORM_L2).knnMatch(q, t, ref, 2);
    ASSERT_EQ(m.size(), ref.size());
    int differ = 0;
    for (int i = 0; i < c.nq; ++i) {
      ASSERT_FALSE(ref[i].empty());
      differ += m[i].best != ref[i][0].trainIdx;
      EXPECT_NEAR(m[i].best_dist, ref[i][0].distance, 1e-5 * ref[i][0].distance + 1e-6) << i;
      if (ref[i].size() > 1) {
        differ += m[i].second != ref[i][1].trainIdx;
        EXPECT_NEAR(m[i].second_dist, ref[i][1].distance, 1e-5 * ref[i][1].distance + 1e-6);
      } else {
        EXPECT_EQ(m[i].second, -1);
      }
    }
    EXPECT_EQ(differ, 0);
  }
}

TEST(MatchFallback, MatchesOpenCVBFMatcher) {
  expect_matches_bfmatcher(fallback_runtime());
}

TEST(MatchOpenCL, MatchesOpenCVBFMatcher) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_bfmatcher(*cl);
}

// Epipolar scene: query = views of n points in a, train = their views in b (shuffled, with a
// slightly noisy descriptor) plus decoys: an exact copy of a query's descriptor placed far
// from its epipolar line, which wins without the filter.
struct EpipolarCase {
  testkit::TwoViewScene scene;
  cv::Mat q, t;
  std::vector<int> truth;  // train row of query i's point
  std::vector<int> decoy;  // train row of query i's decoy, -1 if none
  EpipolarFilter filter;
};

EpipolarCase make_epipolar_case(int n, int decoys, unsigned seed) {
  EpipolarCase c;
  c.scene = testkit::make_two_view_scene(n, seed);
  c.q = random_sift_descriptors(n, 128, seed + 1);
  cv::Mat noise(n, 128, CV_32FC1);
  cv::RNG rng(seed + 2);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.01);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  cv::randShuffle(order, 1.0, &rng);
  c.t.create(n + decoys, 128, CV_32FC1);
  c.truth.assign(n, -1);
  c.decoy.assign(n, -1);
  c.filter.F =
      fundamental_from_poses(c.scene.K, c.scene.R_a, c.scene.t_a, c.scene.R_b, c.scene.t_b);
  c.filter.query_points = c.scene.pa;
  c.filter.train_points.resize(n + decoys);
  for (int j = 0; j < n; ++j) {
    const int i = order[j];
    cv::Mat row = c.t.row(j);
    cv::add(c.q.row(i), noise.row(i), row);
    c.truth[i] = j;
    c.filter.train_points[j] = c.scene.pb[i];
  }
  for (int k = 0; k < decoys; ++k) {
    const int i = k, j = n + k;
    c.q.row(i).copyTo(c.t.row(j));
    c.decoy[i] = j;
    // 40 px off the true point, perpendicular to its epipolar line.
    const cv::Vec3f l = c.filter.F * cv::Vec3f(c.scene.pa[i].x, c.scene.pa[i].y, 1.0f);
    const float s = 40.0f / std::hypot(l[0], l[1]);
    c.filter.train_points[j] = c.scene.pb[i] + cv::Point2f(l[0] * s, l[1] * s);
  }
  return c;
}

double line_distance(const EpipolarFilter& f, int i, int j) {
  const cv::Matx33d F(f.F);
  const cv::Vec3d l = F * cv::Vec3d(f.query_points[i].x, f.query_points[i].y, 1.0);
  return std::abs(l[0] * f.train_points[j].x + l[1] * f.train_points[j].y + l[2]) /
         std::hypot(l[0], l[1]);
}

// The two nearest of every query by a direct loop over every train row: the same lines
// (double, rounded to float), the same float band test and distances as both backends.
void expect_band_search_exact(const EpipolarFilter& f, const cv::Mat& q, const cv::Mat& t) {
  MatchParams p;
  p.epipolar = &f;
  const std::vector<KnnMatch> got = run(fallback_runtime(), q, t, p);
  int seconds = 0;
  for (int i = 0; i < q.rows; ++i) {
    const cv::Matx33d F(f.F);
    const cv::Vec3d l = F * cv::Vec3d(f.query_points[i].x, f.query_points[i].y, 1.0);
    const double n = std::hypot(l[0], l[1]);
    const float a = float(l[0] / n), b = float(l[1] / n), c = float(l[2] / n);
    int best = -1, second = -1;
    float d_best = INFINITY, d_second = INFINITY;
    for (int j = 0; j < t.rows; ++j) {
      const float r = a * f.train_points[j].x + b * f.train_points[j].y + c;
      if (!(r <= f.max_distance_px && r >= -f.max_distance_px)) continue;
      float d2 = 0;
      for (int d = 0; d < q.cols; ++d) {
        const float e = q.at<float>(i, d) - t.at<float>(j, d);
        d2 += e * e;
      }
      if (best < 0 || d2 < d_best) {
        second = best, d_second = d_best;
        best = j, d_best = d2;
      } else if (second < 0 || d2 < d_second) {
        second = j, d_second = d2;
      }
    }
    seconds += second >= 0;
    ASSERT_EQ(got[i].best, best) << "query " << i;
    ASSERT_EQ(got[i].second, second) << "query " << i;
    if (best >= 0) {
      EXPECT_EQ(got[i].best_dist, std::sqrt(d_best)) << "query " << i;
    }
    if (second >= 0) {
      EXPECT_EQ(got[i].second_dist, std::sqrt(d_second)) << "query " << i;
    }
  }
  EXPECT_GT(seconds, q.rows / 2);  // the band holds candidates
}

// The fallback's band search (a grid of the train points from 256 rows on) against the direct
// loop, with train points off the image, at NaN or infinity; then with one point at 3e38 (one
// huge cell) and with the points' extent beyond float (no grid).
TEST(MatchFallback, EpipolarGridKeepsEveryCandidateOfTheBand) {
  const testkit::TwoViewScene scene = testkit::make_two_view_scene(700, 21);
  const int nq = 240, nt = 700, dim = 16;
  const cv::Mat q = random_mops_descriptors(nq, dim, 22), t = random_mops_descriptors(nt, dim, 23);
  EpipolarFilter f;
  f.F = fundamental_from_poses(scene.K, scene.R_a, scene.t_a, scene.R_b, scene.t_b);
  f.max_distance_px = 3.0f;
  f.query_points.assign(scene.pa.begin(), scene.pa.begin() + nq);
  f.train_points = scene.pb;
  f.train_points[5] = {NAN, 100.0f};
  f.train_points[6] = {INFINITY, 200.0f};
  f.train_points[7] = {-900.0f, 3000.0f};
  expect_band_search_exact(f, q, t);
  f.train_points[8] = {3e38f, 10.0f};
  expect_band_search_exact(f, q, t);
  f.train_points[9] = {-3e38f, 10.0f};
  expect_band_search_exact(f, q, t);
}

void expect_epipolar_filter(Runtime& rt) {
  const EpipolarCase c = make_epipolar_case(400, 60, 77);
  const std::vector<KnnMatch> plain = run(rt, c.q, c.t);
  for (int i = 0; i < 60; ++i) EXPECT_EQ(plain[i].best, c.decoy[i]) << i;
  MatchParams p;
  p.epipolar = &c.filter;
  const std::vector<KnnMatch> m = run(rt, c.q, c.t, p);
  int candidates = 0;
  for (int i = 0; i < 400; ++i) {
    EXPECT_EQ(m[i].best, c.truth[i]) << i;
    for (int j : {m[i].best, m[i].second})
      if (j >= 0) {
        ++candidates;
        EXPECT_LE(line_distance(c.filter, i, j), c.filter.max_distance_px + 1e-3) << i;
        EXPECT_NE(j, c.decoy[i]) << "the decoy passed the filter: query " << i;
      }
  }
  EXPECT_GT(candidates, 400);  // some seconds exist: the band is not empty around the truth
  // A zero-width band with points moved 1 px off their lines: no candidates at all.
  EpipolarFilter none = c.filter;
  none.max_distance_px = 0.0f;
  for (cv::Point2f& pt : none.train_points) pt.y += 1.0f;
  p.epipolar = &none;
  for (const KnnMatch& k : run(rt, c.q, c.t, p)) {
    EXPECT_EQ(k.best, -1);
    EXPECT_EQ(k.second, -1);
    EXPECT_TRUE(std::isinf(k.best_dist));
  }
}

TEST(MatchFallback, EpipolarFilterKeepsTrueMatchesDropsOffLine) {
  expect_epipolar_filter(fallback_runtime());
}

TEST(MatchOpenCL, EpipolarFilterKeepsTrueMatchesDropsOffLine) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_epipolar_filter(*cl);
}

TEST(MatchOpenCL, ParityEpipolar) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  for (const char* variant : {"vector", "tiled"})
    for (int n : {1, 7, 500}) {
      SCOPED_TRACE(std::string(variant) + " n=" + std::to_string(n));
      EnvGuard g("UAV_MATCH_VARIANT", variant);
      const auto forced = testkit::fresh_runtime(Backend::OpenCL);  // reads UAV_MATCH_VARIANT
      const EpipolarCase c = make_epipolar_case(n, n / 10, 100 + n);
      MatchParams p;
      p.epipolar = &c.filter;
      EXPECT_EQ(knn_mismatch(run(*forced, c.q, c.t, p), run(fallback_runtime(), c.q, c.t, p)), "");
    }
}

// The fallback's SSE2 and AVX2 paths (where the CPU has AVX2) give identical results.
TEST(MatchFallback, BaselineAndWideSimdAgreeExactly) {
  for (int dim : kDims)
    for (int n : {1, 7, 500}) {
      SCOPED_TRACE("D=" + std::to_string(dim) + " n=" + std::to_string(n));
      const cv::Mat q = random_mops_descriptors(n, dim, 40 + n),
                    t = random_mops_descriptors(n + 3, dim, 41);
      const std::vector<KnnMatch> wide = run(fallback_runtime(), q, t);
      EnvGuard g("UAV_MATCH_SIMD", "baseline");
      const auto baseline = testkit::fresh_runtime(Backend::Fallback);  // reads UAV_MATCH_SIMD
      EXPECT_EQ(knn_mismatch(run(*baseline, q, t), wide, 0.0f), "");
    }
  const EpipolarCase c = make_epipolar_case(300, 30, 8);
  MatchParams p;
  p.epipolar = &c.filter;
  const std::vector<KnnMatch> wide = run(fallback_runtime(), c.q, c.t, p);
  EnvGuard g("UAV_MATCH_SIMD", "baseline");
  const auto baseline = testkit::fresh_runtime(Backend::Fallback);  // reads UAV_MATCH_SIMD
  EXPECT_EQ(knn_mismatch(run(*baseline, c.q, c.t, p), wide, 0.0f), "");
}

TEST(MatchFallback, EmptyInputs) {
  Runtime& rt = fallback_runtime();
  const cv::Mat d = random_sift_descriptors(5, 128, 1);
  EXPECT_TRUE(run(rt, cv::Mat(), d).empty());
  EXPECT_TRUE(run(rt, cv::Mat(0, 128, CV_32FC1), d).empty());
  for (const cv::Mat& empty : {cv::Mat(), cv::Mat(0, 128, CV_32FC1), cv::Mat(0, 64, CV_32FC1)}) {
    const std::vector<KnnMatch> m = run(rt, d, empty);
    ASSERT_EQ(m.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(m[i].query, i);
      EXPECT_EQ(m[i].best, -1);
      EXPECT_EQ(m[i].second, -1);
    }
  }
  // One train row: a best, no second.
  const std::vector<KnnMatch> one = run(rt, d, d.row(2));
  for (const KnnMatch& k : one) {
    EXPECT_EQ(k.best, 0);
    EXPECT_EQ(k.second, -1);
    EXPECT_TRUE(std::isinf(k.second_dist));
  }
}

TEST(MatchFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  const cv::Mat q = random_sift_descriptors(6, 128, 1), t = random_sift_descriptors(8, 128, 2);
  auto message_of = [&](const cv::Mat& a, const cv::Mat& b, const MatchParams& p) {
    std::vector<KnnMatch> out;
    try {
      match_descriptors(rt, a, b, out, p);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("match_descriptors"), std::string::npos) << e.what();
      return std::string(e.what());
    }
    return std::string("did not throw");
  };
  auto has = [](const std::string& s, const char* word) {
    return s.find(word) != std::string::npos ? ::testing::AssertionSuccess()
                                             : ::testing::AssertionFailure() << s;
  };
  const MatchParams none;
  EXPECT_TRUE(has(message_of(cv::Mat(6, 128, CV_64FC1, 0.0), t, none), "query"));
  EXPECT_TRUE(has(message_of(q, cv::Mat(8, 64, CV_32FC2, 0.0f), none), "train"));
  EXPECT_TRUE(has(message_of(q, random_sift_descriptors(8, 64, 3), none), "D ="));
  cv::Mat nan_q = q.clone();
  nan_q.at<float>(2, 5) = NAN;
  EXPECT_TRUE(has(message_of(nan_q, t, none), "query"));
  cv::Mat inf_t = t.clone();
  inf_t.at<float>(7, 0) = INFINITY;
  EXPECT_TRUE(has(message_of(q, inf_t, none), "train"));

  EpipolarFilter f;
  f.F = cv::Matx33f(0, 0, 0, 0, 0, -1, 0, 1, 0);
  f.query_points.resize(6);
  f.train_points.resize(8);
  MatchParams p;
  p.epipolar = &f;
  EXPECT_EQ(run(rt, q, t, p).size(), 6u);  // the valid filter passes
  f.query_points.resize(5);
  EXPECT_TRUE(has(message_of(q, t, p), "query_points"));
  f.query_points.resize(6);
  f.train_points.resize(9);
  EXPECT_TRUE(has(message_of(q, t, p), "train_points"));
  f.train_points.resize(8);
  f.F(1, 1) = NAN;
  EXPECT_TRUE(has(message_of(q, t, p), "epipolar.F"));
  f.F(1, 1) = 0;
  for (float bad : {-1.0f, NAN, INFINITY}) {
    f.max_distance_px = bad;
    EXPECT_TRUE(has(message_of(q, t, p), "max_distance_px"));
  }
}

}  // namespace
}  // namespace uav
