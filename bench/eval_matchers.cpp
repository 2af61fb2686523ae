// uav_eval_matchers: SAD, SIFT and hybrid stereo matchers compared on the Middlebury pairs and
// on rendered textured / low-texture scenes (density, bad-1, obstacle recall / precision per
// band) and timed per frame at 320x240 and 752x480, printed as markdown tables.
// Usage: uav_eval_matchers [scenes] [runs] [first seed]   (Middlebury from UAV_DATA_DIR or
// ../shared/data; scenes are random_scene seeds first seed .. first seed + scenes - 1)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "support/middlebury.hpp"
#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_eval.hpp"
#include "uav/synth.hpp"

namespace {

using namespace uav;

// The matchers compared: the three of --matcher, and the hybrid without its SIFT points.
struct Variant {
  const char* name;
  StereoMatcher matcher;
  bool sift_points;
};

constexpr Variant kMatchers[] = {{"sad", StereoMatcher::Sad, true},
                                 {"sift", StereoMatcher::Sift, true},
                                 {"hybrid", StereoMatcher::Hybrid, true},
                                 {"hybrid, no SIFT", StereoMatcher::Hybrid, false}};

StereoParams params_of(const Variant& v) {
  StereoParams p;
  p.matcher.kind = v.matcher;
  p.matcher.hybrid.sift_points = v.sift_points;
  return p;
}

cv::Mat px_of(const cv::Mat& disparity16) {
  return testkit::disparity_px(disparity16);
}

void middlebury_table(const std::string& data) {
  std::printf(
      "\n| pair | matcher | density | bad-1 | SIFT points | ms |\n|---|---|---|---|---|---|\n");
  for (const auto& c : testkit::middlebury_cases()) {
    testkit::MiddleburyPair pair;
    if (!testkit::load_middlebury(data, c, pair)) {
      std::fprintf(stderr, "%s: missing under %s/middlebury\n", c.name, data.c_str());
      continue;
    }
    const auto cam = synth::SynthCamera::make(pair.left.size(), pair.left.cols, 0.1);
    for (const Variant& m : kMatchers) {
      StereoParams p = params_of(m);
      p.matcher.sad = testkit::middlebury_params(c);
      p.vehicle.diameter_m = 0.1;
      p.vehicle.margin_m = 0;
      StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam), p);
      const StereoResult r = det.detect(pair.left, pair.right);
      const DisparityScore s = score_disparity(px_of(r.disparity16), pair.gt_px, c.num_disparities);
      std::printf("| %s | %s | %.1f%% | %.2f%% | %d | %.0f |\n", c.name, m.name, 100 * s.density,
                  100 * s.bad1, r.sift_points, r.timing.total);
    }
  }
}

struct SceneStats {
  testkit::BandScore near, far;
  double density = 0, bad1 = 0;
  int frames = 0;
};

SceneStats run_scenes(const Variant& m, int scenes, unsigned seed0, bool low_texture) {
  StereoObstacleDetector det(testkit::fallback_runtime(),
                             synth::rectified_calibration(testkit::scene_camera()), params_of(m));
  SceneStats out;
  testkit::for_each_scene(scenes, low_texture, seed0, [&](unsigned, const synth::SynthStereo& st) {
    const StereoResult r = det.detect(st.left.image, st.right.image);
    const DisparityScore s = score_disparity(px_of(r.disparity16), st.disparity, 64);
    out.density += s.density;
    out.bad1 += s.bad1;
    ++out.frames;
    for (std::size_t b = 0; b < r.bands.size(); ++b) {
      const auto truth =
          testkit::band_truth(st.left, r.bands[b].max_distance_m, r.bands[b].min_area_px);
      (b == 0 ? out.near : out.far).add(testkit::score_band(r.bands[b], truth));
    }
  });
  return out;
}

void scene_table(int scenes, unsigned seed0) {
  std::printf(
      "\n| scenes (%d each, seeds %u.., 640x480) | matcher | density | bad-1 | recall 2.0 m | "
      "precision "
      "2.0 m | recall 4.5 m | precision 4.5 m | recall all | precision all |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      scenes, seed0);
  for (bool low : {false, true})
    for (const Variant& m : kMatchers) {
      const SceneStats s = run_scenes(m, scenes, seed0, low);
      testkit::BandScore all = s.near;
      all.add(s.far);
      std::printf("| %s | %s | %.1f%% | %.2f%% | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
                  low ? "low-texture" : "textured", m.name, 100 * s.density / s.frames,
                  100 * s.bad1 / s.frames, s.near.recall(), s.near.precision(), s.far.recall(),
                  s.far.precision(), all.recall(), all.precision());
    }
}

void timing_table(int runs) {
  std::printf(
      "\n| size | matcher | total ms (median of %d, fallback) | of which SIFT ms |\n"
      "|---|---|---|---|\n",
      runs);
  for (cv::Size size : {cv::Size(320, 240), cv::Size(752, 480)}) {
    const auto cam = synth::SynthCamera::make(size, 0.7 * size.width, 0.12);
    const auto st = synth::render_stereo(synth::random_scene(42), cam);
    for (const Variant& m : kMatchers) {
      StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(cam),
                                 params_of(m));
      std::vector<double> total, sift;
      det.detect(st.left.image, st.right.image);
      for (int i = 0; i < runs; ++i) {
        const StereoResult r = det.detect(st.left.image, st.right.image);
        total.push_back(r.timing.total);
        sift.push_back(r.timing.sift);
      }
      std::nth_element(total.begin(), total.begin() + runs / 2, total.end());
      std::nth_element(sift.begin(), sift.begin() + runs / 2, sift.end());
      std::printf("| %dx%d | %s | %.1f | %.1f |\n", size.width, size.height, m.name,
                  total[runs / 2], sift[runs / 2]);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int scenes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 8;
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const unsigned seed0 = argc > 3 ? unsigned(std::max(0, std::atoi(argv[3]))) : 300u;
  const std::string data = uav::testkit::data_dir();
  if (data.empty())
    std::fprintf(stderr, "no data directory (set UAV_DATA_DIR): Middlebury table skipped\n");
  else
    middlebury_table(data);
  scene_table(scenes, seed0);
  timing_table(runs);
  return 0;
}
