// sad_disparity: OpenCL vs fallback parity, hand-checked shifts and geometry, cv::StereoBM
// reference, bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <thread>

#include "support/fresh_runtime.hpp"
#include "support/stereo_pair.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/sad_disparity.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::GridSize;
using testkit::parity_sizes;
using testkit::stereo_pair;

cv::Mat run(Runtime& rt, const cv::Mat& l, const cv::Mat& r, const SadParams& p) {
  cv::Mat d;
  sad_disparity(rt, l, r, d, p);
  return d;
}

SadParams params(int ndisp, int mindisp, int block, int cap, int tex, int uniq, int lr, bool sub) {
  SadParams p;
  p.num_disparities = ndisp;
  p.min_disparity = mindisp;
  p.block_size = block;
  p.prefilter_cap = cap;
  p.texture_threshold = tex;
  p.uniqueness_ratio = uniq;
  p.lr_max_diff = lr;
  p.subpixel = sub;
  return p;
}

std::string describe(const SadParams& p) {
  return "D=" + std::to_string(p.num_disparities) + " m=" + std::to_string(p.min_disparity) +
         " k=" + std::to_string(p.block_size) + " cap=" + std::to_string(p.prefilter_cap) +
         " tex=" + std::to_string(p.texture_threshold) +
         " uniq=" + std::to_string(p.uniqueness_ratio) + " lr=" + std::to_string(p.lr_max_diff) +
         " sub=" + std::to_string(p.subpixel);
}

// Awkward parameter sets: prefilter on/off, left-right check on/off, sub-pixel on/off,
// negative and positive min_disparity, D not a multiple of 16, 16- and 32-bit costs.
struct Case {
  SadParams p;
  bool large;  ///< also run at 1280x720
};
const std::vector<Case>& cases() {
  static const std::vector<Case> c{
      {params(64, 0, 9, 31, 10, 15, 1, true), true},
      {params(16, 0, 5, 0, 0, 0, -1, false), true},
      {params(21, -8, 7, 15, 20, 5, 0, true), false},
      {params(37, 3, 17, 63, 0, 0, 2, true), false},  // 17^2 * 126 > 32767: int costs
      {params(5, 0, 31, 0, 100, 10, 1, false), false},
      {params(1, 2, 3, 31, 0, 25, 0, true), false},
  };
  return c;
}

TEST(SadDisparityOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  unsigned seed = 1;
  for (const auto& s : parity_sizes())
    for (const auto& c : cases()) {
      if (s.width >= 1280 && !c.large) continue;
      SCOPED_TRACE(s.name() + " " + describe(c.p));
      const int d0 = c.p.min_disparity;
      auto pair = stereo_pair(s, ++seed, {d0 + 3, d0 + c.p.num_disparities / 2, d0 + 1}, 4);
      EXPECT_EQ(testkit::exact_mismatch(run(*cl, pair.left, pair.right, c.p),
                                        run(fallback_runtime(), pair.left, pair.right, c.p)),
                "");
    }
  EXPECT_GT(cl->stats().opencl_ops, 0u);
  EXPECT_EQ(cl->stats().fallback_ops, 0u);
}

/// Sets an environment variable for one scope.
struct EnvGuard {
  std::string name;
  EnvGuard(const char* n, const char* v) : name(n) { setenv(n, v, 1); }
  ~EnvGuard() { unsetenv(name.c_str()); }
};

// The GPU layout (one work-item per column, local memory, atomics), forced on this device.
TEST(SadDisparityOpenCL, ColumnsLayoutParity) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  EnvGuard layout("UAV_SAD_LAYOUT", "columns");
  const auto columns = testkit::fresh_runtime(Backend::OpenCL);  // reads UAV_SAD_LAYOUT
  unsigned seed = 40;
  for (const GridSize& s : {GridSize{64, 48, true}, GridSize{333, 97, false}})
    for (int i : {2, 3}) {  // 16- and 32-bit costs, m < 0 and m > 0, D not a multiple of 16
      const Case& c = cases()[i];
      SCOPED_TRACE(s.name() + " " + describe(c.p));
      const int d0 = c.p.min_disparity;
      auto pair = stereo_pair(s, ++seed, {d0 + 2, d0 + c.p.num_disparities / 2, d0}, 4);
      EXPECT_EQ(testkit::exact_mismatch(run(*columns, pair.left, pair.right, c.p),
                                        run(fallback_runtime(), pair.left, pair.right, c.p)),
                "");
    }
}

