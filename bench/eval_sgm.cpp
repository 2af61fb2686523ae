// uav_eval_sgm: sgm_disparity against cv::StereoSGBM with the same disparity range on the
// Middlebury 2001/2003 pairs and on rendered scenes: bad-2 counting empty pixels as wrong
// (share of the pixels with ground truth that are off by more than 2 px or have no
// disparity), density, and median time, as a markdown table.
// Usage: uav_eval_sgm [runs [scenes [key=value ...]]]   (Middlebury from UAV_DATA_DIR or
// ../shared/data); keys: paths p1 p2 edge uniq lr ct cw ch median (SgmParams fields; default: its
// defaults).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "median_time.hpp"
#include "sgm_keys.hpp"
#include "support/middlebury.hpp"
#include "support/test_support.hpp"
#include "uav/sgm_disparity.hpp"
#include "uav/synth.hpp"

namespace {

using namespace uav;
using bench::median_ms;

struct Score {
  double bad2 = 0, density = 0;  ///< over the pixels with ground truth
  double sigma = 0;              ///< std of d - gt over the valid pixels within 2 px
};

/// `disp16` x16 (negative = empty) against `gt_px` (0 = unknown).
Score score(const cv::Mat& disp16, const cv::Mat& gt_px) {
  int known = 0, bad = 0, valid = 0, near = 0;
  double sum = 0, sum2 = 0;
  for (int y = 0; y < gt_px.rows; ++y)
    for (int x = 0; x < gt_px.cols; ++x) {
      const float g = gt_px.at<float>(y, x);
      if (!(g > 0)) continue;
      ++known;
      const short d = disp16.at<short>(y, x);
      if (d < 0) {
        ++bad;
        continue;
      }
      ++valid;
      const double e = d / 16.0 - g;
      bad += std::abs(e) > 2.0;
      if (std::abs(e) <= 2.0) {
        ++near;
        sum += e;
        sum2 += e * e;
      }
    }
  const double mean = near ? sum / near : 0;
  return {known ? double(bad) / known : 0, known ? double(valid) / known : 0,
          near ? std::sqrt(std::max(0.0, sum2 / near - mean * mean)) : 0};
}

cv::Ptr<cv::StereoSGBM> sgbm(int ndisp, int paths) {
  return cv::StereoSGBM::create(0, ndisp, 5, 8 * 25, 32 * 25, 1, 0, 10, 0, 0,
                                paths == 8 ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM);
}

struct Totals {
  double ours = 0, theirs = 0, density = 0;
  int n = 0;
};

SgmParams g_params;  ///< the parameters under test (num_disparities set per pair)

void row(const char* name, const cv::Mat& l, const cv::Mat& r, const cv::Mat& gt, int ndisp,
         int runs, Totals& tot) {
  SgmParams p = g_params;
  p.num_disparities = ndisp;
  auto ref = sgbm(ndisp, 4);
  cv::Mat ours, theirs;
  const auto t =
      median_ms(runs, {[&] { sgm_disparity(testkit::fallback_runtime(), l, r, ours, p); },
                       [&] { ref->compute(l, r, theirs); }});
  const Score a = score(ours, gt), b = score(theirs, gt);
  std::printf(
      "| %s | %dx%d | %d | %.2f%% | %.1f%% | %.2f | %.2f%% | %.1f%% | %.2f | %.2f | %.2f |\n", name,
      l.cols, l.rows, ndisp, 100 * a.bad2, 100 * a.density, a.sigma, 100 * b.bad2, 100 * b.density,
      b.bad2 > 0 ? a.bad2 / b.bad2 : 0.0, t[0], t[1]);
  tot.ours += a.bad2;
  tot.theirs += b.bad2;
  tot.density += a.density;
  ++tot.n;
}

void total_row(const char* what, const Totals& t) {
  std::printf("| **mean, %s** | | | %.2f%% | %.1f%% | | %.2f%% | | %.2f | | |\n", what,
              100 * t.ours / t.n, 100 * t.density / t.n, 100 * t.theirs / t.n,
              t.theirs > 0 ? t.ours / t.theirs : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const int scenes = argc > 2 ? std::max(0, std::atoi(argv[2])) : 8;
  for (int i = 3; i < argc; ++i) {
    if (!bench::apply_sgm_word(g_params, argv[i])) {
      std::fprintf(stderr, "unknown parameter '%s'\n", argv[i]);
      return 2;
    }
  }
  std::printf(
      "| pair | size | D | sgm bad-2 | sgm density | sgm sigma px | StereoSGBM bad-2 | "
      "StereoSGBM density | ratio | sgm ms | StereoSGBM ms |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  Totals mb;
  const std::string data = testkit::data_dir();
  if (data.empty())
    std::fprintf(stderr, "no data directory (set UAV_DATA_DIR): Middlebury skipped\n");
  const struct {
    const char* name;
    double scale;
    int ndisp;
  } pairs[] = {{"tsukuba", 16, 16}, {"venus", 8, 32}, {"sawtooth", 8, 32}, {"bull", 8, 32},
               {"poster", 8, 32},   {"barn2", 8, 32}, {"teddy", 4, 64},    {"cones", 4, 64}};
  for (const auto& c : pairs) {
    if (data.empty()) break;
    testkit::MiddleburyPair pair;
    if (!testkit::load_middlebury(data, {c.name, c.scale, c.ndisp}, pair)) {
      std::fprintf(stderr, "%s: missing under %s/middlebury\n", c.name, data.c_str());
      return 1;
    }
    row(c.name, pair.left, pair.right, pair.gt_px, c.ndisp, runs, mb);
  }
  if (mb.n) total_row("Middlebury", mb);
  Totals rs;
  for (int i = 0; i < scenes; ++i) {
    const bool small = i % 2 == 0, low = (i / 2) % 2 == 1;
    const cv::Size size = small ? cv::Size(320, 240) : cv::Size(640, 480);
    const auto cam = synth::SynthCamera::make(size, 0.7 * size.width, 0.12);
    synth::SceneOptions so;
    so.low_texture_fraction = low ? 1.0 : 0.0;
    synth::RenderOptions ro;
    ro.noise_sigma = 1.5;
    const unsigned seed = 950 + unsigned(i);
    const auto st = synth::render_stereo(synth::random_scene(seed, so), cam, ro);
    const int ndisp = std::min(256, int(std::ceil(cam.fx * cam.baseline / 0.5 / 16.0)) * 16);
    const std::string name =
        std::string("scene ") + std::to_string(seed) + (low ? " low-texture" : " textured");
    row(name.c_str(), st.left.image, st.right.image, st.disparity, ndisp, runs, rs);
  }
  if (rs.n) total_row("rendered", rs);
  std::printf(
      "\nsgm: SgmParams defaults unless given (census 9x7, 4 paths, P1 10, P2 120, uniqueness 5, "
      "left-right 3, median 3x3). "
      "StereoSGBM: MODE_SGBM, block 5, P1 200, P2 800, uniqueness 10, disp12MaxDiff 1, no "
      "speckle filter. bad-2: |d - gt| > 2 px or empty, over the pixels with ground truth; sigma: "
      "std of "
      "d - gt over the valid pixels within 2 px.\n");
  return 0;
}
