// obstacle_distance_from_depth / _from_points on ray-cast scenes: walls, poles, ground,
// height band, outliers, clamping, level rotation, field of view and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "support/ray_cast_depth.hpp"
#include "uav/error.hpp"
#include "uav/obstacle_distance.hpp"

namespace uav {
namespace {

using testkit::Pinhole;
using testkit::SyntheticScene;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::uint16_t kClear = 1001;  // default max 10 m + 1 cm

ObstacleDistance from_scene(const SyntheticScene& scene, const Pinhole& cam,
                            const ObstacleDistanceParams& p = {}) {
  return obstacle_distance_from_depth(scene.render(cam), cam.fx, cam.fy, cam.cx, cam.cy, p);
}

double centre_deg(const ObstacleDistance& od, int i) {
  return od.angle_offset_deg + i * od.increment_deg;
}

int element_of(const ObstacleDistance& od, double azimuth_deg) {
  return static_cast<int>(std::floor((azimuth_deg - od.angle_offset_deg) / od.increment_deg + 0.5));
}

/// Expected range (cm) interval of a sector looking at the plane z = dist: the nearest point
/// lies at the sector edge closer to straight ahead, the farthest at the other edge. Beyond
/// max_distance the sector reads max + 1.
void expect_wall(const ObstacleDistance& od, int i, double dist) {
  const double a = std::abs(centre_deg(od, i)) * kDeg, h = od.increment_deg / 2 * kDeg;
  const double near = dist / std::cos(std::max(0.0, a - h)) * 100;
  const double far = dist / std::cos(a + h) * 100;
  const std::uint16_t v = od.distances_cm[i];
  if (near > od.max_distance_cm) {
    EXPECT_EQ(v, od.max_distance_cm + 1) << "element " << i;
    return;
  }
  if (far > od.max_distance_cm && v == od.max_distance_cm + 1) return;
  EXPECT_GE(v, near - 1) << "element " << i;
  EXPECT_LE(v, far + 1) << "element " << i;
  EXPECT_NEAR(v, dist / std::cos(a) * 100, dist / std::cos(a) * 10) << "element " << i << " (10 %)";
}

TEST(ObstacleDistance, WallAtThreeMetresFillsEverySectorInView) {
  const Pinhole cam;  // 640x480, fx 400: 77.3 deg wide
  const ObstacleDistance od = from_scene(SyntheticScene().plane({0, 0, 1}, -3), cam);
  const double fov = 2 * std::atan(320.0 / 400.0) / kDeg;
  EXPECT_NEAR(od.increment_deg, fov / 72, 1e-4);
  EXPECT_NEAR(od.angle_offset_deg, -fov / 2 + od.increment_deg / 2, 1e-4);
  EXPECT_EQ(od.elements_in_view, 72);
  EXPECT_EQ(od.min_distance_cm, 20);
  EXPECT_EQ(od.max_distance_cm, 1000);
  EXPECT_EQ(od.frame, ObstacleDistance::kFrameBodyFrd);
  for (int i = 0; i < 72; ++i) expect_wall(od, i, 3.0);
  EXPECT_NEAR(od.distances_cm[35], 300, 2);
  EXPECT_NEAR(od.distances_cm[36], 300, 2);
}

TEST(ObstacleDistance, PoleAppearsInItsSector) {
  const Pinhole cam;
  const ObstacleDistance od =
      from_scene(SyntheticScene().plane({0, 0, 1}, -8).pole(1.0, 2.0, 0.1), cam);
  const double azimuth = std::atan2(1.0, 2.0) / kDeg;  // 26.6 deg, right of centre
  const int hit = element_of(od, azimuth);
  ASSERT_GT(hit, 36);
  ASSERT_LT(hit, 72);
  const double nearest = (std::sqrt(5.0) - 0.1) * 100;  // along the pole's centre ray
  EXPECT_GE(od.distances_cm[hit], nearest - 1);
  EXPECT_LE(od.distances_cm[hit], nearest * 1.03);
  const double half_width = std::asin(0.1 / std::sqrt(5.0)) / kDeg;
  for (int i = 0; i < 72; ++i) {
    const double off = std::abs(centre_deg(od, i) - azimuth);
    if (off > half_width + od.increment_deg) {
      expect_wall(od, i, 8.0);
    } else if (off < half_width - od.increment_deg) {
      EXPECT_LT(od.distances_cm[i], nearest * 1.1) << "element " << i;
    }
  }
}

TEST(ObstacleDistance, GroundPlaneIsRemoved) {
  const Pinhole cam;
  // Camera 0.5 m above flat ground (y = 0.5 is the ground; y points down), wall at 6 m.
  const SyntheticScene scene = SyntheticScene().plane({0, 1, 0}, -0.5).plane({0, 0, 1}, -6);
  const ObstacleDistance with_ground = from_scene(scene, cam);
  for (int i = 0; i < 72; ++i) EXPECT_LT(with_ground.distances_cm[i], 200) << i;

  for (double sign : {1.0, -1.0}) {
    ObstacleDistanceParams p;
    p.ground = GroundPlane{{0, sign, 0}, -0.5 * sign, 0};
    const ObstacleDistance od = from_scene(scene, cam, p);
    for (int i = 0; i < 72; ++i) expect_wall(od, i, 6.0);
  }
}

TEST(ObstacleDistance, ObstacleStandingOnTheGroundIsKept) {
  const Pinhole cam;
  // A 0.5 m tall post standing on the ground straight ahead at 3 m; nothing else.
  const SyntheticScene scene =
      SyntheticScene().plane({0, 1, 0}, -0.5).pole(0.0, 3.0, 0.1, 0.0, 0.5);
  ObstacleDistanceParams p;
  p.ground = GroundPlane{{0, -1, 0}, 0.5, 0};
  const ObstacleDistance od = from_scene(scene, cam, p);
  EXPECT_NEAR(od.distances_cm[element_of(od, 0.0)], 290, 5);
  for (int i = 0; i < 72; ++i)
    if (std::abs(centre_deg(od, i)) > 4) {
      EXPECT_EQ(od.distances_cm[i], kClear) << i;
    }
}

TEST(ObstacleDistance, NothingInViewIsMaxPlusOne) {
  const Pinhole cam;
  const cv::Mat invalid(cam.height, cam.width, CV_32FC1, cv::Scalar(0));
  const ObstacleDistance none =
      obstacle_distance_from_depth(invalid, cam.fx, cam.fy, cam.cx, cam.cy, {});
  const ObstacleDistance far = from_scene(SyntheticScene().plane({0, 0, 1}, -50), cam);
  for (const ObstacleDistance* od : {&none, &far}) {
    ASSERT_EQ(od->elements_in_view, 72);
    for (int i = 0; i < 72; ++i) EXPECT_EQ(od->distances_cm[i], kClear) << i;
  }
}

TEST(ObstacleDistance, OutsideTheViewIsUnknownAndNoSectorInViewIs) {
  Pinhole cam;
  cam.fx = cam.fy = 1000;  // 35.5 deg wide: 1 degree elements, 36 of them in view
  const ObstacleDistance od = from_scene(SyntheticScene().plane({0, 0, 1}, -3), cam);
  EXPECT_FLOAT_EQ(od.increment_deg, 1.0f);
  ASSERT_EQ(od.elements_in_view, 36);
  const double fov = 2 * std::atan(320.0 / 1000.0) / kDeg;
  EXPECT_NEAR(od.angle_offset_deg, -fov / 2 + 0.5, 1e-4);
  for (int i = 0; i < 72; ++i) {
    if (i < 36) {
      EXPECT_NE(od.distances_cm[i], ObstacleDistance::kUnknown) << i;
    } else {
      EXPECT_EQ(od.distances_cm[i], ObstacleDistance::kUnknown) << i;
    }
  }
  for (int i = 0; i < 35; ++i) expect_wall(od, i, 3.0);  // the 36th is partly in view
}

TEST(ObstacleDistance, SinglePixelOutliersAreIgnored) {
  const Pinhole cam;
  cv::Mat depth = SyntheticScene().plane({0, 0, 1}, -8).render(cam);
  for (int v = 240; v < 243; ++v) depth.at<float>(v, 320) = 1.0f;  // 3 stray pixels at 1 m
  ObstacleDistanceParams p;
  const auto run = [&](const ObstacleDistanceParams& q) {
    return obstacle_distance_from_depth(depth, cam.fx, cam.fy, cam.cx, cam.cy, q);
  };
  const ObstacleDistance od = run(p);
  const int centre = element_of(od, 0.0);
  EXPECT_NEAR(od.distances_cm[centre], 800, 3);
  p.min_points = 1;  // the plain minimum sees them
  EXPECT_EQ(run(p).distances_cm[centre], 100);
  p.min_points = 5;
  for (int v = 243; v < 245; ++v) depth.at<float>(v, 320) = 1.0f;  // 5 pixels: an obstacle
  EXPECT_EQ(run(p).distances_cm[centre], 100);
}

TEST(ObstacleDistance, CloserThanMinimumIsClamped) {
  const Pinhole cam;
  const ObstacleDistance od = from_scene(SyntheticScene().plane({0, 0, 1}, -0.1), cam);
  for (int i = 0; i < 72; ++i) EXPECT_EQ(od.distances_cm[i], 20) << i;
}

TEST(ObstacleDistance, HeightBandSelectsObstacles) {
  const Pinhole cam;
  // A post 1.5..3 m above the camera (y negative is up), straight ahead at 3 m.
  const SyntheticScene scene =
      SyntheticScene().plane({0, 0, 1}, -8).pole(0.0, 3.0, 0.2, -3.0, -1.5);
  const int centre = element_of(from_scene(scene, cam), 0.0);
  EXPECT_NEAR(from_scene(scene, cam).distances_cm[centre], 800, 3);
  ObstacleDistanceParams p;
  p.height_band_m = 2.0;
  EXPECT_NEAR(from_scene(scene, cam, p).distances_cm[centre], 280, 5);
}

TEST(ObstacleDistance, MaxDistanceAndIncrementAreParameters) {
  const Pinhole cam;
  ObstacleDistanceParams p;
  p.max_distance_m = 5;
  p.increment_deg = 2;
  const ObstacleDistance od = from_scene(SyntheticScene().plane({0, 0, 1}, -6), cam, p);
  EXPECT_EQ(od.max_distance_cm, 500);
  EXPECT_FLOAT_EQ(od.increment_deg, 2.0f);
  ASSERT_EQ(od.elements_in_view, 39);  // ceil(77.3 / 2)
  for (int i = 0; i < 72; ++i)
    EXPECT_EQ(od.distances_cm[i], i < 39 ? 501 : ObstacleDistance::kUnknown) << i;
}

std::vector<cv::Point3f> level_scene_points() {
  std::vector<cv::Point3f> pts;
  for (double x = -3.97; x <= 4; x += 0.05)
    for (double y = -0.8; y <= 0.8; y += 0.1) pts.emplace_back(x, y, 4.0);    // wall at 4 m
  for (double y = -0.8; y <= 0.8; y += 0.02) pts.emplace_back(-1.0, y, 2.0);  // pole, left
  return pts;
}

TEST(ObstacleDistanceFromPoints, FanCentredStraightAhead) {
  const ObstacleDistance od = obstacle_distance_from_points(level_scene_points(), 90, {});
  EXPECT_FLOAT_EQ(od.increment_deg, 1.25f);
  EXPECT_FLOAT_EQ(od.angle_offset_deg, -44.375f);
  EXPECT_EQ(od.elements_in_view, 72);
  const int pole = element_of(od, std::atan2(-1.0, 2.0) / kDeg);
  EXPECT_LT(pole, 36);                    // left of centre: negative angle
  EXPECT_EQ(od.distances_cm[pole], 224);  // sqrt(1 + 4) m
  EXPECT_NEAR(od.distances_cm[element_of(od, 0.0)], 400, 1);
  for (int i = 0; i < 72; ++i) EXPECT_NE(od.distances_cm[i], ObstacleDistance::kUnknown) << i;
}

TEST(ObstacleDistanceFromPoints, CameraToLevelRemovesPitchAndRoll) {
  const std::vector<cv::Point3f> level = level_scene_points();
  cv::Matx33d r_pitch, r_roll;
  cv::Rodrigues(cv::Vec3d(-15 * kDeg, 0, 0), r_pitch);
  cv::Rodrigues(cv::Vec3d(0, 0, 7 * kDeg), r_roll);
  const cv::Matx33d camera_to_level = r_pitch * r_roll;
  std::vector<cv::Point3f> camera;
  for (const cv::Point3f& q : level) {
    const cv::Vec3d c = camera_to_level.t() * cv::Vec3d(q.x, q.y, q.z);
    camera.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]),
                        static_cast<float>(c[2]));
  }
  ObstacleDistanceParams p;
  const ObstacleDistance expected = obstacle_distance_from_points(level, 90, p);
  p.camera_to_level = camera_to_level;
  const ObstacleDistance got = obstacle_distance_from_points(camera, 90, p);
  for (int i = 0; i < 72; ++i) EXPECT_NEAR(got.distances_cm[i], expected.distances_cm[i], 1) << i;
}

