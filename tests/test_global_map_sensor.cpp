// GlobalMap's stereo sensor model: points spread over the cells their depth sigma reaches,
// points past max_sigma_m only clear, a standing camera with stereo noise converges; the
// ground height filter.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "map_test_helpers.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/ground_height.hpp"

namespace uav {
namespace {

using testkit::Course;
using testkit::look_pose;
using testkit::render_points;

constexpr double kSigmaD = 0.4;  // px, the SGM matcher's (StereoObstacleDetector)

/// The sensor model of a rig with f B = `focal_baseline` for points `spacing_rad` apart
/// (face_points at 3 m: 0.02 / 3 rad; render_points: step / fx).
GlobalMapParams stereo_params(double focal_baseline, double spacing_rad = 0.02 / 3) {
  return stereo_map_params(kSigmaD, focal_baseline, spacing_rad);
}

/// Points of a flat face at forward distance x (camera looking along +x from (0, 0, 1.5)):
/// lateral y in [-0.6, 0.6], heights 0.5 .. 2.0 m, every 2 cm.
std::vector<cv::Vec3f> face_points(double x) {
  std::vector<cv::Vec3f> out;
  for (double y = -0.6; y <= 0.6; y += 0.02)
    for (double h = 0.5; h <= 2.0; h += 0.02)
      out.emplace_back(float(-y), float(1.5 - h), float(x));  // camera: x right, y down
  return out;
}

/// Stereo-like noise: each point's disparity fB / z gets Gaussian noise of sigma_d; a fraction
/// `outliers` of the points gets a random disparity instead (mismatches, 0.8 .. 20 m).
std::vector<cv::Vec3f> stereo_noise(const std::vector<cv::Vec3f>& pts, double fb, cv::RNG& rng,
                                    double outliers) {
  std::vector<cv::Vec3f> out;
  out.reserve(pts.size());
  for (const cv::Vec3f& p : pts) {
    const double z = p[2];
    double d = fb / z + rng.gaussian(kSigmaD);
    if (rng.uniform(0.0, 1.0) < outliers) d = rng.uniform(fb / 20, fb / 0.8);
    if (d <= 0.05) continue;
    out.push_back(p * float(fb / d / z));
  }
  return out;
}

TEST(GlobalMapSensor, ModelIsValidated) {
  GlobalMapParams p;
  p.disparity_sigma_px = 0.4;  // without f B
  EXPECT_THROW(GlobalMap{p}, Error);
  p.focal_baseline_px_m = 27;
  p.max_sigma_m = -1;
  EXPECT_THROW(GlobalMap{p}, Error);
  p.max_sigma_m = NAN;  // half a cell
  const GlobalMap map(p);
  EXPECT_NEAR(map.max_sigma_depth(), std::sqrt(0.15 * 27 / 0.4), 1e-12);
  EXPECT_NEAR(map.depth_sigma(3.0), 9 * 0.4 / 27, 1e-12);
  EXPECT_TRUE(std::isinf(GlobalMap().max_sigma_depth()));
  EXPECT_EQ(GlobalMap().depth_sigma(10.0), 0.0);
}

/// `n` points of a small patch at forward distance x: lateral 0.1 .. 0.18 m (2 cm apart), heights
/// 1.0 .. 1.4 m.
std::vector<cv::Vec3f> patch_points(double x, int n) {
  std::vector<cv::Vec3f> out;
  for (int i = 0; i < n; ++i)
    out.emplace_back(float(-0.1 - 0.02 * (i % 5)), float(0.5 - 0.4 * (i / 5) / (n / 5)), float(x));
  return out;
}

// f B = 27 (320x240 at f 225, B 0.12): sigma_z = 0.13 m at 2.95 m. The 4636 points of a face there
// put their mean within 2 mm, so the map hits only the face's own cell (as exact points do) and
// its rays stop before it. A patch of 30 points 1 cm before the cell edge at 3.0 m: its mean is
// uncertain by 0.13 / sqrt(30) = 0.024 m, so its far node (weight 30 / 6 = 5 points) lies behind
// the edge and both cells are hits.
TEST(GlobalMapSensor, PointSpreadsOverTheCellsItMayFallIn) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams p = stereo_params(27);
  p.min_neighbour_share = 0;
  p.trust_taper = 0;  // the patch's far node is at 0.94 z_max (trust 0.39)
  GlobalMap model(p), exact, patch(p);
  for (int i = 0; i < 3; ++i) {
    model.integrate(face_points(2.95), pose, i);
    exact.integrate(face_points(2.95), pose, i);
    patch.integrate(patch_points(2.99, 30), pose, i);
  }
  const cv::Point own = exact.cell_of({2.85, 0.0}), behind = exact.cell_of({3.15, 0.0}),
                  before = exact.cell_of({2.55, 0.0});
  EXPECT_TRUE(exact.occupied(own));
  EXPECT_FALSE(exact.occupied(behind));
  EXPECT_TRUE(model.occupied(own));
  EXPECT_FALSE(model.occupied(behind));
  EXPECT_TRUE(model.known(before));
  EXPECT_FALSE(model.occupied(before));
  EXPECT_LT(model.log_odds(before), 0);
  EXPECT_EQ(model.histogram(own), exact.histogram(own));
  EXPECT_TRUE(patch.occupied(own));
  EXPECT_TRUE(patch.occupied(behind));
  // Heights are counted once per point, in the cell of its measured position.
  EXPECT_EQ(patch.histogram(behind), std::vector<int>(patch.params().hist_bins, 0));
}

// The patch with min_measured_share 0.5: the cell behind it, which only the far node reaches, is
// not a hit; with the modelled noise a third of a face's points are measured there and it is.
TEST(GlobalMapSensor, NodesAloneDoNotMakeAHit) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams share = stereo_params(27);
  share.min_measured_share = 0.5;
  GlobalMap patch(share), noisy(share);
  cv::RNG rng(5);
  for (int i = 0; i < 3; ++i) {
    patch.integrate(patch_points(2.99, 30), pose, i);
    noisy.integrate(stereo_noise(face_points(2.95), 27, rng, 0.0), pose, i);
  }
  const cv::Point own = patch.cell_of({2.85, 0.0}), behind = patch.cell_of({3.15, 0.0});
  EXPECT_TRUE(patch.occupied(own));
  EXPECT_FALSE(patch.occupied(behind));
  EXPECT_TRUE(noisy.occupied(own));
  EXPECT_TRUE(noisy.occupied(behind));
  GlobalMapParams bad = stereo_params(27);
  bad.min_measured_share = 1.5;
  EXPECT_THROW(GlobalMap{bad}, Error);
}

