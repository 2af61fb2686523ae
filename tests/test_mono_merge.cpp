// merge_obstacles on hand-placed points: ground points never join an outline, and a face found
// by its silhouette alone is an obstacle with its outline's distance and no interior points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mono/ground_points.hpp"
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

// SIFT points on the ground from 2 to 14 m and on a wall 14.7 m ahead, from y = top down.
std::vector<MonoPoint> ground_and_wall(double top) {
  std::vector<MonoPoint> sift;
  for (double z = 2; z <= 14; z += 0.3)
    for (double x = -3; x <= 3; x += 0.3) sift.push_back(at(x, 1.2, z, false));
  for (double x = -7; x <= 7; x += 0.25)
    for (double y = top; y <= 1.15; y += 0.12) sift.push_back(at(x, y, 14.7, false));
  return sift;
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

// A wall 14.7 m away on the ground, seen beside a far pole and through a frame. The pole's
// cluster also holds three points at its depth 30 px to its left (30 cm above the ground, so
// not taken for ground beside its foot: stray points), so its hull reaches over the wall:
// those wall points are beside the pole, not seen through it (its points lie on one side of
// them only), and it is not `open`. The frame's bars surround its hole: the wall points there
// make it `open`, also where the frame is cut by the image's left border (its left post out
// of view).
TEST(MonoMerge, WallBesideAPoleIsNotSeenThroughIt) {
  std::vector<MonoPoint> mops, sift;
  for (double z = 2; z <= 14; z += 0.3)
    for (double x = -3; x <= 3; x += 0.3) sift.push_back(at(x, 1.2, z, false));
  for (double x = -7; x <= 7; x += 0.25)
    for (double y = -1; y <= 1.15; y += 0.1) sift.push_back(at(x, y, 14.7, false));
  for (double y = -1.0; y <= 1.1; y += 0.1) {
    mops.push_back(at(0.0, y, 9.6));
    mops.push_back(at(0.12, y, 9.6));
  }
  for (double x : {-0.66, -0.6, -0.54}) mops.push_back(at(x, 0.9, 9.7));
  const cv::Size image(640, 480);
  auto over = [&](const std::vector<MonoObstacle>& out, cv::Point2f q) {
    const MonoObstacle* hit = nullptr;
    for (const auto& o : out)
      if (o.bbox_px.contains(q) && (!hit || o.bbox_px.area() < hit->bbox_px.area())) hit = &o;
    return hit;
  };
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, image);
  const MonoObstacle* pole = over(out, at(0.06, 0.0, 9.6).pixel);
  ASSERT_NE(pole, nullptr);
  EXPECT_NEAR(pole->outline_distance_m, 9.6, 0.2);
  ASSERT_LE(pole->bbox_px.x, at(-0.6, 0.9, 9.7).pixel.x) << "no spill to test: " << pole->bbox_px;
  EXPECT_GT(pole->beside_points, 0);
  EXPECT_NE(pole->kind, ObstacleKind::Open) << "DS " << pole->interior_distance_m.value_or(-1);

  // A 2 x 2 m frame at 6 m with 0.15 m bars, once whole and once with its left post past the
  // image's left border (u < 0: x < -4.29 m at 6 m).
  for (double left : {-1.0, -4.6}) {
    SCOPED_TRACE(left);
    std::vector<MonoPoint> frame;
    for (double t = 0; t <= 1.0001; t += 0.05) {
      const double x = left + 2.0 * t, y = -0.8 + 2.0 * t;
      for (double d : {0.0, 0.15})
        for (const MonoPoint& m : {at(x, -0.8 + d, 6.0), at(x, 1.05 + d, 6.0),  // beam, sill
                                   at(left + d, y, 6.0), at(left + 1.85 + d, y, 6.0)})  // posts
          if (m.pixel.x >= 0) frame.push_back(m);
    }
    const auto f = merge_obstacles(frame, sift, MonoParams{}, {}, image);
    const MonoObstacle* hit = over(f, at(left + 1.0, 0.2, 6.0).pixel);
    ASSERT_NE(hit, nullptr);
    EXPECT_NEAR(hit->outline_distance_m, 6.0, 0.1);
    EXPECT_EQ(hit->beside_points, 0);
    EXPECT_EQ(hit->kind, ObstacleKind::Open) << to_string(hit->kind);
  }
}

