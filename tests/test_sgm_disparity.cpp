// sgm_disparity: OpenCL vs fallback parity, hand-made cases (fronto-parallel plane, step
// edge, a textureless band that aggregation must fill, a flat face that keeps its own edges'
// disparity with edge-aware P2, no blind strip at the left border, no match taken at the
// right image's border column for a pixel whose match is out of view),
// cv::StereoSGBM as a reference, bad input.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "fallback/sgm_lanes.hpp"
#include "fallback/subpixel.hpp"
#include "support/stereo_pair.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/sgm_disparity.hpp"
#include "util/parallel.hpp"

namespace uav {
namespace {

using testkit::fallback_runtime;
using testkit::GridSize;
using testkit::parity_sizes;
using testkit::stereo_pair;

cv::Mat run(Runtime& rt, const cv::Mat& l, const cv::Mat& r, const SgmParams& p) {
  cv::Mat d;
  sgm_disparity(rt, l, r, d, p);
  return d;
}

SgmParams params(int ndisp, int mindisp, int cw, int ch, int paths, int p1, int p2, int edge,
                 int uniq, int lr, bool sub, bool median) {
  SgmParams p;
  p.num_disparities = ndisp;
  p.min_disparity = mindisp;
  p.census_width = cw;
  p.census_height = ch;
  p.paths = paths;
  p.p1 = p1;
  p.p2 = p2;
  p.p2_edge = edge;
  p.uniqueness_ratio = uniq;
  p.lr_max_diff = lr;
  p.subpixel = sub;
  p.median = median;
  return p;
}

std::string describe(const SgmParams& p) {
  return "D=" + std::to_string(p.num_disparities) + " m=" + std::to_string(p.min_disparity) +
         " census=" + std::to_string(p.census_width) + "x" + std::to_string(p.census_height) +
         " paths=" + std::to_string(p.paths) + " P1=" + std::to_string(p.p1) +
         " P2=" + std::to_string(p.p2) + " edge=" + std::to_string(p.p2_edge) +
         " floor=" + std::to_string(p.p2_edge_floor) +
         " uniq=" + std::to_string(p.uniqueness_ratio) + " lr=" + std::to_string(p.lr_max_diff) +
         " sub=" + std::to_string(p.subpixel) + " median=" + std::to_string(p.median) +
         " t=" + std::to_string(p.census_threshold);
}

// Awkward parameter sets: 4 and 8 paths, D not a multiple of 16, negative and positive
// min_disparity, edge-aware P2, checks on and off, small and one-row census windows.
struct Case {
  SgmParams p;
  bool large;  ///< also run at 1280x720
};
const std::vector<Case>& cases() {
  static const std::vector<Case> c{
      {SgmParams{}, true},
      {params(128, 0, 9, 7, 8, 10, 120, 0, 10, 1, true, true), false},
      {[] {
         SgmParams p = params(21, -8, 5, 5, 4, 8, 96, 16, 5, 0, true, false);
         p.p2_edge_floor = 40;
         return p;
       }(),
       false},
      {params(37, 3, 7, 1, 8, 4, 4, 32, 0, -1, false, true), false},
      {params(1, 2, 1, 1, 4, 1, 4000, 0, 25, 2, true, true), false},
      {[] {
         SgmParams p = params(16, 0, 3, 9, 4, 20, 60, 8, 100, 0, false, false);
         p.p2_edge_floor = 30;
         return p;
       }(),
       false},
      {[] {
         SgmParams p = params(40, 0, 9, 7, 8, 10, 120, 8, 5, 3, true, true);
         p.p2_edge_floor = 50;
         return p;
       }(),
       false},
      {[] {
         SgmParams p = params(48, 0, 9, 7, 8, 10, 120, 0, 5, 3, true, true);
         p.census_threshold = 3;
         return p;
       }(),
       false},
  };
  return c;
}

TEST(SgmDisparityOpenCL, ParityExact) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  unsigned seed = 11;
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
}

// A constant image: every census code is 0, every cost 0, so every pixel ties over all its
// lanes and takes the smallest; both backends agree on the degenerate case too.
TEST(SgmDisparityOpenCL, ParityOnFlatImage) {
  UAV_OPENCL_RUNTIME_OR_SKIP(cl);
  const cv::Mat flat(37, 53, CV_8UC1, cv::Scalar(90));
  for (int paths : {4, 8}) {
    SgmParams p;
    p.paths = paths;
    p.num_disparities = 24;
    EXPECT_EQ(
        testkit::exact_mismatch(run(*cl, flat, flat, p), run(fallback_runtime(), flat, flat, p)),
        "");
  }
}

/// Share of the pixels in `roi` whose disparity is within tol16 / 16 px of `want` px.
double share_near(const cv::Mat& disp16, cv::Rect roi, double want, int tol16) {
  int ok = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x)
      ok += std::abs(disp16.at<short>(y, x) - int(std::lround(want * 16))) <= tol16;
  return double(ok) / roi.area();
}