// A face at 2.85 m seen with the modelled noise (0.4 px, sigma_z 0.12 m): a tenth of its points
// are measured 0.15 m nearer, in the cell before it, hundreds a frame, far above the 3-point rule.
// They are the noise's tail, not a surface: with min_neighbour_share 0.2 (stereo_map_params) a cell
// needs a fifth of its densest neighbour's weight, so the cell before stays free while the four
// cells across the face, of equal weight, stay hits.
TEST(GlobalMapSensor, TailOfAFacesNoiseIsNotASurface) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams off = stereo_params(27);
  off.min_neighbour_share = 0;
  GlobalMap tails(off), map(stereo_params(27));
  EXPECT_DOUBLE_EQ(map.params().min_neighbour_share, 0.2);
  cv::RNG rng(7);
  for (int i = 0; i < 5; ++i) {
    const auto pts = stereo_noise(face_points(2.85), 27, rng, 0.0);
    tails.integrate(pts, pose, i);
    map.integrate(pts, pose, i);
  }
  const cv::Point before = map.cell_of({2.55, 0.0});
  EXPECT_TRUE(tails.occupied(before));
  EXPECT_FALSE(map.occupied(before));
  for (const double y : {-0.45, -0.15, 0.15, 0.45})
    EXPECT_TRUE(map.occupied(map.cell_of({2.85, y})));
  GlobalMapParams bad = stereo_params(27);
  bad.min_neighbour_share = 1.0;
  EXPECT_THROW(GlobalMap{bad}, Error);
}