// The ground a small share of the points (6 %): foliage overhead (3-6 m ahead, 2.5-4 m above
// the camera) fills most of the view, with a box 7.6 m ahead on the ground. A triple of points
// drawn from all of them is all ground once in 4000 draws, and 300 draws miss it; drawn from those
// below the camera, once in 5: the RANSAC plane is the ground.
TEST(MonoMerge, GroundPlaneIsFoundWhereItHoldsFewOfThePoints) {
  std::vector<MonoPoint> pts;
  for (double z = 3; z <= 12; z += 0.9)
    for (double x = -2; x <= 2; x += 0.45) pts.push_back(at(x, 1.2, z));
  const std::size_t n_ground = pts.size();
  for (int i = 0; i < 1500; ++i)  // scattered by fractional parts of multiples (deterministic)
    pts.push_back(at(-6 + 12 * std::fmod(i * 0.618034, 1.0),
                     -4 + 1.5 * std::fmod(i * 0.414214, 1.0),
                     3 + 3 * std::fmod(i * 0.732051, 1.0)));
  for (double x = 0; x <= 0.6; x += 0.1)
    for (double y = 0; y <= 1.1; y += 0.12) pts.push_back(at(x, y, 7.6));
  ASSERT_LT(double(n_ground), 0.07 * double(pts.size()));
  std::vector<const MonoPoint*> all;
  for (const auto& m : pts) all.push_back(&m);
  cv::Vec4d plane;
  const std::vector<bool> on = mono::ground_points(all, MonoParams{}, &plane);
  EXPECT_NEAR(plane[1], -1.0, 0.01) << plane;
  EXPECT_NEAR(plane[3], 1.2, 0.03) << plane;
  int box_on = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    box_on += on[i] && pts[i].point.z < 8 && pts[i].point.y < 1.0;
  EXPECT_EQ(box_on, 0) << "box points taken for ground";
  EXPECT_GE(std::count(on.begin(), on.begin() + long(n_ground), true), long(n_ground) * 9 / 10);
}

// Far ahead, near the epipole of a forward motion, a box's points move too little between the
// views for the triangulation's parallax limit: only its coarse points outline it. A far box
// 9 m ahead (depths +-5 %) before a wall 15 m away whose points near the epipole are noisier
// (+-15 %) and trail towards the box: the box is an obstacle of its own, not part of the wall.
TEST(MonoMerge, FarBoxNearTheEpipoleIsOutlinedByItsCoarsePoints) {
  std::vector<MonoPoint> mops, sift, coarse;
  for (double z = 2; z <= 14; z += 0.3)
    for (double x = -3; x <= 3; x += 0.3) sift.push_back(at(x, 1.2, z, false));
  int k = 0;
  auto noisy = [&](double x, double y, double z, double err) {  // along the ray
    const double s = 1.0 + err * double((k++ * 7) % 9 - 4) / 4.0;
    return at(x * s, y * s, z * s);
  };
  auto in_box = [](double x, double y) { return x > -0.1 && x < 0.5 && y > -0.1; };
  for (double x = -7; x <= 7; x += 0.25)
    for (double y = -1; y <= 1.15; y += 0.1) {
      if (in_box(x * 9 / 15, y * 9 / 15)) continue;  // behind the box
      const bool near_epipole = std::abs(x) < 2 && std::abs(y) < 1.2;
      (near_epipole ? coarse : mops).push_back(noisy(x, y, 15, near_epipole ? 0.15 : 0.01));
    }
  for (double x = -0.05; x <= 0.45; x += 0.1)
    for (double y = 0.0; y <= 1.1; y += 0.1) coarse.push_back(noisy(x, y, 9, 0.05));
  const cv::Rect2d truth(at(-0.05, 0.0, 9).pixel, at(0.45, 1.1, 9).pixel);
  auto box_at_9m = [&](const std::vector<MonoObstacle>& out) -> const MonoObstacle* {
    for (const auto& o : out) {
      const double inter = (o.bbox_px & truth).area();
      if (inter > 0.5 * (o.bbox_px | truth).area() && std::abs(o.outline_distance_m - 9) < 0.9)
        return &o;
    }
    return nullptr;
  };
  const cv::Size image(640, 480);
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, image, coarse);
  const MonoObstacle* box = box_at_9m(out);
  ASSERT_NE(box, nullptr) << "the far box is not an obstacle of its own";
  EXPECT_GT(box->near_epipole_points, 40);
  EXPECT_TRUE(box->kind == ObstacleKind::Closed || box->kind == ObstacleKind::Convex)
      << to_string(box->kind);
  EXPECT_EQ(box_at_9m(merge_obstacles(mops, sift, MonoParams{}, {}, image)), nullptr)
      << "without its coarse points the test would not need them";
}

