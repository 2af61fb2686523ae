// random_scene's variations of unseen scenes: texture scale (smooth at pixel scale when
// near), hanging boxes, touching boxes at similar depth, near obstacles; the labels and the
// obstacle truth stay exact for them.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "uav/error.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

using namespace uav::synth;

double front_of(const Obstacle& o) {
  return o.base.z() - o.depth / 2;
}

// Mean |dx| + |dy| of the image over the pixels labelled `id`, away from its outline.
double mean_gradient(const SynthView& v, int id) {
  cv::Mat gx, gy, mask = v.labels == id;
  cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), 3);
  cv::Sobel(v.image, gx, CV_32F, 1, 0, 1);
  cv::Sobel(v.image, gy, CV_32F, 0, 1, 1);
  return cv::mean(cv::abs(gx) + cv::abs(gy), mask)[0];
}

TEST(SynthVariations, TextureScaleDrawsLeaveThePlacementAlone) {
  SceneOptions varied;
  varied.texture_scale_min = 2;
  varied.texture_scale_max = 8;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const SynthScene a = random_scene(seed), b = random_scene(seed, varied);
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
      EXPECT_EQ(a.obstacles[i].base, b.obstacles[i].base);
      EXPECT_EQ(a.obstacles[i].albedo, b.obstacles[i].albedo);
      EXPECT_EQ(a.obstacles[i].texture_scale, 1.0);
      EXPECT_GE(b.obstacles[i].texture_scale, 2.0);
    }
  }
}

TEST(SynthVariations, LargeTextureScaleIsSmoothAtPixelScaleWhenNear) {
  SynthScene scene;
  Obstacle box;
  box.width = box.height = 1.2;
  box.depth = 0.5;
  box.base = Eigen::Vector3d(0, scene.ground_y, 1.5 + box.depth / 2);
  box.texture_seed = 5;
  scene.obstacles = {box};
  const SynthCamera cam = SynthCamera::make({320, 240}, 224, 0.12);
  const double fine = mean_gradient(render_view(scene, cam, cam.pose), 0);
  scene.obstacles[0].texture_scale = 16;
  const SynthView smooth = render_view(scene, cam, cam.pose);
  EXPECT_LT(mean_gradient(smooth, 0), 0.25 * fine);
  EXPECT_GT(fine, 4.0);
  SceneOptions opt;
  opt.texture_scale_min = 4;
  opt.texture_scale_max = 32;
  int distinct = 0;
  for (const Obstacle& o : random_scene(7, opt).obstacles) {
    EXPECT_GE(o.texture_scale, 4.0);
    EXPECT_LE(o.texture_scale, 32.0);
    distinct += o.texture_scale != 4.0;
  }
  EXPECT_GT(distinct, 0);
}

TEST(SynthVariations, HangingBoxesFloatAboveTheGroundWithGroundBelow) {
  SceneOptions opt;
  opt.hanging_fraction = 1;
  const SynthCamera cam = SynthCamera::make({320, 240}, 224, 0.12);
  int hanging = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const SynthScene s = random_scene(seed, opt);
    const SynthView v = render_view(s, cam, cam.pose);
    const std::vector<ObstacleTruth> truth = obstacle_truth(s, v);
    for (const Obstacle& o : s.obstacles) {
      if (o.kind != ObstacleKind::Box) {
        EXPECT_EQ(o.base.y(), s.ground_y);
        continue;
      }
      const double elevation = s.ground_y - o.base.y();
      EXPECT_GE(elevation, opt.hanging_min_m - 1e-12) << seed;
      EXPECT_LE(elevation, opt.hanging_max_m + 1e-12) << seed;
      EXPECT_LE(o.height, opt.hanging_max_height_m + 1e-12) << seed;
      const ObstacleTruth& t = truth[std::size_t(o.id)];
      EXPECT_NEAR(t.aabb_max.y(), o.base.y(), 1e-9);  // its underside, camera frame y down
      if (!t.visible() || t.bbox.br().y >= v.labels.rows - 2) continue;
      // Below the box's lowest pixel in its middle column: not the box, and the ground
      // further down where the view reaches it.
      const int x = t.bbox.x + t.bbox.width / 2;
      int y = t.bbox.br().y;
      while (y < v.labels.rows && v.labels.at<int>(y, x) == o.id) ++y;
      if (y >= v.labels.rows) continue;
      ++hanging;
      EXPECT_NE(v.labels.at<int>(y, x), kLabelSky) << seed;
    }
  }
  EXPECT_GT(hanging, 5);
}