TEST(ObstacleDistanceFromPoints, NonFinitePointsAreIgnored) {
  std::vector<cv::Point3f> pts(10, cv::Point3f(NAN, 0, 1));
  pts.emplace_back(0, 0, INFINITY);
  const ObstacleDistance od = obstacle_distance_from_points(pts, 60, {});
  for (int i = 0; i < 60; ++i) EXPECT_EQ(od.distances_cm[i], kClear) << i;
}

void expect_invalid(const std::function<void()>& f, const std::string& names) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming " << names;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(ObstacleDistance, ViewColumnsNarrowTheFanToWhatIsMeasured) {
  const Pinhole cam;  // 640x480, fx 400, cx 319.5
  cv::Mat depth = SyntheticScene().plane({0, 0, 1}, -3).render(cam);
  depth.colRange(0, 160).setTo(1.0f);  // not measured: must not show up
  ObstacleDistanceParams p;
  p.view_columns = cv::Range(160, 640);
  const ObstacleDistance od =
      obstacle_distance_from_depth(depth, cam.fx, cam.fy, cam.cx, cam.cy, p);
  const double left = std::atan((160 - 0.5 - cam.cx) / cam.fx) / kDeg;
  const double right = std::atan((640 - 0.5 - cam.cx) / cam.fx) / kDeg;
  EXPECT_NEAR(od.increment_deg, 1.0, 1e-6);  // (right - left) / 72 < 1 degree
  EXPECT_NEAR(od.angle_offset_deg, left + od.increment_deg / 2, 1e-4);
  EXPECT_EQ(od.elements_in_view, int(std::ceil(right - left)));
  for (int i = 0; i < od.elements_in_view; ++i) expect_wall(od, i, 3.0);
  for (int i = od.elements_in_view; i < 72; ++i)
    EXPECT_EQ(od.distances_cm[i], ObstacleDistance::kUnknown) << "element " << i;
}