// A frame whose weakly textured bars give points mostly low down (sill and the posts' feet, dense)
// and a few high up, one at a time: a point halfway up each post, two at each post's top, one at
// the beam's middle, each further than cluster_px from the next and over part_gap_px from the
// feet. Its outline spans the whole frame, through which the wall 14.7 m away is seen: `open`,
// near and tall (1.3 x 2.4 m at 3.2 m) as far and wide (2.6 x 1.5 m at 6 m). A box 2.5 m ahead
// with a stray point at its depth off its corner keeps its own outline and stays closed.
TEST(MonoMerge, FrameOutlineSpansTheFrameFromItsFewUpperPoints) {
  const std::vector<MonoPoint> sift = ground_and_wall(-3);
  const cv::Size image(640, 480);
  struct Shape {
    double left, width, height, z;
  };
  for (const Shape& s : {Shape{-0.5, 1.3, 2.4, 3.2}, Shape{-1.6, 2.6, 1.5, 6.0}}) {
    SCOPED_TRACE(s.z);
    const double bottom = 1.2 - 0.3, top = bottom - s.height, bar = 0.15;
    std::vector<MonoPoint> mops;
    for (double x = s.left; x <= s.left + s.width + 1e-9; x += 0.1)
      for (double y = bottom - bar; y <= bottom + 1e-9; y += 0.05) mops.push_back(at(x, y, s.z));
    for (double y = bottom - 0.3 * s.height; y < bottom - bar; y += 0.08)
      for (double x : {s.left, s.left + bar, s.left + s.width - bar, s.left + s.width})
        mops.push_back(at(x, y, s.z));
    for (double post : {s.left + bar / 2, s.left + s.width - bar / 2}) {
      mops.push_back(at(post, bottom - 0.65 * s.height, s.z));
      mops.push_back(at(post, top + 0.12, s.z));
      mops.push_back(at(post, top + 0.02, s.z * 1.02));
    }
    mops.push_back(at(s.left + s.width / 2, top + 0.05, s.z * 0.98));
    const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, image);
    const MonoObstacle* frame = nullptr;
    for (const auto& o : out)
      if (std::abs(o.outline_distance_m - s.z) < 0.1 * s.z) frame = &o;
    ASSERT_NE(frame, nullptr);
    EXPECT_LE(frame->bbox_px.y, at(0, top + 0.05, s.z).pixel.y) << "outline " << frame->bbox_px;
    EXPECT_EQ(frame->kind, ObstacleKind::Open) << to_string(frame->kind);
  }
  std::vector<MonoPoint> box;
  for (double x = 0.6; x <= 1.4001; x += 0.1)
    for (double y = -0.2; y <= 1.1001; y += 0.1) box.push_back(at(x, y, 2.5));
  box.push_back(at(1.9, -0.6, 2.5));  // 54 px right of and 72 px above its corner
  const cv::Rect2d face(at(0.6, -0.2, 2.5).pixel, at(1.4, 1.1, 2.5).pixel);
  std::vector<MonoPoint> seen;  // the wall and ground the box does not hide
  for (const auto& m : sift)
    if (!face.contains(m.pixel)) seen.push_back(m);
  const auto out = merge_obstacles(box, seen, MonoParams{}, {}, image);
  ASSERT_FALSE(out.empty());
  EXPECT_NEAR(out[0].outline_distance_m, 2.5, 0.01);
  EXPECT_GE(out[0].bbox_px.y, at(1.0, -0.2, 2.5).pixel.y - 1) << "outline " << out[0].bbox_px;
  EXPECT_EQ(out[0].kind, ObstacleKind::Closed) << to_string(out[0].kind);
}

