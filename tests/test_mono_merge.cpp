// merge_obstacles on hand-placed points: ground points never join an outline, and a face found
// by its silhouette alone is an obstacle with its outline's distance and no interior points.
#include <gtest/gtest.h>

#include "uav/mono_detector.hpp"

namespace uav {
namespace {

// CUR camera 1.2 m above the ground (y down), f = 448 px, principal point (320, 240).
MonoPoint at(double x, double y, double z, bool mops = true) {
  return {cv::Point2f(float(448 * x / z + 320), float(448 * y / z + 240)), {x, y, z}, mops};
}

// A 1 m wide face standing on the ground 4 m ahead, and ground points from 2 to 10 m around it.
std::vector<MonoPoint> face_and_ground(std::vector<MonoPoint>& sift) {
  std::vector<MonoPoint> mops;
  for (double x = -0.5; x <= 0.5001; x += 0.1)
    for (double y = 0.2; y <= 1.2001; y += 0.1) mops.push_back(at(x, y, 4.0));
  for (double z = 2; z <= 10; z += 0.15)
    for (double x = -2; x <= 2; x += 0.25) {
      mops.push_back(at(x, 1.2, z));
      sift.push_back(at(x + 0.1, 1.2, z + 0.05, false));
    }
  return mops;
}

TEST(MonoMerge, GroundPointsNeverJoinAnOutline) {
  std::vector<MonoPoint> sift;
  const std::vector<MonoPoint> mops = face_and_ground(sift);
  const auto out = merge_obstacles(mops, sift, MonoParams{});
  ASSERT_EQ(out.size(), 1u) << "ground points formed an obstacle";
  const MonoObstacle& o = out[0];
  EXPECT_NEAR(o.outline_distance_m, 4.0, 0.01);
  // The face's lowest row is v = 448 * 1.2 / 4 + 240 = 374.4; the ground just in front of it
  // (z 3.6-4.0, within the clustering's depth ratio) lies below that and is not in the outline.
  EXPECT_LE(o.bbox_px.br().y, 375.5);
  MonoParams keep;
  keep.remove_ground = false;
  const auto spilled = merge_obstacles(mops, sift, keep);
  double lowest = 0;  // of the outline over the face's centre
  for (const auto& s : spilled)
    if (s.bbox_px.contains(at(0, 0.7, 4.0).pixel)) lowest = std::max(lowest, s.bbox_px.br().y);
  EXPECT_GT(lowest, 380) << "without the ground plane the test would not see a spill";
}

TEST(MonoMerge, SilhouetteFaceWithoutInteriorPointsIsAClosedObstacle) {
  std::vector<MonoPoint> sift;
  const std::vector<MonoPoint> ground = [&] {
    std::vector<MonoPoint> s;
    return face_and_ground(s);
  }();
  std::vector<MonoPoint> mops;  // ground only: the face gave no points
  for (const auto& m : ground)
    if (m.point.y > 1.19) mops.push_back(m);
  SilhouetteFace f;
  f.depth_m = 2.5;
  for (const cv::Point3d x : {cv::Point3d(1.0, 0.0, 2.5), cv::Point3d(2.0, 0.0, 2.5),
                              cv::Point3d(2.0, 1.2, 2.5), cv::Point3d(1.0, 1.2, 2.5)}) {
    f.outline_m.push_back(x);
    f.outline.push_back(at(x.x, x.y, x.z).pixel);
  }
  SilhouetteFace on_ground = f;  // a flat patch of the ground itself
  for (auto& x : on_ground.outline_m) x.y = 1.2;
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {f, on_ground});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].silhouette);
  EXPECT_EQ(out[0].interior_points, 0);
  EXPECT_FALSE(out[0].interior_distance_m.has_value());
  EXPECT_EQ(out[0].kind, ObstacleKind::Closed);
  EXPECT_DOUBLE_EQ(out[0].outline_distance_m, 2.5);
}

// A far pole before a textured wall, on ground whose points carry depth errors along their rays
// (+-4 %, as far ground points triangulate). The ground test is along each point's ray: the
// pole's foot (5-20 cm above the ground at 8 m) stays in its outline, where a tolerance in
// height growing with depth (0.05 m + 0.02 z: 21 cm at 8 m) took it for ground; the ground
// beside the foot does not widen the outline; the wall does not tilt the plane.
TEST(MonoMerge, FarPoleKeepsItsFootAndNoGround) {
  std::vector<MonoPoint> mops, sift;
  int k = 0;
  auto noisy = [&](double x, double y, double z) {  // along the ray: x, y, z scale together
    const double s = 1.0 + 0.04 * double((k++ * 7) % 9 - 4) / 4.0;
    return at(x * s, y * s, z * s);
  };
  for (double z = 2; z <= 12; z += 0.2)
    for (double x = -3; x <= 3; x += 0.3) mops.push_back(noisy(x, 1.2, z));
  for (double x = -7; x <= 7; x += 0.2)
    for (double y = -1; y <= 1.15; y += 0.05) mops.push_back(at(x, y, 14.7));
  for (double y = -0.6; y <= 1.1201; y += 0.04) {
    mops.push_back(at(0.0, y, 8.0));
    mops.push_back(at(0.12, y, 8.0));
  }
  const auto out = merge_obstacles(mops, sift, MonoParams{});
  const cv::Point2f pole = at(0.06, 0.3, 8.0).pixel;
  const MonoObstacle* hit = nullptr;
  for (const auto& o : out)
    if (o.bbox_px.contains(pole) && std::abs(o.outline_distance_m - 8.0) < 0.5) hit = &o;
  ASSERT_NE(hit, nullptr) << "the pole is not an obstacle";
  // The pole spans u = 320..326.7 px; its outline may not reach over the ground beside it.
  EXPECT_LE(hit->bbox_px.width, 12) << "outline spilled onto the ground: box " << hit->bbox_px;
  // Its foot: y = 1.08 m at 8 m is v = 300.5.
  EXPECT_GE(hit->bbox_px.br().y, at(0, 1.08, 8.0).pixel.y) << "the foot was taken for ground";
  EXPECT_NE(hit->kind, ObstacleKind::Open);
}

}  // namespace
}  // namespace uav