TEST(SadDisparityOpenCL, ParityUnrelatedImages) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  // Random, unrelated views: ties and near-ties everywhere, most pixels rejected.
  const GridSize s{203, 61, false};
  for (const auto& c : cases()) {
    SCOPED_TRACE(describe(c.p));
    cv::Mat l = testkit::random_image(s, CV_8UC1, 5), r = testkit::random_image(s, CV_8UC1, 6);
    EXPECT_EQ(testkit::exact_mismatch(run(*cl, l, r, c.p), run(fallback_runtime(), l, r, c.p)), "");
  }
}

// Every pixel of the valid region recovers the shift exactly; every other one is invalid.
void expect_recovers_shift(Runtime& rt) {
  const GridSize s{160, 48, false};
  for (int shift : {0, 7, 30}) {
    auto pair = stereo_pair(s, 11 + shift, {shift}, 0);
    SadParams p = params(32, 0, 9, 31, 10, 15, 0, false);
    const cv::Mat d = run(rt, pair.left, pair.right, p);
    const int r = 4, xlo = r + 31, xhi = s.width - 1 - r;
    int wrong = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const bool inside = y >= r && y < s.height - r && x >= xlo && x <= xhi;
        wrong += d.at<short>(y, x) != (inside ? shift * 16 : -16);
      }
    EXPECT_EQ(wrong, 0) << "shift " << shift;
    // Sub-pixel on: the vertex lies within half a pixel of the exact match.
    p.subpixel = true;
    const cv::Mat ds = run(rt, pair.left, pair.right, p);
    for (int y = r; y < s.height - r; ++y)
      for (int x = xlo; x <= xhi; ++x) {
        const int v = ds.at<short>(y, x);
        ASSERT_LE(std::abs(v - shift * 16), 8) << x << "," << y << " shift " << shift;
      }
  }
}

TEST(SadDisparityFallback, RecoversKnownShift) {
  expect_recovers_shift(fallback_runtime());
}

TEST(SadDisparityOpenCL, RecoversKnownShift) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_recovers_shift(*cl);
}