// The same face and tail with tail_holds: the tail cell before the face, which every other hit
// rule accepts, keeps its log-odds at 1 and at 2 (never a hit, never missed: it stays at 0, and
// its account says the miss was kept), while without the option it is missed down to clamp_min.
// With a hit rule no cell meets (min_hit_points 10^6), 1 no longer holds it and 2 still does.
// The face's own cells are hits.
TEST(GlobalMapSensor, TailCellKeepsItsLogOddsWithTailHolds) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams p[4];
  for (int k = 0; k < 4; ++k) {
    p[k] = stereo_params(27);
    p[k].tail_holds = 1 + k % 2;                // 1, 2, 1, 2
    if (k >= 2) p[k].min_hit_points = 1000000;  // no hit: "hit but for the tail" never holds
  }
  EXPECT_EQ(stereo_params(27).tail_holds, 0);  // off in stereo_map_params
  GlobalMap off(stereo_params(27)), one(p[0]), two(p[1]), one_strict(p[2]), two_strict(p[3]);
  const cv::Point before = off.cell_of({2.55, 0.0});
  two.watch_cell(before);
  cv::RNG rng(7);
  for (int i = 0; i < 5; ++i) {
    const auto pts = stereo_noise(face_points(2.85), 27, rng, 0.0);
    for (GlobalMap* m : {&off, &one, &two, &one_strict, &two_strict}) m->integrate(pts, pose, i);
  }
  EXPECT_LT(off.log_odds(before), 0);
  EXPECT_EQ(one.log_odds(before), 0.0);
  EXPECT_EQ(two.log_odds(before), 0.0);
  EXPECT_TRUE(two.last_account().tail);
  EXPECT_TRUE(two.last_account().miss_kept);
  EXPECT_LT(one_strict.log_odds(before), 0);
  EXPECT_EQ(two_strict.log_odds(before), 0.0);
  for (const double y : {-0.45, -0.15, 0.15, 0.45}) {
    EXPECT_TRUE(two.occupied(two.cell_of({2.85, y})));
    EXPECT_TRUE(one.occupied(one.cell_of({2.85, y})));
  }
  GlobalMapParams bad = stereo_params(27);
  bad.tail_holds = 3;
  EXPECT_THROW(GlobalMap{bad}, Error);
}

/// The face at x (face_points) and `columns` more columns of it, 2 cm apart from y = 0.62 m on:
/// into the cell beside the face's last one (y 0.6 .. 0.9), as a face's edge or the matcher's
/// edge fattening puts points there.
std::vector<cv::Vec3f> face_with_edge(double x, int columns) {
  std::vector<cv::Vec3f> out = face_points(x);
  for (int c = 0; c < columns; ++c)
    for (double h = 0.5; h <= 2.0; h += 0.02)
      out.emplace_back(float(-(0.62 + 0.02 * c)), float(1.5 - h), float(x));
  return out;
}

// A cell beside a face gets 1 column of the face's points on four frames (share 1/15 of its
// neighbour's 15: a tail), then 6 (share 0.4). Judged frame by frame, the first strong frame is
// a hit. With tail_memory 0.8 its running share climbs 0.067 -> 0.133 -> 0.187 -> 0.229: tails on
// the first two strong frames, a hit on the third. Then one weak frame after the strong ones:
// a tail frame by frame, not with the memory (0.8 x 0.229 + 0.2 x 0.067 = 0.196 > the half share
// of an occupied cell). The face's own cells are hits either way.
TEST(GlobalMapSensor, TailRuleJudgesARunningShareWithTailMemory) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams mem = stereo_params(27);
  EXPECT_EQ(mem.tail_memory, 0.0);  // off in stereo_map_params
  mem.tail_memory = 0.8;
  GlobalMap plain(stereo_params(27)), memory(mem);
  const cv::Point edge = plain.cell_of({2.85, 0.75});
  plain.watch_cell(edge);
  memory.watch_cell(edge);
  const int columns[] = {1, 1, 1, 1, 6, 6, 6, 1};
  const bool plain_tail[] = {true, true, true, true, false, false, false, true};
  const bool memory_tail[] = {true, true, true, true, true, true, false, false};
  for (int i = 0; i < 8; ++i) {
    const auto pts = face_with_edge(2.85, columns[i]);
    plain.integrate(pts, pose, i);
    memory.integrate(pts, pose, i);
    EXPECT_EQ(plain.last_account().tail, plain_tail[i]) << "frame " << i;
    EXPECT_EQ(memory.last_account().tail, memory_tail[i]) << "frame " << i;
  }
  EXPECT_TRUE(plain.occupied(edge));
  EXPECT_TRUE(memory.occupied(edge));
  for (const double y : {-0.45, -0.15, 0.15, 0.45})
    EXPECT_TRUE(memory.occupied(memory.cell_of({2.85, y})));
  mem.tail_memory = 1;
  EXPECT_THROW(GlobalMap{mem}, Error);
}