// Far ahead a pixel of matching error moves a depth by 15 %: a box 9.5 m ahead (its points'
// depths +-25 %) before a wall 14.7 m away (+-25 %, the two ranges overlap) is chained to the
// wall's cluster by its noisiest points. It is split off as an obstacle of its own, at its
// depth, and the wall stays one obstacle behind it.
TEST(MonoMerge, FarBoxChainedToTheWallIsSplitOffIt) {
  std::vector<MonoPoint> mops, sift;
  int k = 0;
  auto noisy = [&](double x, double y, double z) {  // along the ray, -25 % .. +25 %
    const double s = 1.0 + 0.25 * double((k++ * 7) % 9 - 4) / 4.0;
    return at(x * s, y * s, z * s);
  };
  auto in_box = [](double x, double y) { return x > -0.05 && x < 0.55 && y > -0.35; };
  for (double x = -7; x <= 7; x += 0.3)
    for (double y = -1.5; y <= 1.15; y += 0.15)
      if (!in_box(x * 9.5 / 14.7, y * 9.5 / 14.7)) mops.push_back(noisy(x, y, 14.7));
  for (double x = 0.0; x <= 0.5001; x += 0.1)
    for (double y = -0.3; y <= 1.1001; y += 0.1) mops.push_back(noisy(x, y, 9.5));
  const cv::Rect2d truth(at(0.0, -0.3, 9.5).pixel, at(0.5, 1.1, 9.5).pixel);
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, cv::Size(640, 480));
  const MonoObstacle* box = nullptr;
  int walls = 0;
  for (const auto& o : out) {
    if ((o.bbox_px & truth).area() > 0.5 * (o.bbox_px | truth).area()) box = &o;
    walls += std::abs(o.outline_distance_m - 14.7) < 1.5;
  }
  ASSERT_NE(box, nullptr) << "the far box is not an obstacle of its own";
  EXPECT_NEAR(box->outline_distance_m, 9.5, 1.0);
  EXPECT_EQ(walls, 1);
}

// Far ahead, ground points whose depths are 15 % short of the plane (a pixel of matching error
// there) pass the ground test and join the cluster of a far box standing on that ground: the
// box's outline keeps to the columns of its body, and with the wall 14.7 m away inside a hull
// that spilled along the ground it would be called open.
TEST(MonoMerge, GroundBesideAFarBoxFootStaysOutOfItsOutline) {
  std::vector<MonoPoint> mops, sift;
  for (double z = 2; z <= 14; z += 0.3)
    for (double x = -3; x <= 3; x += 0.3) mops.push_back(at(x, 1.2, z));
  for (double z = 10.4; z <= 11.6; z += 0.3)
    for (double x = 0.7; x <= 2.0; x += 0.08) mops.push_back(at(0.85 * x, 1.02, 0.85 * z));
  for (double x = 0.0; x <= 0.5001; x += 0.1)
    for (double y = -0.6; y <= 1.2001; y += 0.1) mops.push_back(at(x, y, 10.0));
  const cv::Rect2d body(at(0.0, -0.6, 10.0).pixel, at(0.5, 1.2, 10.0).pixel);
  for (double x = -7; x <= 7; x += 0.25)
    for (double y = -2; y <= 1.15; y += 0.12)
      if (!body.contains(at(x, y, 14.7).pixel)) sift.push_back(at(x, y, 14.7, false));
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, cv::Size(640, 480));
  const MonoObstacle* box = nullptr;
  for (const auto& o : out)
    if ((o.bbox_px & body).area() > 0.5 * body.area()) box = &o;
  ASSERT_NE(box, nullptr);
  EXPECT_NEAR(box->outline_distance_m, 10.0, 0.3);
  EXPECT_LE(box->bbox_px.br().x, body.br().x + 10) << "outline " << box->bbox_px;
  EXPECT_NE(box->kind, ObstacleKind::Open);
}

