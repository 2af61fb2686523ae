// The monocular pipeline on obstacles the sparse features miss: a near face smooth at pixel
// scale (no points inside, an outline from its silhouette), open frames of three shapes
// (square, tall, wide; weak and strong texture), and outlines that stay off the ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "mono/silhouettes.hpp"
#include "support/test_support.hpp"
#include "uav/image_io.hpp"
#include "uav/mono_detector.hpp"
#include "uav/poses.hpp"
#include "uav/synth.hpp"

namespace uav {
namespace {

struct Seen {
  MonoResult result;
  synth::ObstacleTruth truth;          ///< obstacle 0 in CUR
  const MonoObstacle* best = nullptr;  ///< the result obstacle of largest IoU with it
  double iou = 0;
};

// The obstacle of `r` of largest IoU with `t` (nullptr where none overlaps it), and that IoU.
const MonoObstacle* best_by_iou(const MonoResult& r, const cv::Rect2d& t, double& iou) {
  const MonoObstacle* best = nullptr;
  iou = 0;
  for (const auto& ob : r.obstacles) {
    const double inter = (ob.bbox_px & t).area(), uni = ob.bbox_px.area() + t.area() - inter;
    if (uni > 0 && inter / uni > iou) {
      iou = inter / uni;
      best = &ob;
    }
  }
  return best;
}

// Obstacle `o` alone before a textured wall 15 m away, on a textured ground, seen from `prev`
// and from `cur`, 0.3 m right and 0.2 m forward of it.
struct Views {
  synth::SynthView a, b;  ///< PREV, CUR
  Eigen::Isometry3d prev = Eigen::Isometry3d::Identity(), cur = prev;
  PinholeCamera camera;
  synth::ObstacleTruth truth;  ///< `o` in CUR
};

Views render(const synth::Obstacle& o) {
  synth::SynthScene scene;
  scene.seed = 21;
  scene.obstacles.push_back(o);
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 448, 0.12);
  Views v;
  v.cur.translation() = Eigen::Vector3d(0.3, 0, 0.2);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  v.a = synth::render_view(scene, cam, v.prev, ro);
  ro.noise_seed = 2;
  v.b = synth::render_view(scene, cam, v.cur, ro);
  v.camera = {cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  v.truth = synth::obstacle_truth(scene, v.b)[0];
  return v;
}

Seen run(const synth::Obstacle& o, const MonoParams& p = {}) {
  const Views v = render(o);
  MonoObstacleDetector det(testkit::fallback_runtime(), v.camera, p);
  Seen s;
  s.result = det.detect(v.a.image, v.b.image, v.prev, v.cur);
  s.truth = v.truth;
  s.best = best_by_iou(s.result, cv::Rect2d(s.truth.bbox), s.iou);
  for (const auto& ob : s.result.obstacles)
    std::cout << "obstacle " << ob.id << " " << to_string(ob.kind) << " DM "
              << ob.outline_distance_m << " DS " << ob.interior_distance_m.value_or(-1)
              << (ob.silhouette ? " silhouette" : " mops") << " interior " << ob.interior_points
              << " beside " << ob.beside_points << " box " << ob.bbox_px << "\n";
  return s;
}

synth::Obstacle weak_box() {
  synth::Obstacle b;
  b.kind = synth::ObstacleKind::Box;
  b.base = Eigen::Vector3d(-0.9, 1.2, 2.8);
  b.width = 1.0;
  b.height = 1.6;
  b.depth = 0.6;
  b.textured = false;
  b.albedo = 0.55;
  return b;
}

// Without silhouettes this box is not found at all (no corner on its face, and the corners of
// its silhouette straddle a background that moves between the views).
TEST(MonoSilhouettes, NearWeakBoxIsReportedFromItsSilhouette) {
  const Seen s = run(weak_box());
  ASSERT_NE(s.best, nullptr);
  EXPECT_GE(s.iou, 0.5);
  EXPECT_TRUE(s.best->silhouette);
  EXPECT_EQ(s.best->interior_points, 0);
  EXPECT_TRUE(s.best->kind == ObstacleKind::Closed || s.best->kind == ObstacleKind::Convex)
      << to_string(s.best->kind);
  // DM lies on the box: between its nearest visible point and its far side (the front and the
  // side face it shows may form one flat part, whose best depth lies between them).
  EXPECT_GE(s.best->outline_distance_m, 0.9 * s.truth.min_depth);
  EXPECT_LE(s.best->outline_distance_m, 1.1 * s.truth.aabb_max.z());
  MonoParams off;
  off.silhouettes = false;
  const Seen without = run(weak_box(), off);
  EXPECT_LT(without.iou, 0.3) << "the sparse features alone found the weak box";
}

// A near weak box cut by the image's left and bottom borders and turned to show its side face
// (the near box of the evaluation's pair 7517, alone before the wall): the edges of its front
// and side faces lie at different depths, so the sweep of the whole band peaks twice, both
// times below the score needed. The tiles of the band with a distinct depth of their own,
// most of them at one depth, give the face its depth.
TEST(MonoSilhouettes, BoxCutByTheBorderIsFoundFromThePartOfItsEdgeThatMoves) {
  synth::SynthScene scene;
  scene.seed = 7517;
  scene.background_texture_scale = 1.28;
  synth::Obstacle b = weak_box();
  b.width = 1.07;
  b.height = 1.82;
  b.depth = 0.97;
  b.yaw = 0.086;
  b.base = Eigen::Vector3d(-1.27, 1.2, 2.51);
  b.albedo = 0.52;
  scene.obstacles.push_back(b);
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 448, 0.12);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  ro.noise_seed = 7517u * 2654435761u + 1u;
  const synth::SynthMonoPair pair = synth::render_mono_pair(scene, cam, 7517, {}, ro);
  const synth::ObstacleTruth truth = pair.cur_obstacles[0];
  ASSERT_LE(truth.bbox.x, 0) << "the box is not cut by the border: " << truth.bbox;
  const PinholeCamera pc{cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  const MonoParams p;
  const std::vector<SilhouetteFace> faces = mono::flat_faces_of_radius(
      to_gray8(pair.prev.image, 8, "PREV"), to_gray8(pair.cur.image, 8, "CUR"), pc,
      to_isometry(pair.prev_pose), to_isometry(pair.cur_pose), p.flat_radius, p);
  const SilhouetteFace* hit = nullptr;
  for (const auto& f : faces) {
    const cv::Rect box = cv::boundingRect(f.outline) & truth.bbox;
    if (box.area() >= 0.5 * truth.bbox.area()) hit = &f;
  }
  ASSERT_NE(hit, nullptr) << faces.size() << " faces, none over the box";
  EXPECT_GE(hit->depth_m, 0.9 * truth.min_depth);
  EXPECT_LE(hit->depth_m, 1.1 * truth.aabb_max.z());
}

synth::Obstacle frame(double width, double height, double z, bool textured) {
  synth::Obstacle f;
  f.kind = synth::ObstacleKind::Frame;
  f.base = Eigen::Vector3d(0.2, 1.2, z);
  f.width = width;
  f.height = height;
  f.depth = 0.18;
  f.bar = 0.16;
  f.sill = 0.3;
  f.textured = textured;
  f.texture_seed = 7;
  return f;
}

TEST(MonoSilhouettes, OpenFramesOfEveryShapeAreOpen) {
  struct Case {
    const char* name;
    synth::Obstacle f;
  };
  const Case cases[] = {{"square, textured, 4 m", frame(1.8, 1.8, 4.0, true)},
                        {"tall, weak, 4 m", frame(1.3, 2.4, 4.0, false)},
                        {"wide, textured, 4 m", frame(2.6, 1.5, 4.0, true)},
                        {"wide, weak, 6 m", frame(2.6, 1.5, 6.0, false)},
                        {"square, weak, 6 m", frame(1.8, 1.8, 6.0, false)},
                        // posts about 11 px wide: only a 5 x 5 flatness window leaves them a core
                        {"tall, weak, 6.5 m", frame(1.3, 2.4, 6.5, false)}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Seen s = run(c.f);
    ASSERT_NE(s.best, nullptr);
    EXPECT_GE(s.iou, 0.3);
    EXPECT_EQ(s.best->kind, ObstacleKind::Open) << to_string(s.best->kind);
  }
}

// The evaluation's pair 7908: a weak square frame 4.4 m ahead near the epipole of a nearly
// forward step (0.33 degrees of parallax at its centre), beside a weak near box and before a far
// pole. Its outline is its silhouette, and its bars, seen at an angle inside the shrunk hull,
// give 10-19 points at its own depth; the wall behind its hole is too near the epipole to be
// ranged. The sweep of the hole finds the wall: `open`. Without the sweep for few interior
// points the frame is `closed`.
TEST(MonoSilhouettes, WeakFrameNearTheEpipoleIsOpenFromItsSweep) {
  synth::SynthScene scene;
  scene.seed = 7908;
  scene.background_texture_scale = 1.5190002269421523;
  synth::Obstacle box = weak_box();
  box.width = 0.72538250785962355;
  box.height = 1.996342958834469;
  box.depth = 0.9680842775120827;
  box.yaw = 0.17582408961745893;
  box.base = Eigen::Vector3d(1.0542239147388006, 1.2, 3.10154055914722);
  box.albedo = 0.58531041274091755;
  box.texture_scale = 17.871840691806856;
  box.texture_seed = 245149;
  synth::Obstacle f = frame(1.6806529093504428, 1.8167373437881789, 4.4078010068935782, false);
  f.id = 1;
  f.base.x() = -1.4239083557300365;
  f.bar = 0.19150297341883571;
  f.sill = 0.24142565019068124;
  f.depth = 0.22835097220611228;
  f.yaw = 0.050759136343192346;
  f.albedo = 0.74007729964267677;
  f.texture_seed = 245150;
  synth::Obstacle pole;
  pole.id = 2;
  pole.kind = synth::ObstacleKind::Pole;
  pole.width = pole.depth = 0.25;
  pole.height = 1.7461552648008141;
  pole.base = Eigen::Vector3d(-0.073165080940699123, 1.2, 9.1972545089016222);
  pole.texture_scale = 1.9148332617776518;
  pole.albedo = 0.58884476687672505;
  pole.texture_seed = 245151;
  scene.obstacles = {box, f, pole};
  const synth::SynthCamera cam = synth::SynthCamera::make({640, 480}, 448, 0.12);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  ro.noise_seed = 7908u * 2654435761u + 1u;
  const synth::SynthMonoPair pair = synth::render_mono_pair(scene, cam, 7908, {}, ro);
  const cv::Rect2d truth(pair.cur_obstacles[1].bbox);
  const PinholeCamera pc{cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  auto frame_kind = [&](const MonoParams& p, int* interior) {
    MonoObstacleDetector det(testkit::fallback_runtime(), pc, p);
    const MonoResult r = det.detect(pair.prev.image, pair.cur.image, to_isometry(pair.prev_pose),
                                    to_isometry(pair.cur_pose));
    double iou = 0;
    const MonoObstacle* best = best_by_iou(r, truth, iou);
    if (iou < 0.3) best = nullptr;
    if (!best) return std::string("missed");
    *interior = best->interior_points;
    return std::string(to_string(best->kind));
  };
  int interior = 0;
  EXPECT_EQ(frame_kind(MonoParams{}, &interior), "open");
  MonoParams off;
  off.interior_few_points = 0;
  int without = 0;
  EXPECT_EQ(frame_kind(off, &without), "closed") << "the test does not need the few points' sweep";
  EXPECT_GE(without, MonoParams{}.interior_min_points);
}

// A weak square frame 6.5 m ahead whose bars are 0.12 m wide (8 px): the flat cores its bars keep
// make one part of the flat mask around the hole, of fewer pixels than flat_min_area_px. That part
// encloses the wall seen through the hole, so it is a face all the same: its hull is the frame's,
// at the frame's depth.
TEST(MonoSilhouettes, ThinFlatBarsAroundAHoleAreAFace) {
  synth::Obstacle f = frame(1.8, 1.8, 6.5, false);
  f.bar = 0.12;
  const Views v = render(f);
  const synth::ObstacleTruth& truth = v.truth;
  const MonoParams p;
  const SilhouetteFace* ring = nullptr;
  std::vector<SilhouetteFace> faces;
  for (int radius : {p.flat_radius, p.thin_flat_radius}) {
    const auto some =
        mono::flat_faces_of_radius(to_gray8(v.a.image, 8, "PREV"), to_gray8(v.b.image, 8, "CUR"),
                                   v.camera, v.prev, v.cur, radius, p);
    faces.insert(faces.end(), some.begin(), some.end());
  }
  for (const auto& face : faces) {
    const cv::Rect box = cv::boundingRect(face.outline);
    std::cout << "face " << box << " area " << face.area_px << " depth " << face.depth_m << "\n";
    const double inter = (box & truth.bbox).area(), uni = box.area() + truth.bbox.area() - inter;
    if (face.area_px < p.flat_min_area_px && inter >= 0.8 * uni) ring = &face;
  }
  ASSERT_NE(ring, nullptr) << "no face of the frame's thin bars over " << truth.bbox;
  EXPECT_GE(ring->depth_m, 0.9 * truth.min_depth);
  EXPECT_LE(ring->depth_m, 1.1 * truth.aabb_max.z());
}

// A textured box on a textured ground: its outline ends where the box meets the ground (the
// ground points in front of it are on the fitted plane and join no outline), and no outline
// over it is called open.
TEST(MonoSilhouettes, OutlineStaysOffTheGround) {
  synth::Obstacle b = weak_box();
  b.textured = true;
  b.texture_seed = 3;
  b.base = Eigen::Vector3d(0.3, 1.2, 3.5);
  const Seen s = run(b);
  ASSERT_NE(s.best, nullptr);
  EXPECT_GE(s.iou, 0.5);
  const double bottom = s.best->bbox_px.br().y, truth_bottom = s.truth.bbox.br().y;
  EXPECT_LE(bottom, truth_bottom + 8)
      << "the outline reaches " << bottom - truth_bottom << " px below the box onto the ground";
  for (const auto& ob : s.result.obstacles) {
    const double inter = (ob.bbox_px & cv::Rect2d(s.truth.bbox)).area();
    if (inter > 0.5 * ob.bbox_px.area()) {
      EXPECT_NE(ob.kind, ObstacleKind::Open);
    }
  }
}

}  // namespace
}  // namespace uav
