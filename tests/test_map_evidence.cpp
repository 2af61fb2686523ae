// What a map hit needs, and the noise it assumes, under input that differs only in resolution
// or compression: the hit area rule (the same scene at 320 and 640 columns gives the same
// cells), the disparity noise measured per frame, and the sigma a JPEG frame gives the map.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "stereo/disparity_noise.hpp"
#include "support/synthetic_course.hpp"
#include "support/test_support.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

using testkit::Course;
using testkit::look_pose;
using testkit::render_points;

/// Stereo-like points: each point's disparity f B / z gets Gaussian noise of `sigma_d`, and a
/// fraction `outliers` of them a random disparity (mismatches, 0.8 .. 20 m) instead.
std::vector<cv::Vec3f> noisy(const std::vector<cv::Vec3f>& pts, double fb, double sigma_d,
                             double outliers, cv::RNG& rng) {
  std::vector<cv::Vec3f> out;
  for (const cv::Vec3f& p : pts) {
    double d = fb / p[2] + rng.gaussian(sigma_d);
    if (rng.uniform(0.0, 1.0) < outliers) d = rng.uniform(fb / 20, fb / 0.8);
    if (d > 0.05) out.push_back(p * float(fb / d / p[2]));
  }
  return out;
}

/// Occupied cells after a camera at (0, 0, 1.4) looked 10 frames at posts 1.5-2.8 m away
/// through a rig of focal `fx` (B 0.12 m, every 2nd pixel), the area rule on or off. The
/// disparity noise scales with fx (0.4 px at fx 200), so that the depth noise in metres, and
/// with it the sensor model's spread, is the same for every rig: only the density differs.
int cells_seen_at(double fx, bool area_rule) {
  Course course;
  course.cylinders.push_back({{1.6, 0.5}, 0.15, 2.0});
  course.cylinders.push_back({{2.2, -0.6}, 0.2, 2.5});
  course.cylinders.push_back({{2.6, 0.9}, 0.1, 2.5});
  testkit::RenderCamera cam;
  cam.width = int(std::lround(1.6 * fx));
  cam.height = int(std::lround(1.2 * fx));
  cam.fx = cam.fy = fx;
  cam.cx = 0.5 * (cam.width - 1);
  cam.cy = 0.5 * (cam.height - 1);
  cam.max_range_m = 2.9;  // the rig with the shortest sigma limit sees to 2.95 m
  const double fb = 0.12 * fx, spacing = cam.step / fx, sigma_d = 0.4 * fx / 200;
  GlobalMapParams gp = stereo_map_params(sigma_d, fb, area_rule ? spacing : 0.0);
  gp.min_hit_area_m2 = 0.002;  // the rule as measured in session 7 (off by default)
  gp.max_pass_ratio = 0;       // without the pass rule, as then (it removes these mismatches too)
  GlobalMap map(gp);
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.4}, 0.0, 0.1);
  const auto truth = render_points(course, pose, cam);
  cv::RNG rng(7);
  for (int i = 0; i < 10; ++i) map.integrate(noisy(truth, fb, sigma_d, 0.02, rng), pose, 0.05 * i);
  return map.occupied_cells();
}

// The same posts through a 320- and a 640-column rig, with 2 % mismatches: by the count rule
// the sharper rig's four times denser mismatches pass 3 points in more cells; by the area rule
// both maps agree within 10 %.
TEST(MapEvidence, HitAreaRuleGivesTheSameCellsAtBothResolutions) {
  const int low = cells_seen_at(200, true), high = cells_seen_at(400, true);
  EXPECT_GT(low, 5);
  EXPECT_LE(std::abs(high - low), 0.10 * low) << low << " cells at 320, " << high << " at 640";
  const int low_count = cells_seen_at(200, false), high_count = cells_seen_at(400, false);
  EXPECT_GT(high_count, 1.10 * low_count)
      << "count rule: " << low_count << " cells at 320, " << high_count << " at 640";
}