TEST(ObstacleDistance, BadInputThrowsNamingTheArgument) {
  const Pinhole cam;
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(1));
  const auto run = [&](const cv::Mat& d, double fx, const ObstacleDistanceParams& p) {
    obstacle_distance_from_depth(d, fx, cam.fy, cam.cx, cam.cy, p);
  };
  const ObstacleDistanceParams ok;
  expect_invalid([&] { run(cv::Mat(), cam.fx, ok); }, "depth");
  expect_invalid([&] { run(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), cam.fx, ok); }, "depth");
  expect_invalid([&] { run(depth, 0, ok); }, "fx");
  expect_invalid([&] { obstacle_distance_from_depth(depth, 400, -1, 0, 0, ok); }, "fy");
  expect_invalid([&] { obstacle_distance_from_depth(depth, 400, 400, NAN, 0, ok); }, "cx");
  const auto with = [&](auto change, const std::string& name) {
    ObstacleDistanceParams p;
    change(p);
    expect_invalid([&] { run(depth, cam.fx, p); }, name);
    expect_invalid([&] { obstacle_distance_from_points({}, 60, p); }, name);
  };
  with([](ObstacleDistanceParams& p) { p.height_band_m = 0; }, "height_band_m");
  with([](ObstacleDistanceParams& p) { p.min_distance_m = 0; }, "min_distance_m");
  with([](ObstacleDistanceParams& p) { p.max_distance_m = 0.1; }, "max_distance_m");
  with([](ObstacleDistanceParams& p) { p.max_distance_m = 700; }, "max_distance_m");
  with([](ObstacleDistanceParams& p) { p.increment_deg = -1; }, "increment_deg");
  with([](ObstacleDistanceParams& p) { p.increment_deg = 0.5; }, "increment_deg");
  with([](ObstacleDistanceParams& p) { p.min_points = 0; }, "min_points");
  with([](ObstacleDistanceParams& p) { p.camera_to_level = cv::Matx33d::eye() * 2; },
       "camera_to_level");
  with([](ObstacleDistanceParams& p) { p.ground = GroundPlane{{0, 0, 0}, 1, 0}; }, "ground");
  for (const cv::Range bad : {cv::Range(-1, 10), cv::Range(10, 10), cv::Range(600, 641)}) {
    ObstacleDistanceParams p;
    p.view_columns = bad;
    expect_invalid([&] { run(depth, cam.fx, p); }, "view_columns");
  }
  expect_invalid([] { obstacle_distance_from_points({}, 0, {}); }, "horizontal_fov_deg");
  expect_invalid([] { obstacle_distance_from_points({}, 400, {}); }, "horizontal_fov_deg");
}

}  // namespace
}  // namespace uav