// A pole 0.25 m wide 7.4 m ahead stands 3 px beside the left post of a 1.8 x 1.8 m frame 6.4 m
// ahead. Their points' depths are +-5 % and +-4 % (a fraction of a pixel far ahead), so the
// frame's farthest points chain the pole's nearest into one cluster. The pole is split off:
// the frame's outline starts at its post, at its own depth, and it is open; the pole is an
// obstacle at its depth. A box whose receding side face ramps from its front's depth (2.5 m)
// to 3.3 m over 26 px stays one obstacle.
TEST(MonoMerge, PoleBesideAFrameIsSplitOffItsOutline) {
  const std::vector<MonoPoint> sift = ground_and_wall(-2);
  int k = 0;
  auto noisy = [&](double x, double y, double z, double spread) {  // along the ray
    const double s = 1.0 + spread * double((k++ * 7) % 5 - 2) / 2.0;
    return at(x * s, y * s, z * s);
  };
  const double left = -0.6, bar = 0.15;
  std::vector<MonoPoint> mops;
  for (double t = 0; t <= 1.0001; t += 0.05) {
    const double x = left + 1.8 * t, y = -0.9 + 1.8 * t;
    for (double d : {0.0, bar})
      for (const cv::Point2d q : {cv::Point2d(x, -0.9 + d), cv::Point2d(x, 0.75 + d),
                                  cv::Point2d(left + d, y), cv::Point2d(left + 1.65 + d, y)})
        mops.push_back(noisy(q.x, q.y, 6.4, 0.05));
  }
  for (double y = -1.3; y <= 1.0001; y += 0.1)
    for (double x : {-1.0, -0.875, -0.75}) mops.push_back(noisy(x, y, 7.4, 0.04));
  const cv::Size image(640, 480);
  const float pole_right = at(-0.75, 0, 7.4).pixel.x;
  const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, image);
  const MonoObstacle *frame = nullptr, *pole = nullptr;
  for (const auto& o : out) {
    if (o.bbox_px.contains(at(left + 0.9, 0.0, 6.4).pixel)) frame = &o;
    if (o.bbox_px.contains(at(-0.875, 0.0, 7.4).pixel) && o.bbox_px.width < 30) pole = &o;
  }
  ASSERT_NE(frame, nullptr);
  EXPECT_GT(frame->bbox_px.x, pole_right) << "the outline spills over the pole: " << frame->bbox_px;
  EXPECT_NEAR(frame->outline_distance_m, 6.4, 0.15);
  EXPECT_EQ(frame->kind, ObstacleKind::Open) << to_string(frame->kind);
  ASSERT_NE(pole, nullptr) << "the pole is not an obstacle of its own";
  EXPECT_NEAR(pole->outline_distance_m, 7.4, 0.3);

  std::vector<MonoPoint> box;
  for (double y = -0.2; y <= 1.1001; y += 0.1) {
    for (double x = -1.4; x <= -0.5999; x += 0.1) box.push_back(at(x, y, 2.5));
    for (double z = 2.6; z <= 3.3001; z += 0.1) box.push_back(at(-0.6, y, z));
  }
  const auto ramp = merge_obstacles(box, {}, MonoParams{}, {}, image);
  ASSERT_EQ(ramp.size(), 1u) << "the side face was split off its box";
  EXPECT_GE(ramp[0].bbox_px.br().x, at(-0.6, 0, 3.3).pixel.x - 1) << ramp[0].bbox_px;
}

// A near tall frame (1.3 x 2.4 m at 4.1 m, 0.15 m bars) whose left post and sill give dense
// points and whose beam and right post give one point, at its top right corner: the wall
// 14.7 m away seen between them is seen through it, `open`. Seen from most of its hole the post
// and the sill leave a gap of more than 135 degrees (the corner's single point is not dense),
// and the two posts' rule finds no right post: without the three sides' rule the wall points
// are all beside it and it is `closed`.
TEST(MonoMerge, FrameBoundOnThreeSidesIsOpen) {
  const std::vector<MonoPoint> sift = ground_and_wall(-3);
  const cv::Size image(640, 480);
  const double left = -1.8, width = 1.3, bottom = 0.9, top = bottom - 2.4, bar = 0.15, z = 4.1;
  std::vector<MonoPoint> mops;
  for (double y = top; y <= bottom + 1e-9; y += 0.08)
    for (double x : {left, left + bar}) mops.push_back(at(x, y, z));
  for (double x = left + 2 * bar; x <= left + width + 1e-9; x += 0.1)
    for (double y : {bottom - bar, bottom}) mops.push_back(at(x, y, z));
  mops.push_back(at(left + width - bar / 2, top + bar / 2, z));
  const cv::Rect2d frame(at(left, top, z).pixel, at(left + width, bottom, z).pixel);
  const cv::Rect2d hole(at(left + bar, top + bar, z).pixel,
                        at(left + width - bar, bottom - bar, z).pixel);
  std::vector<MonoPoint> seen;  // the wall and ground the bars do not hide
  for (const auto& m : sift)
    if (!frame.contains(m.pixel) || hole.contains(m.pixel)) seen.push_back(m);
  const auto out = merge_obstacles(mops, seen, MonoParams{}, {}, image);
  const MonoObstacle* hit = nullptr;
  for (const auto& o : out)
    if (std::abs(o.outline_distance_m - z) < 0.1 * z) hit = &o;
  ASSERT_NE(hit, nullptr);
  EXPECT_GE(hit->bbox_px.y, frame.y - 1);
  EXPECT_LE(hit->bbox_px.y, frame.y + 1) << "the corner point is not in the outline";
  EXPECT_GT(hit->interior_points, 20);
  EXPECT_EQ(hit->beside_points, 0) << hit->interior_points << " interior points";
  EXPECT_EQ(hit->kind, ObstacleKind::Open)
      << to_string(hit->kind) << " DS " << hit->interior_distance_m.value_or(-1) << " from "
      << hit->interior_points << " points";
}

