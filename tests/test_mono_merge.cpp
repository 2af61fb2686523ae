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

}  // namespace
}  // namespace uav