TEST(SadDisparityFallback, NegativeMinDisparityAndStrips) {
  // Strips at -5, 12 and 3 with m = -6, D = 20: interiors of the strips are exact.
  const GridSize s{240, 40, false};
  auto pair = stereo_pair(s, 3, {-5, 12, 3}, 0);
  const SadParams p = params(20, -6, 7, 31, 0, 10, 1, false);
  const cv::Mat d = run(fallback_runtime(), pair.left, pair.right, p);
  const int expected[] = {-5, 12, 3};
  for (int k = 0; k < 3; ++k) {
    // Left pixels whose match lies in the middle half of right strip k.
    const int d_k = expected[k];
    int checked = 0;
    for (int xr = k * 80 + 20; xr < k * 80 + 60; ++xr) {
      const int x = xr + d_k;
      if (x < 3 + 13 || x > s.width - 1 - 3 - 6) continue;
      for (int y = 3; y < s.height - 3; ++y) {
        ASSERT_EQ(d.at<short>(y, x), d_k * 16) << x << "," << y;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0);
  }
}

TEST(SadDisparityFallback, GeometryTextureUniquenessOnFlatImages) {
  Runtime& rt = fallback_runtime();
  const cv::Mat flat(30, 50, CV_8UC1, cv::Scalar(90));
  // No checks: every cost is 0, the smallest disparity wins (m = 2), exactly on the valid
  // region x in [r + m + D - 1, W - 1 - r], y in [r, H - 1 - r].
  const SadParams p = params(6, 2, 5, 31, 0, 0, 0, true);
  const cv::Mat d = run(rt, flat, flat, p);
  for (int y = 0; y < flat.rows; ++y)
    for (int x = 0; x < flat.cols; ++x) {
      const bool inside = y >= 2 && y <= 27 && x >= 2 + 7 && x <= 47;
      ASSERT_EQ(d.at<short>(y, x), inside ? 32 : 16) << x << "," << y;
    }
  // Texture 0 < 1: all invalid. Every cost tied: not unique, all invalid.
  SadParams tex = p;
  tex.texture_threshold = 1;
  EXPECT_EQ(cv::countNonZero(run(rt, flat, flat, tex) != 16), 0);
  SadParams uniq = p;
  uniq.uniqueness_ratio = 1;
  EXPECT_EQ(cv::countNonZero(run(rt, flat, flat, uniq) != 16), 0);
  // Too small for any window: all invalid, no crash.
  for (cv::Size sz : {cv::Size(1, 1), cv::Size(7, 5), cv::Size(11, 3)}) {
    const cv::Mat t(sz, CV_8UC1, cv::Scalar(5));
    EXPECT_EQ(cv::countNonZero(run(rt, t, t, SadParams{}) != -16), 0) << sz;
  }
}

TEST(SadDisparityFallback, LeftRightCheckInvalidatesOcclusions) {
  // Background at 4, a foreground strip at 20 in the middle of the right view: left pixels
  // just left of the strip see background the right view hides (occluded).
  const GridSize s{200, 40, false};
  auto pair = stereo_pair(s, 9, {4, 20, 4}, 2);
  SadParams p = params(32, 0, 7, 31, 0, 0, -1, false);
  const cv::Mat off = run(fallback_runtime(), pair.left, pair.right, p);
  p.lr_max_diff = 0;
  const cv::Mat on = run(fallback_runtime(), pair.left, pair.right, p);
  int newly_invalid = 0, wrong_kept = 0;
  for (int y = 3; y < s.height - 3; ++y)
    for (int x = 38; x < s.width - 3; ++x) {
      const int a = off.at<short>(y, x), b = on.at<short>(y, x);
      if (b != -16) {
        ASSERT_EQ(a, b);  // the check only removes pixels
      }
      newly_invalid += a != -16 && b == -16;
      wrong_kept += b != -16 && b != 64 && b != 320;
    }
  EXPECT_GT(newly_invalid, 100);  // the occluded band, about 16 columns
  EXPECT_LT(wrong_kept, 40);
}

TEST(SadDisparityFallback, SubpixelFollowsFractionalShift) {
  // A smooth texture shifted by 2.5 px: the parabola vertex lies near 40 (x16).
  const int w = 200, h = 30;
  cv::Mat big = testkit::random_image({2 * w + 20, h, false}, CV_8UC1, 21);
  cv::GaussianBlur(big, big, cv::Size(9, 9), 2.0);
  cv::Mat left, right;
  cv::resize(big(cv::Rect(0, 0, 2 * w, h)), left, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  cv::resize(big(cv::Rect(5, 0, 2 * w, h)), right, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  const cv::Mat d = run(fallback_runtime(), left, right, params(8, 0, 11, 31, 0, 0, -1, true));
  std::vector<int> v;
  for (int y = 5; y < h - 5; ++y)
    for (int x = 20; x < w - 10; ++x) v.push_back(d.at<short>(y, x));
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  EXPECT_NEAR(v[v.size() / 2], 40, 3);
}

// Both backends agree with cv::StereoBM (same prefilter, block, range, checks) on the
// integer disparity of pixels both find.
void expect_matches_stereobm(Runtime& rt) {
  const GridSize s{320, 96, false};
  auto pair = stereo_pair(s, 17, {6, 25, 13}, 3);
  const SadParams p = params(48, 0, 9, 31, 10, 15, 1, true);
  const cv::Mat ours = run(rt, pair.left, pair.right, p);
  auto bm = cv::StereoBM::create(48, 9);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterCap(31);
  bm->setTextureThreshold(10);
  bm->setUniquenessRatio(15);
  bm->setDisp12MaxDiff(1);
  cv::Mat ref;
  bm->compute(pair.left, pair.right, ref);
  int both = 0, agree = 0, ours_valid = 0, ref_valid = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const int a = ours.at<short>(y, x), b = ref.at<short>(y, x);
      ours_valid += a >= 0;
      ref_valid += b >= 0;
      if (a < 0 || b < 0) continue;
      ++both;
      agree += (a + 8) >> 4 == (b + 8) >> 4;
    }
  EXPECT_GT(both, ref_valid * 9 / 10);
  EXPECT_GE(agree, both * 99 / 100) << agree << " of " << both;
  EXPECT_GT(ours_valid, s.width * s.height * 6 / 10);
}

TEST(SadDisparityFallback, MatchesStereoBM) {
  expect_matches_stereobm(fallback_runtime());
}

TEST(SadDisparityOpenCL, MatchesStereoBM) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  expect_matches_stereobm(*cl);
}

TEST(SadDisparityFallback, ResultIndependentOfRowBands) {
  // A crop is split into other row bands (threads) than the whole image; the rows whose
  // windows and prefilter rows lie inside the crop must not change.
  const GridSize s{300, 200, false};
  auto pair = stereo_pair(s, 23, {10, 3}, 5);
  const SadParams p = params(24, 0, 9, 31, 10, 15, 1, true);
  const cv::Mat whole = run(fallback_runtime(), pair.left, pair.right, p);
  const cv::Mat top =
      run(fallback_runtime(), pair.left.rowRange(0, 120), pair.right.rowRange(0, 120), p);
  EXPECT_EQ(testkit::exact_mismatch(top.rowRange(0, 115), whole.rowRange(0, 115)), "");
}

TEST(SadDisparityFallback, ConcurrentCallsAgree) {
  // Four threads share the runtime and the fallback's thread pool.
  const GridSize s{200, 150, false};
  auto pair = stereo_pair(s, 31, {5, 17}, 3);
  const SadParams p = params(32, 0, 7, 31, 10, 10, 1, true);
  const cv::Mat expected = run(fallback_runtime(), pair.left, pair.right, p);
  std::vector<cv::Mat> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 5; ++i) got[t] = run(fallback_runtime(), pair.left, pair.right, p);
    });
  for (auto& t : threads) t.join();
  for (const cv::Mat& g : got) EXPECT_EQ(testkit::exact_mismatch(g, expected), "");
}