TEST(SgmDisparity, FrontoParallelPlane) {
  const GridSize s{160, 96, false};
  for (int paths : {4, 8}) {
    SgmParams p;
    p.paths = paths;
    p.num_disparities = 32;
    auto pair = stereo_pair(s, 5, {9}, 2);
    const cv::Mat d = run(fallback_runtime(), pair.left, pair.right, p);
    // Everything whose match has a whole census window in the right view (x >= 9 + 4) is
    // 9 px within half a pixel, nearly all within a quarter pixel.
    const cv::Rect seen(13, 0, s.width - 13, s.height);
    EXPECT_GT(share_near(d, seen, 9, 8), 0.995) << paths;
    EXPECT_GT(share_near(d, seen, 9, 4), 0.98) << paths;
  }
}

TEST(SgmDisparity, StepEdge) {
  const GridSize s{192, 64, false};
  auto pair = stereo_pair(s, 6, {20, 6}, 2);  // left half 20 px, right half 6 px
  const cv::Mat d = run(fallback_runtime(), pair.left, pair.right, SgmParams{});
  // Away from the edge (x = 96 in the right view, 116 / 102 in the left) both are exact.
  EXPECT_GT(share_near(d, cv::Rect(24, 0, 80, s.height), 20, 4), 0.98);
  EXPECT_GT(share_near(d, cv::Rect(120, 0, 70, s.height), 6, 4), 0.98);
}

// A textureless horizontal band (rows 24..39) between textured ones, all on one 12 px plane:
// the band's own costs are all 0; the vertical paths carry the plane into it.
// The band is filled with a constant P2 and with P2 reduced across intensity edges (g 8, the
// pipeline's default) alike. With g 8 it had read 0-0.75 px: on the noise every step's P2'
// falls to P1, so the vertical paths carry little of the textured rows' disparity into the
// band, and the horizontal path from the left border favoured the small disparities it saw
// valid first (the lanes out of view had a fixed cost of 64). Out-of-view lanes now take the
// distance to the right image's border column, and carry no such preference.
TEST(SgmDisparity, FillsTexturelessBand) {
  const GridSize s{160, 64, false};
  auto pair = stereo_pair(s, 7, {12}, 0);
  pair.left.rowRange(24, 40).setTo(128);
  pair.right.rowRange(24, 40).setTo(128);
  const cv::Rect band(16, 28, s.width - 16, 8);
  for (int g : {0, 8}) {
    SgmParams p;
    p.p2_edge = g;
    EXPECT_GT(share_near(run(fallback_runtime(), pair.left, pair.right, p), band, 12, 8), 0.95)
        << "p2_edge " << g;
    // The band alone, without the textured rows around it, cannot be matched (all sums tie):
    // the fill above comes from aggregation.
    EXPECT_LT(share_near(run(fallback_runtime(), pair.left(cv::Rect(0, 28, 160, 8)),
                             pair.right(cv::Rect(0, 28, 160, 8)), p),
                         cv::Rect(16, 0, 144, 8), 12, 8),
              0.05)
        << "p2_edge " << g;
  }
}

// A flat square (grey 200, every census bit 0 inside) at 16 px in front of a blurred textured
// plane at 6 px: with P2 reduced across intensity edges (p2_edge 8) the paths that cross into
// it change disparity at its edges, so the face keeps the disparity its own edges match; with a
// constant P2 (p2_edge 0, the op's default) it takes the plane's from the paths that come from
// it (on this pair 13-25 % of the face within 1 px of 16). A floor on P2' (p2_edge_floor) gives
// some of that back: at 60 the face keeps 74-88 %.
TEST(SgmDisparity, FlatFaceKeepsItsOwnEdgesDisparity) {
  const int w = 128, h = 96, side = 48, d_plane = 6, d_face = 16;
  for (int seed : {3, 9}) {
    cv::Mat texture(h, w, CV_8UC1);
    cv::RNG rng{std::uint64_t(seed)};
    rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(texture, texture, cv::Size(5, 5), 1.0);
    cv::Mat left(h, w, CV_8UC1), right = texture.clone();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        left.at<uchar>(y, x) = texture.at<uchar>(y, std::max(0, x - d_plane));
    const cv::Rect face((w - side) / 2, (h - side) / 2, side, side);
    left(face).setTo(200);
    right(face - cv::Point(d_face, 0)).setTo(200);
    SgmParams p;
    p.num_disparities = 32;
    p.p2_edge = 8;
    const cv::Rect inside(face.x + 2, face.y + 2, side - 4, side - 4);
    EXPECT_GT(share_near(run(fallback_runtime(), left, right, p), inside, d_face, 16), 0.97)
        << seed;
    p.p2_edge_floor = 60;  // between the two
    const double floored = share_near(run(fallback_runtime(), left, right, p), inside, d_face, 16);
    EXPECT_GT(floored, 0.6) << seed;
    EXPECT_LT(floored, 0.95) << seed;
    p.p2_edge_floor = 0;
    p.p2_edge = 0;
    EXPECT_LT(share_near(run(fallback_runtime(), left, right, p), inside, d_face, 16), 0.5) << seed;
  }
}