// A 2 x 2 m frame 6 m ahead whose hole shows the wall 14.7 m away near the epipole only: the
// wall there gives points near the epipole (depths +-15 %), no ranged ones. With an uncertainty
// of 0.3 of their depth per pixel they lie behind the frame by T2 even a pixel nearer, and the
// frame's bars surround them: background seen through it, `open`. The same points with an
// uncertainty of 1.5 (a pixel nearer puts them at 40 % of their depth, within T2 of the frame's)
// are no evidence, nor are four precise ones (fewer than min_outline_points): `closed`.
TEST(MonoMerge, FrameHoleNearTheEpipoleIsSeenThroughByItsPointsThatItsDepthCannotReach) {
  const double left = -1.0, bar = 0.15, z = 6.0;
  std::vector<MonoPoint> mops;
  for (double t = 0; t <= 1.0001; t += 0.05) {
    const double x = left + 2.0 * t, y = -0.8 + 2.0 * t;
    for (double d : {0.0, bar})
      for (const MonoPoint& m : {at(x, -0.8 + d, z), at(x, 1.05 + d, z),          // beam, sill
                                 at(left + d, y, z), at(left + 1.85 + d, y, z)})  // posts
        mops.push_back(m);
  }
  const cv::Rect2d frame(at(left, -0.8, z).pixel, at(left + 2.0, 1.2, z).pixel);
  const cv::Rect2d hole(at(left + bar, -0.8 + bar, z).pixel, at(left + 1.85, 1.05, z).pixel);
  std::vector<MonoPoint> sift;  // the ranged wall and ground outside the frame
  for (const auto& m : ground_and_wall(-3))
    if (!frame.contains(m.pixel)) sift.push_back(m);
  auto hole_points = [&](double uncertainty) {
    std::vector<MonoPoint> near_epipole;
    int k = 0;
    for (double x = -4; x <= 4; x += 0.25)
      for (double y = -2; y <= 1.15; y += 0.15) {
        const double s = 1.0 + 0.15 * double((k++ * 7) % 9 - 4) / 4.0;  // along the ray
        MonoPoint m = at(x * s, y * s, 14.7 * s);
        m.depth_uncertainty = uncertainty;
        if (hole.contains(m.pixel)) near_epipole.push_back(m);
      }
    return near_epipole;
  };
  const cv::Size image(640, 480);
  auto frame_of = [&](const std::vector<MonoPoint>& c) {
    const auto out = merge_obstacles(mops, sift, MonoParams{}, {}, image, c);
    for (const auto& o : out)
      if (std::abs(o.outline_distance_m - z) < 0.1 * z) return o;
    ADD_FAILURE() << "no frame";
    return MonoObstacle{};
  };
  const std::vector<MonoPoint> precise = hole_points(0.3);
  ASSERT_GE(precise.size(), 30u);
  const MonoObstacle seen = frame_of(precise);
  EXPECT_GE(seen.interior_points, 30);
  EXPECT_EQ(seen.kind, ObstacleKind::Open) << to_string(seen.kind);
  const MonoObstacle vague = frame_of(hole_points(1.5));
  EXPECT_EQ(vague.interior_points, 0);
  EXPECT_EQ(vague.kind, ObstacleKind::Closed) << to_string(vague.kind);
  const MonoObstacle few = frame_of({precise.begin(), precise.begin() + 4});
  EXPECT_EQ(few.interior_points, 0);
  EXPECT_EQ(few.kind, ObstacleKind::Closed) << to_string(few.kind);
}

}  // namespace
}  // namespace uav