// The hysteresis of the tail rule: an occupied cell beside a face stays a hit at 2 of the face's
// 15 columns (share 0.133, above the half share 0.1 of stereo_map_params' tail_hysteresis 0.5),
// and is a tail without hysteresis (tail_hysteresis 1).
TEST(GlobalMapSensor, OccupiedCellKeepsAHitDownToTheTailHysteresis) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams none = stereo_params(27);
  EXPECT_EQ(none.tail_hysteresis, 0.5);
  none.tail_hysteresis = 1;
  GlobalMap half(stereo_params(27)), flat(none);
  const cv::Point edge = half.cell_of({2.85, 0.75});
  half.watch_cell(edge);
  flat.watch_cell(edge);
  for (int i = 0; i < 3; ++i)
    for (GlobalMap* m : {&half, &flat}) m->integrate(face_with_edge(2.85, 6), pose, i);
  EXPECT_TRUE(half.occupied(edge));
  EXPECT_TRUE(flat.occupied(edge));
  for (GlobalMap* m : {&half, &flat}) m->integrate(face_with_edge(2.85, 2), pose, 3);
  EXPECT_FALSE(half.last_account().tail);
  EXPECT_TRUE(flat.last_account().tail);
  none.tail_hysteresis = 0;
  EXPECT_THROW(GlobalMap{none}, Error);
}

// A cluster of mismatches floating 1.2 m before a face: the face's rays pass through it at its
// heights. With the pass rule (at 1, and at stereo_map_params' 6) it is not a hit; the face,
// whose rays all end at it, still is.
TEST(GlobalMapSensor, CellThatRaysPassThroughIsNotAHitWithThePassRule) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  std::vector<cv::Vec3f> pts = face_points(2.85);
  for (int i = 0; i < 12; ++i)  // x 1.65 m, lateral 0.05 .. 0.12 m, heights 1.2 .. 1.3 m
    pts.emplace_back(float(-(0.05 + 0.006 * i)), float(1.5 - (1.2 + 0.008 * i)), 1.65f);
  GlobalMapParams rule = stereo_params(27);
  EXPECT_DOUBLE_EQ(rule.max_pass_ratio, 6.0);  // on in stereo_map_params
  rule.max_pass_ratio = 1.0;
  GlobalMapParams off = stereo_params(27);
  off.max_pass_ratio = 0;
  GlobalMap plain(off), passes(rule), defaults(stereo_params(27));
  plain.integrate(pts, pose, 0);
  passes.integrate(pts, pose, 0);
  defaults.integrate(pts, pose, 0);
  const cv::Point cluster = plain.cell_of({1.65, 0.08});
  EXPECT_TRUE(plain.occupied(cluster));
  EXPECT_FALSE(passes.occupied(cluster));
  EXPECT_FALSE(defaults.occupied(cluster));
  for (const double y : {-0.45, -0.15, 0.15, 0.45}) {
    EXPECT_TRUE(passes.occupied(passes.cell_of({2.85, y})));
    EXPECT_TRUE(defaults.occupied(defaults.cell_of({2.85, y})));
  }
  GlobalMapParams bad = stereo_params(27);
  bad.max_pass_ratio = -1;
  EXPECT_THROW(GlobalMap{bad}, Error);
}