// Columns left of the largest searched disparity are measured with the disparities that fit.
TEST(SgmDisparity, NoBlindStripAtTheLeftBorder) {
  const GridSize s{200, 48, false};
  auto pair = stereo_pair(s, 8, {5}, 1);
  SgmParams p;
  p.num_disparities = 96;
  const cv::Mat d = run(fallback_runtime(), pair.left, pair.right, p);
  EXPECT_GT(share_near(d, cv::Rect(8, 2, 88, s.height - 4), 5, 4), 0.97);
  // Pixels that no disparity reaches (x < m) are invalid.
  p.min_disparity = 4;
  p.num_disparities = 16;
  const cv::Mat dm = run(fallback_runtime(), pair.left, pair.right, p);
  for (int y = 1; y < s.height - 1; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(dm.at<short>(y, x), (4 - 1) * 16) << x << "," << y;
}

// A 20 px plane: pixels x < 20 have their match left of the right image. Their lanes out of
// view take the right border column's distance (step 2), the same as the last valid lane, so
// that lane would win there; the border rule (step 4) leaves them invalid. Without it about 11 %
// of these columns read their own x, a surface ever nearer towards the border (on the EuRoC
// clip the standing vehicle's map grew from them).
TEST(SgmDisparity, MatchOutOfViewIsNotTakenAtTheRightBorderColumn) {
  const GridSize s{160, 64, false};
  auto pair = stereo_pair(s, 10, {20}, 1);
  for (int paths : {4, 8}) {
    SgmParams p;
    p.num_disparities = 64;
    p.paths = paths;
    const cv::Mat d = run(fallback_runtime(), pair.left, pair.right, p);
    int at_border = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < 20; ++x) {
        const int v = d.at<short>(y, x);
        at_border += v >= 0 && std::abs(v - 16 * x) < 16 * (p.census_width / 4);
      }
    EXPECT_LT(at_border, s.height * 20 / 50) << paths;
    EXPECT_GT(share_near(d, cv::Rect(24, 0, s.width - 24, s.height), 20, 8), 0.99) << paths;
  }
}

// Against cv::StereoSGBM on a blurred, noisy two-plane pair: at least as many pixels within
// 1 px of the truth.
TEST(SgmDisparity, AtLeastAsGoodAsStereoSGBM) {
  const GridSize s{320, 120, false};
  auto pair = stereo_pair(s, 9, {30, 12}, 6, 1.5);
  SgmParams p;
  p.num_disparities = 48;
  const cv::Mat ours = run(fallback_runtime(), pair.left, pair.right, p);
  auto sgbm =
      cv::StereoSGBM::create(0, 48, 5, 8 * 25, 32 * 25, 1, 63, 10, 0, 0, cv::StereoSGBM::MODE_SGBM);
  cv::Mat theirs;
  sgbm->compute(pair.left, pair.right, theirs);
  const cv::Rect a(40, 4, 110, s.height - 8), b(190, 4, 125, s.height - 8);
  const double our_share = share_near(ours, a, 30, 16) + share_near(ours, b, 12, 16);
  const double their_share = share_near(theirs, a, 30, 16) + share_near(theirs, b, 12, 16);
  EXPECT_GE(our_share, their_share - 0.01) << our_share << " vs " << their_share;
  EXPECT_GT(our_share, 1.9);
}

TEST(SgmDisparity, ResultDoesNotDependOnThreads) {
  auto pair = stereo_pair({301, 97, false}, 10, {17, 3, 30}, 3);
  SgmParams p;
  p.paths = 8;
  const cv::Mat many = run(fallback_runtime(), pair.left, pair.right, p);
  cv::Mat one;
  {
    util::ScopedThreadBudget budget(1);
    one = run(fallback_runtime(), pair.left, pair.right, p);
  }
  EXPECT_EQ(testkit::exact_mismatch(many, one), "");
}