TEST(SynthVariations, TouchingBoxesShareASideAtSimilarDepth) {
  SceneOptions opt;
  opt.touching_fraction = 1;
  const SynthCamera cam = SynthCamera::make({320, 240}, 224, 0.12);
  int pairs = 0, adjacent_in_image = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const SynthScene s = random_scene(seed, opt);
    const SynthView v = render_view(s, cam, cam.pose);
    for (std::size_t i = 1; i < s.obstacles.size(); ++i) {
      const Obstacle& a = s.obstacles[i - 1];
      const Obstacle& b = s.obstacles[i];
      // b is a's neighbour when it sits at a's side in a's frame.
      const Eigen::Vector3d l = obstacle_to_world(a).inverse() * b.base;
      if (a.kind != ObstacleKind::Box || b.kind != ObstacleKind::Box || b.yaw != a.yaw ||
          std::fabs(std::fabs(l.x()) - (a.width + b.width) / 2) > 1e-9)
        continue;
      ++pairs;
      EXPECT_NEAR(l.y(), 0, 1e-9);
      const double dz = (l.z() - b.depth / 2) - (-a.depth / 2);  // front faces, a's frame
      EXPECT_LE(std::fabs(dz), opt.touching_depth_ratio * front_of(a) + 1e-9) << seed;
      bool adjacent = false;
      for (int y = 0; y < v.labels.rows && !adjacent; ++y)
        for (int x = 1; x < v.labels.cols && !adjacent; ++x) {
          const int p = v.labels.at<int>(y, x - 1), q = v.labels.at<int>(y, x);
          adjacent = (p == a.id && q == b.id) || (p == b.id && q == a.id);
        }
      adjacent_in_image += adjacent;
    }
  }
  EXPECT_GT(pairs, 5);
  EXPECT_GT(adjacent_in_image, 3);
}

TEST(SynthVariations, NearObstaclesComeCloserThanOnePointThreeMetres) {
  SceneOptions opt;
  opt.near_fraction = 1;
  opt.side_by_side_fraction = 0;
  for (unsigned seed = 1; seed <= 10; ++seed)
    for (const Obstacle& o : random_scene(seed, opt).obstacles) {
      EXPECT_GE(front_of(o), opt.near_min_distance - 1e-9) << seed;
      EXPECT_LE(front_of(o), opt.near_max_distance + 1e-9) << seed;
    }
}

TEST(SynthVariations, HangingPoleHasABottomCap) {
  SynthScene scene;
  Obstacle pole;
  pole.kind = ObstacleKind::Pole;
  pole.width = pole.depth = 0.4;
  pole.height = 0.5;
  pole.base = Eigen::Vector3d(0, -0.5, 3);  // underside 0.5 m above the camera
  scene.obstacles = {pole};
  const SynthCamera cam = SynthCamera::make({160, 120}, 112, 0.12);
  const SynthView v = render_view(scene, cam, cam.pose);
  // The ray to the centre of the underside (0, -0.5, 3) sees the pole at depth 3, not its
  // far inner wall; below the underside is the sky or the wall.
  const int x = int(std::lround(cam.cx)), y = int(std::lround(cam.cy - 112 * 0.5 / 3));
  EXPECT_EQ(v.labels.at<int>(y, x), 0);
  EXPECT_NEAR(v.depth.at<float>(y, x), 3.0, 0.2);
  EXPECT_NE(v.labels.at<int>(y + 3, x), 0);
}

TEST(SynthVariations, BadVariationOptionsAreInvalidArguments) {
  auto throws = [](auto edit) {
    SceneOptions o;
    edit(o);
    EXPECT_THROW(random_scene(1, o), Error);
  };
  throws([](SceneOptions& o) { o.texture_scale_min = 0; });
  throws([](SceneOptions& o) { o.texture_scale_max = 0.5; });
  throws([](SceneOptions& o) { o.hanging_fraction = 1.5; });
  throws([](SceneOptions& o) { o.hanging_max_m = 0.1; });
  throws([](SceneOptions& o) { o.touching_depth_ratio = -0.1; });
  throws([](SceneOptions& o) { o.near_min_distance = 0; });
}

}  // namespace
}  // namespace uav