// f B = 27: the map trusts points to 3.18 m (sigma_z = half a cell). A patch of 10 points at 3.10 m
// (sigma_z 0.142 m, 0.95 of the bound) has trust (1 - 0.95) / 0.3 = 0.17 a point with
// stereo_map_params' taper 0.3: 1.7 trusted points, under the 3-point rule, so one frame of it is
// not a hit, while the same patch at 2.0 m (trust 1) and a whole face at 3.10 m (4636 points) are.
// Without the taper the far patch is a hit.
TEST(GlobalMapSensor, FewPointsAtTheEdgeOfTheTrustedDepthAreNotAHit) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMapParams off = stereo_params(27);
  EXPECT_DOUBLE_EQ(off.trust_taper, 0.3);  // on in stereo_map_params
  off.trust_taper = 0;
  GlobalMap far(stereo_params(27)), near(stereo_params(27)), face(stereo_params(27)), plain(off);
  far.integrate(patch_points(3.10, 10), pose, 0);
  plain.integrate(patch_points(3.10, 10), pose, 0);
  near.integrate(patch_points(2.0, 10), pose, 0);
  face.integrate(face_points(3.10), pose, 0);
  const cv::Point at_far = far.cell_of({3.10, 0.14}), at_near = near.cell_of({2.0, 0.14});
  EXPECT_FALSE(far.occupied(at_far));
  EXPECT_TRUE(far.known(at_far));
  EXPECT_TRUE(plain.occupied(at_far));
  EXPECT_TRUE(near.occupied(at_near));
  for (const double y : {-0.45, -0.15, 0.15, 0.45})
    EXPECT_TRUE(face.occupied(face.cell_of({3.10, y})));
  GlobalMapParams bad = stereo_params(27);
  bad.trust_taper = 1.5;
  EXPECT_THROW(GlobalMap{bad}, Error);
}

// The watched cell's account says what a frame did to it: the far patch's 10 points (trust 0.17)
// are refused by the weight rule, the near patch's are a hit (L: 0 -> log_odds_hit), a wall past
// z_max gives points beyond it; watching changes nothing in the map.
TEST(GlobalMapSensor, WatchedCellSaysWhichRuleRefusedItsHit) {
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  GlobalMap far(stereo_params(27)), unwatched(stereo_params(27)), near(stereo_params(27));
  const cv::Point at_far = far.cell_of({3.10, 0.14}), at_near = near.cell_of({2.0, 0.14});
  far.watch_cell(at_far);
  near.watch_cell(at_near);
  far.integrate(patch_points(3.10, 10), pose, 0);
  unwatched.integrate(patch_points(3.10, 10), pose, 0);
  near.integrate(patch_points(2.0, 10), pose, 0);
  const GlobalMap::CellAccount& a = far.last_account();
  EXPECT_EQ(a.cell, at_far);
  ASSERT_EQ(a.points.size(), 10u);
  for (const GlobalMap::WatchedPoint& p : a.points) {
    EXPECT_EQ(p.fate, GlobalMap::PointFate::Band);
    EXPECT_NEAR(p.trust, (1 - 3.10 * 3.10 / (far.max_sigma_depth() * far.max_sigma_depth())) / 0.3,
                1e-6);
    EXPECT_NEAR(p.sigma_z, far.depth_sigma(3.10), 1e-6);
  }
  EXPECT_FALSE(a.hit);
  EXPECT_NE(a.refused.find("weight"), std::string::npos);
  EXPECT_LT(a.trusted_weight, 3.0);
  EXPECT_GT(a.band_weight, 3.0);
  EXPECT_DOUBLE_EQ(a.log_odds_after, far.log_odds(at_far));
  const cv::Mat diff = far.occupancy_grid() != unwatched.occupancy_grid();
  EXPECT_EQ(cv::countNonZero(diff), 0);
  const GlobalMap::CellAccount& b = near.last_account();
  EXPECT_TRUE(b.hit);
  EXPECT_TRUE(b.refused.empty());
  EXPECT_NEAR(b.log_odds_after - b.log_odds_before, near.params().log_odds_hit, 1e-6);
  EXPECT_NE(GlobalMap::describe(b).find("hit"), std::string::npos);
  GlobalMap wall(stereo_params(27));
  wall.watch_cell(wall.cell_of({6.05, 0.0}));
  wall.integrate(face_points(6.0), pose, 0);
  ASSERT_FALSE(wall.last_account().points.empty());
  for (const GlobalMap::WatchedPoint& p : wall.last_account().points)
    EXPECT_EQ(p.fate, GlobalMap::PointFate::BeyondSigma);
}

