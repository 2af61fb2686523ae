// The SGM matcher's segment fill on a scene whose textures are smooth at pixel scale: with
// segment_fill_agree_px, run ends that disagree with SGM's own disparity give no plane
// evidence, so the fill does not overwrite SGM's answer on a frame's bars with a wrong plane.
#include <gtest/gtest.h>

#include "support/stereo_scoring.hpp"
#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

// Boxes matching no obstacle, both bands, of one detector on one rendered pair.
int false_boxes(const StereoParams& p, const synth::SynthCamera& rig,
                const synth::SynthStereo& st) {
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(rig), p);
  const StereoResult r = det.detect(st.left.image, st.right.image);
  int n = 0;
  for (const auto& band : r.bands) {
    const testkit::BandScore s = testkit::score_band(
        band, testkit::band_truth(st.left, band.max_distance_m, band.min_area_px));
    n += s.detections - s.correct;
  }
  return n;
}

// uav_eval_scenes' "smooth" set (textures stretched 8-32x, ground and wall 4x), seed 2018 at
// 320x240 with a 6 cm baseline: a dark frame whose bars are flat at pixel scale. Every run
// end counting (segment_fill_agree_px 0), the fill gives pieces of the bars planes at
// 1.7-3.4 m (true 2.6 m): 4 false boxes; with run ends within 1 px of SGM's disparity two.
// Since parts must cover the minimum area at their own depth (session 11), 2 against 0 with
// P2 reduced across edges (p2_edge 8), 2 against 1 with the default P2: the agreeing run ends
// always leave fewer.
TEST(SgmSegmentFill, RunEndsAgreeingWithSgmKeepSmoothFacesRight) {
  synth::SceneOptions so;
  so.low_texture_fraction = 0;
  so.texture_scale_min = 8;
  so.texture_scale_max = 32;
  so.background_texture_scale = 4;
  const unsigned seed = 2018;
  const synth::SynthCamera rig = synth::SynthCamera::make({320, 240}, 0.7 * 320, 0.06);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  ro.noise_seed = seed * 2654435761u + 1u;
  const synth::SynthStereo st = synth::render_stereo(synth::random_scene(seed, so), rig, ro);
  StereoParams p;
  p.matcher.segment_fill_agree_px = 1;
  const int agreeing = false_boxes(p, rig, st);
  EXPECT_LE(agreeing, 1);
  p.matcher.segment_fill_agree_px = 0;
  EXPECT_GT(false_boxes(p, rig, st), agreeing);
}

}  // namespace
}  // namespace uav