TEST(MapEvidence, AreaRuleIsValidated) {
  GlobalMapParams p;
  p.point_spacing_rad = -0.01;
  EXPECT_THROW(GlobalMap{p}, Error);
  p.point_spacing_rad = 0.01;
  p.min_hit_area_m2 = NAN;
  EXPECT_THROW(GlobalMap{p}, Error);
  GlobalMap plain;  // without the sensor model, sigma_d cannot be set
  EXPECT_THROW(plain.set_disparity_sigma(0.5), Error);
  GlobalMap model(stereo_map_params(0.4, 27, 2.0 / 225));
  EXPECT_THROW(model.set_disparity_sigma(0), Error);
  model.set_disparity_sigma(0.8);
  EXPECT_NEAR(model.max_sigma_depth(), std::sqrt(0.15 * 27 / 0.8), 1e-12);
}

/// A slanted plane's disparity x16 with independent Gaussian noise of `sigma` px, and a
/// fraction `outliers` of random values.
cv::Mat noisy_plane(double sigma, double outliers, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat d(240, 320, CV_16SC1);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      double v = 20 + 0.01 * x + 0.03 * y + rng.gaussian(sigma);
      if (rng.uniform(0.0, 1.0) < outliers) v = rng.uniform(5.0, 60.0);
      d.at<short>(y, x) = short(std::lround(16 * v));
    }
  return d;
}

TEST(MapEvidence, DisparityNoiseOfAPlaneIsItsSigma) {
  for (const double sigma : {0.1, 0.2, 0.3}) {
    EXPECT_NEAR(stereo::disparity_noise_px(noisy_plane(sigma, 0, 3)), sigma, 0.1 * sigma);
    // Mismatches and a depth edge barely move it.
    cv::Mat d = noisy_plane(sigma, 0.03, 4);
    d(cv::Rect(100, 0, 80, 240)) += cv::Scalar(16 * 15);
    EXPECT_NEAR(stereo::disparity_noise_px(d), sigma, 0.15 * sigma);
  }
  // Too few valid pixels: no estimate.
  cv::Mat sparse(240, 320, CV_16SC1, cv::Scalar(-16));
  sparse(cv::Rect(0, 0, 20, 4)) = cv::Scalar(320);
  EXPECT_TRUE(std::isnan(stereo::disparity_noise_px(sparse)));
  EXPECT_THROW(stereo::disparity_noise_px(cv::Mat(4, 4, CV_32FC1)), Error);
  EXPECT_THROW(stereo::disparity_noise_px(sparse, 0), Error);
}

// One rendered frame, lossless and through JPEG q70: the lossless frame gives the map about the
// matcher's sigma_d; the JPEG frame measures noisier and gives a larger one.
TEST(MapEvidence, JpegFrameGivesTheMapALargerSigma) {
  synth::SynthScene scene = synth::random_scene(1703);
  const synth::SynthCamera cam = synth::SynthCamera::make({320, 240}, 225, 0.12);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.0;
  ro.noise_seed = 1703;
  const synth::SynthStereo st = synth::render_stereo(scene, cam, ro);
  Runtime& rt = testkit::fallback_runtime();
  StereoObstacleDetector det(rt, synth::rectified_calibration(cam), StereoParams{});
  auto q70 = [](const cv::Mat& img) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, 70});
    return cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  };
  const StereoResult lossless = det.detect(st.left.image, st.right.image);
  const StereoResult jpeg = det.detect(q70(st.left.image), q70(st.right.image));
  ASSERT_TRUE(std::isfinite(lossless.disparity_noise_px));
  EXPECT_NEAR(det.frame_disparity_sigma_px(lossless), det.disparity_sigma_px(),
              0.05 * det.disparity_sigma_px());
  EXPECT_GT(jpeg.disparity_noise_px, 1.2 * lossless.disparity_noise_px);
  EXPECT_GT(det.frame_disparity_sigma_px(jpeg), det.frame_disparity_sigma_px(lossless) + 0.03);
}

}  // namespace
}  // namespace uav