// f B = 27: sigma_z reaches half a cell (0.15 m) at 3.18 m. A wall at 6 m is not a hit; its
// rays clear up to 3.18 m.
TEST(GlobalMapSensor, PointsPastMaxSigmaOnlyClear) {
  GlobalMap map(stereo_params(27));
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.5}, 0.0);
  for (int i = 0; i < 3; ++i) map.integrate(face_points(6.0), pose, i);
  EXPECT_EQ(map.occupied_cells(), 0);
  EXPECT_FALSE(map.known(map.cell_of({6.05, 0.0})));
  EXPECT_FALSE(map.known(map.cell_of({3.5, 0.0})));
  EXPECT_TRUE(map.known(map.cell_of({2.9, 0.0})));
  EXPECT_LT(map.log_odds(map.cell_of({2.9, 0.0})), 0);
  // A looser bound reaches the wall.
  GlobalMapParams loose = stereo_params(27);
  loose.max_sigma_m = 0.6;
  GlobalMap far(loose);
  for (int i = 0; i < 3; ++i) far.integrate(face_points(6.0), pose, i);
  EXPECT_TRUE(far.occupied(far.cell_of({6.05, 0.0})));
}

// A camera standing still in front of pillars and a wall (640x480 rig: f B = 54, sigma_z half
// a cell at 4.5 m), with Gaussian disparity noise, and with 0.5 % mismatches per frame on top:
// the occupied cells and voxels after 10 and after 30 frames differ by < 5 %. Without the
// mismatches what is occupied lies on the true obstacles; with them, a few cells of the latest
// frames' mismatches (carved by the next frames' rays) come on top: 9 beside 32 near the
// obstacles (the tail rule keeps the row before the wall free, so near counts the obstacles'
// own cells).
TEST(GlobalMapSensor, StandingStillWithStereoNoiseConverges) {
  Course course;
  course.cylinders.push_back({{2.5, 0.8}, 0.35, 2.0});
  course.cylinders.push_back({{3.2, -1.0}, 0.3, 2.5});
  course.boxes.push_back({{4.0, -3}, {4.3, 3}, 0, 2.5});
  const Eigen::Isometry3d pose = look_pose({0, 0, 1.4}, 0.0, 0.15);
  const auto pts = render_points(course, pose);
  for (const double outliers : {0.0, 0.005}) {
    SCOPED_TRACE("mismatches " + std::to_string(outliers));
    GlobalMap map(stereo_params(54, testkit::RenderCamera().step / testkit::RenderCamera().fx));
    cv::RNG rng(11);
    int occ10 = 0;
    std::size_t vox10 = 0;
    for (int i = 0; i < 30; ++i) {
      map.integrate(stereo_noise(pts, 54, rng, outliers), pose, i * 0.05);
      if (i == 9) {
        occ10 = map.occupied_cells();
        vox10 = map.occupied_voxels().size();
      }
    }
    const int occ30 = map.occupied_cells();
    const std::size_t vox30 = map.occupied_voxels().size();
    EXPECT_GT(occ10, 15);
    EXPECT_LE(std::abs(occ30 - occ10), 0.05 * occ10) << occ10 << " -> " << occ30;
    EXPECT_LE(std::abs(double(vox30) - double(vox10)), 0.05 * double(vox10))
        << vox10 << " -> " << vox30;
    const testkit::OccupancyAudit a = testkit::audit(map, course, 0.45);
    EXPECT_LE(a.far, (outliers > 0 ? 0.3 : 0.05) * a.near)
        << a.near << " near, " << a.far << " far";
  }
}

TEST(GroundHeightFilter, MedianOfTheRecentFramesIgnoresAnOutlier) {
  GroundHeightFilter f(5);
  EXPECT_FALSE(f.value().has_value());
  f.add(-1.20);
  EXPECT_DOUBLE_EQ(*f.value(), -1.20);
  f.add(-1.24);
  EXPECT_DOUBLE_EQ(*f.value(), -1.22);
  for (double h : {-1.21, -0.30, -1.22}) f.add(h);  // one frame saw a box's top as ground
  EXPECT_DOUBLE_EQ(*f.value(), -1.21);
  // A real change is followed once it holds for most of the window.
  for (int i = 0; i < 3; ++i) f.add(-0.9);
  EXPECT_DOUBLE_EQ(*f.value(), -0.9);
  EXPECT_EQ(f.count(), 8u);
  EXPECT_THROW(f.add(NAN), Error);
  EXPECT_THROW(GroundHeightFilter(0), Error);
}

TEST(GlobalMapSensor, GroundHeightMovesWithTheFilter) {
  GlobalMap map;
  map.set_ground_height(0.4);
  EXPECT_DOUBLE_EQ(map.height_above_ground({0, 0, 1.5}), 1.1);
  EXPECT_THROW(map.set_ground_height(INFINITY), Error);
}

}  // namespace
}  // namespace uav