// The fallback's stages with explicit versions (the 4-path byte aggregation and the select, in
// AVX-512, AVX2 and baseline versions) give the same disparities in every version this CPU
// can run, on the awkward cases (pad lanes, 1 to 8 vectors, checks on and off).
TEST(SgmDisparity, InstructionSetVersionsAgree) {
  const int top = fallback::sgm::isa_level();
  if (top == 0) GTEST_SKIP() << "this CPU runs only the baseline version: nothing to compare";
  std::vector<Case> all = cases();
  for (int d : {64, 100, 128, 256}) {  // 2, 4 (pad lanes), 4 and 8 byte vectors; NV 4..16
    SgmParams p;
    p.num_disparities = d;
    all.push_back({p, false});
  }
  auto pair = stereo_pair({331, 83, false}, 40, {23, 5, 60}, 5);
  for (const Case& c : all) {
    fallback::sgm::isa_level_cap() = -1;
    const cv::Mat native = run(fallback_runtime(), pair.left, pair.right, c.p);
    for (int level : {0, 3}) {
      if (level >= top) continue;
      fallback::sgm::isa_level_cap() = level;
      const cv::Mat capped = run(fallback_runtime(), pair.left, pair.right, c.p);
      fallback::sgm::isa_level_cap() = -1;
      EXPECT_EQ(testkit::exact_mismatch(native, capped), "")
          << describe(c.p) << " level " << level << " against " << top;
    }
  }
}

// The select's sub-pixel step divides in double; it must give the integer quotient on every
// sum the aggregation can produce (up to 32767), the smallest sum in the middle or not.
TEST(SgmDisparity, SubpixelStepInDoubleIsTheIntegerOne) {
  cv::RNG rng(7);
  int checked = 0, nonzero = 0;
  auto check = [&](int cm, int c0, int cp) {
    const int exact = fallback::subpixel_offset(cm, c0, cp);
    ASSERT_EQ(fallback::subpixel_offset_small(cm, c0, cp), exact) << cm << " " << c0 << " " << cp;
    ++checked;
    nonzero += exact != 0;
  };
  for (int i = 0; i < 200000; ++i) {
    const int c0 = rng.uniform(0, 32768), span = 1 << rng.uniform(0, 16);
    check(std::min(32767, c0 + rng.uniform(0, span)), c0,
          std::min(32767, c0 + rng.uniform(0, span)));
    check(rng.uniform(0, 32768), rng.uniform(0, 32768), rng.uniform(0, 32768));
  }
  // Exact halves (the rounding boundary) and the extremes.
  for (int q = 1; q <= 64; ++q)
    for (int d = 0; d <= q; ++d) check(1000 + q + d, 1000, 1000 + q - d);
  check(32767, 0, 32767);
  check(32767, 0, 0);
  check(0, 0, 32767);
  EXPECT_GT(nonzero, checked / 4);
}

TEST(SgmDisparity, RejectsBadInput) {
  const cv::Mat a(20, 30, CV_8UC1, cv::Scalar(1)), b(21, 30, CV_8UC1, cv::Scalar(1));
  cv::Mat d;
  auto expect_bad = [&](const cv::Mat& l, const cv::Mat& r, const SgmParams& p, const char* arg) {
    try {
      sgm_disparity(fallback_runtime(), l, r, d, p);
      ADD_FAILURE() << "no error for " << arg;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(arg), std::string::npos) << e.what();
    }
  };
  SgmParams p;
  expect_bad(a, b, p, "right");
  expect_bad(cv::Mat(), a, p, "left");
  expect_bad(a, cv::Mat(20, 30, CV_16UC1), p, "right");
  p.paths = 5;
  expect_bad(a, a, p, "paths");
  p = SgmParams{};
  p.census_width = 9;
  p.census_height = 9;
  expect_bad(a, a, p, "census_width * census_height");
  p = SgmParams{};
  p.census_width = 4;
  expect_bad(a, a, p, "census_width");
  p = SgmParams{};
  p.p2 = 5;
  expect_bad(a, a, p, "p2");
  p = SgmParams{};
  p.p2_edge_floor = p.p2 + 1;
  expect_bad(a, a, p, "p2_edge_floor");
  p = SgmParams{};
  p.num_disparities = 257;
  expect_bad(a, a, p, "num_disparities");
}

}  // namespace
}  // namespace uav