TEST(SadDisparityFallback, RejectsBadInput) {
  Runtime& rt = fallback_runtime();
  const cv::Mat ok(16, 40, CV_8UC1, cv::Scalar(3));
  auto check = [&](const cv::Mat& l, const cv::Mat& r, const SadParams& p, const char* arg) {
    cv::Mat out;
    try {
      sad_disparity(rt, l, r, out, p);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("sad_disparity"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  const SadParams p;
  check(cv::Mat(), ok, p, "left");
  check(ok, cv::Mat(), p, "right");
  check(cv::Mat(16, 40, CV_8UC3), ok, p, "left");
  check(ok, cv::Mat(16, 40, CV_16UC1), p, "right");
  check(ok, cv::Mat(16, 41, CV_8UC1), p, "right");
  auto with = [&](auto set) {
    SadParams q;
    set(q);
    return q;
  };
  check(ok, ok, with([](SadParams& q) { q.num_disparities = 0; }), "num_disparities");
  check(ok, ok, with([](SadParams& q) { q.num_disparities = 257; }), "num_disparities");
  check(ok, ok, with([](SadParams& q) { q.min_disparity = 2000; }), "min_disparity");
  check(ok, ok, with([](SadParams& q) { q.block_size = 4; }), "block_size");
  check(ok, ok, with([](SadParams& q) { q.block_size = 1; }), "block_size");
  check(ok, ok, with([](SadParams& q) { q.block_size = 33; }), "block_size");
  check(ok, ok, with([](SadParams& q) { q.prefilter_cap = 64; }), "prefilter_cap");
  check(ok, ok, with([](SadParams& q) { q.prefilter_cap = -1; }), "prefilter_cap");
  check(ok, ok, with([](SadParams& q) { q.texture_threshold = -1; }), "texture_threshold");
  check(ok, ok, with([](SadParams& q) { q.uniqueness_ratio = 101; }), "uniqueness_ratio");
  check(ok, ok, with([](SadParams& q) { q.lr_max_diff = 256; }), "lr_max_diff");
  cv::Mat alias = ok;
  EXPECT_THROW(sad_disparity(rt, ok, ok, alias, p), Error);
}

}  // namespace
}  // namespace uav
