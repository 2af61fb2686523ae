// Near low-texture faces through the SGM pipeline: a flat face reads its own disparity, a
// textureless pole reads the disparity of its silhouette. The "near low-texture faces read
// too far" of issue 14's session 12 diagnosis (median -0.81 px where the true disparity is
// >= 10 px) was the poles: of the rendered pixels that are locally fronto-parallel at that
// range, nearly all lie on the middle of a pole, whose front no matcher sees without texture.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

// uav_eval_scenes' 320x240 rig with the 6 cm baseline, image noise 1.5.
const synth::SynthCamera kRig = synth::SynthCamera::make({320, 240}, 0.7 * 320, 0.06);

// One low-texture obstacle (id 0) whose nearest point is 1.0 m ahead, on the textured ground
// before the textured wall.
synth::SynthStereo render_one(synth::ObstacleKind kind, double width) {
  synth::SynthScene scene;
  synth::Obstacle o;
  o.kind = kind;
  o.width = o.depth = width;
  o.height = kind == synth::ObstacleKind::Pole ? 2.5 : 1.0;
  o.textured = false;
  o.texture_seed = 7;
  o.base = Eigen::Vector3d(0.05, scene.ground_y, 1.0 + width / 2);
  scene.obstacles.push_back(o);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  return synth::render_stereo(scene, kRig, ro);
}

// Median of the pipeline's disparity on the obstacle's pixels, and of the truth there (pixels
// whose true disparity is within `flat` px over their 3x3 neighbourhood).
std::pair<double, double> medians_on_obstacle(const synth::SynthStereo& st, float flat) {
  StereoObstacleDetector det(testkit::fallback_runtime(), synth::rectified_calibration(kRig),
                             StereoParams{});
  const cv::Mat d16 = det.detect(st.left.image, st.right.image).disparity16;
  std::vector<float> got, truth;
  for (int y = 1; y + 1 < d16.rows; ++y)
    for (int x = 1; x + 1 < d16.cols; ++x) {
      if (st.left.labels.at<int>(y, x) != 0 || d16.at<short>(y, x) <= 0) continue;
      const float t = st.disparity.at<float>(y, x);
      bool smooth = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          smooth &= st.left.labels.at<int>(y + dy, x + dx) == 0 &&
                    std::abs(st.disparity.at<float>(y + dy, x + dx) - t) <= flat;
      if (!smooth) continue;
      got.push_back(d16.at<short>(y, x) / 16.0f);
      truth.push_back(t);
    }
  EXPECT_GT(got.size(), 2000u);
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return double(v[v.size() / 2]);
  };
  return {median(got), median(truth)};
}

// A low-texture box face 0.4 m wide at 1.0 m (true disparity 13.4 px): read within 0.25 px.
TEST(SgmLowTextureNear, FlatFaceReadsItsOwnDisparity) {
  const auto [got, truth] = medians_on_obstacle(render_one(synth::ObstacleKind::Box, 0.4), 0.05f);
  EXPECT_NEAR(truth, 0.7 * 320 * 0.06 / 1.0, 0.05);
  EXPECT_NEAR(got, truth, 0.25);
}

// A low-texture pole 0.2 m across, its front at 1.0 m (13.4 px), its axis at 1.1 m (12.2 px):
// only its silhouettes carry disparity (their tangent points lie at the axis' depth), and the
// pipeline reads the axis' disparity over its whole width: the front 1.1 px too far.
TEST(SgmLowTextureNear, TexturelessPoleReadsItsSilhouettesDisparity) {
  const auto [got, truth] = medians_on_obstacle(render_one(synth::ObstacleKind::Pole, 0.2), 0.07f);
  const double axis = 0.7 * 320 * 0.06 / 1.1;
  EXPECT_GT(truth - got, 0.7);
  EXPECT_NEAR(got, axis, 0.3);
}

}  // namespace
}  // namespace uav
