// Synthetic scenes with exact ground truth: a textured ground plane, a back wall and
// obstacles (boxes, poles, open frames) ray-cast into stereo pairs, moving-camera pairs and
// lazily rendered flight sequences, with true depth, disparity and obstacle lists.
//
// World frame: the level camera frame at the start, x right, y DOWN, z forward, metres. The
// ground is the plane y = ground_y (> 0: the camera height above it), the back wall the plane
// z = wall_z. Camera poses are camera-to-world; camera frames are x right, y down, z forward.
// Pixel centres are at integer coordinates (OpenCV). Depth is the camera-frame z of the
// surface seen through the pixel centre; disparity d = fx * baseline / depth.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "uav/calibration.hpp"
#include "uav/poses.hpp"

namespace uav::synth {

enum class ObstacleKind { Box, Pole, Frame };
/// "box", "pole", "frame".
const char* to_string(ObstacleKind kind);

/// An obstacle standing on the ground or hanging above it. Its own frame: origin `base` (the
/// centre of its underside: on the ground, y = ground_y, or above it for a hanging obstacle,
/// y < ground_y), y down like the world, x and z turned by `yaw` about the vertical
/// (positive yaw turns +z towards +x).
///  * Box: width (x) x height x depth (z).
///  * Pole: vertical cylinder of diameter `width` (= depth) and `height`.
///  * Frame: an open rectangular frame, outer width x height, `depth` thick (z): two posts
///    and a top beam `bar` wide, a bottom beam `bar` high whose underside is `sill` above the
///    ground. The hole is |x| < width/2 - bar, sill + bar < height above ground < height - bar.
struct Obstacle {
  int id = 0;
  ObstacleKind kind = ObstacleKind::Box;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< world, metres
  double yaw = 0;                                  ///< radians
  double width = 1, height = 1, depth = 1;         ///< metres
  double bar = 0.15;                               ///< frame bar thickness, metres
  double sill = 0.4;                               ///< frame bottom beam height, metres
  bool textured = true;  ///< false: nearly uniform surface with faint noise
  double albedo = 0.5;   ///< mean reflectance 0..1
  unsigned texture_seed = 0;
  /// Stretches the texture's features (1: wavelengths 0.9 m .. 3.5 mm; 16: 14 m .. 5.6 cm,
  /// smooth at pixel scale over a 9x7 window from 1-2 m).
  double texture_scale = 1;
};

/// The obstacle's frame to the world (rotation by yaw about y, translation to base).
Eigen::Isometry3d obstacle_to_world(const Obstacle& o);

struct SynthScene {
  double ground_y = 1.2;  ///< ground plane y (the start camera's height above it), metres
  double wall_z = 15;     ///< back wall plane z, metres
  bool textured_ground = true, textured_wall = true;
  double ground_albedo = 0.45, wall_albedo = 0.6;
  double background_texture_scale = 1;  ///< Obstacle::texture_scale of the ground and the wall
  unsigned seed = 0;                    ///< seeds the ground and wall textures
  std::vector<Obstacle> obstacles;      ///< ids are their indices
};

/// Parameters of random_scene.
struct SceneOptions {
  int min_obstacles = 3, max_obstacles = 6;
  double min_distance = 1.0, max_distance = 8.0;  ///< z of an obstacle's front, metres
  double camera_height = 1.2;                     ///< = ground_y
  double wall_distance = 15;                      ///< = wall_z
  double half_fov_x = 0.6;             ///< obstacles are placed inside this half-angle, radians
  double low_texture_fraction = 0.25;  ///< probability that an obstacle is low-texture
  double side_by_side_fraction = 0.4;  ///< probability of standing beside the previous one
  bool textured_background = true;     ///< ground and wall textured (else low-texture)
  // Variations of unseen scenes. Their random draws come from a second generator, so the
  // defaults (all off, scale 1) give the scenes of earlier releases for every seed.
  /// Each obstacle's texture_scale, log-uniform in [min, max].
  double texture_scale_min = 1, texture_scale_max = 1;
  double background_texture_scale = 1;  ///< = SynthScene::background_texture_scale
  /// Probability that a box hangs: its underside hanging_min_m..hanging_max_m above the
  /// ground (a sign, a beam), its height at most hanging_max_height_m.
  double hanging_fraction = 0;
  double hanging_min_m = 0.4, hanging_max_m = 1.6, hanging_max_height_m = 1.0;
  /// Probability that a box gets a second box touching its side (same yaw, the side faces in
  /// contact) whose front face is within +-touching_depth_ratio of the first one's depth.
  /// The neighbour comes on top of max_obstacles.
  double touching_fraction = 0;
  double touching_depth_ratio = 0.04;
  /// Probability that an obstacle not placed beside another has its front
  /// near_min_distance..near_max_distance ahead (may be nearer than min_distance).
  double near_fraction = 0;
  double near_min_distance = 0.6, near_max_distance = 1.3;
};

/// A random scene (deterministic for a seed): obstacles min..max_distance ahead inside the
/// field of view, not intersecting, some side by side at different depths, with the
/// variations of SceneOptions. Throws Error{InvalidArgument} for inconsistent options.
SynthScene random_scene(unsigned seed, const SceneOptions& options = {});

/// A pinhole stereo camera; `pose` is the left camera's camera-to-world. The right camera is
/// at (+baseline, 0, 0) in the left camera frame with the same orientation (a rectified rig).
struct SynthCamera {
  cv::Size size{640, 480};
  double fx = 450, fy = 450, cx = 319.5, cy = 239.5;  ///< pixels
  double baseline = 0.12;                             ///< metres
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// fx = fy = focal, principal point at the image centre ((w - 1) / 2, (h - 1) / 2).
  static SynthCamera make(cv::Size size, double focal, double baseline);
  Eigen::Isometry3d right_pose() const;
};

/// The rig as a pre-rectified calibration (fx cx cy baseline form, image size set).
StereoCalibration rectified_calibration(const SynthCamera& camera);
/// The left camera's intrinsics (no distortion).
CameraIntrinsics camera_intrinsics(const SynthCamera& camera);

struct RenderOptions {
  int supersample = 2;      ///< n x n rays per pixel for the image (antialiasing), 1..4
  double ambient = 0.55;    ///< shading: albedo * (ambient + (1 - ambient) * max(0, n.L))
  double noise_sigma = 0;   ///< Gaussian image noise, grey levels (0 = none)
  unsigned noise_seed = 1;  ///< seeds the image noise
  int threads = 0;          ///< render threads (0 = hardware concurrency, at most 8)
};

/// Labels in SynthView::labels besides obstacle ids (>= 0).
constexpr int kLabelSky = -1, kLabelGround = -2, kLabelWall = -3;

/// One rendered camera view (all maps at pixel centres, the image antialiased).
struct SynthView {
  cv::Mat image;       ///< CV_8UC1 grey
  cv::Mat depth;       ///< CV_32FC1 camera-frame z, metres; 0 = nothing hit (sky)
  cv::Mat labels;      ///< CV_32SC1: obstacle id, kLabelGround, kLabelWall or kLabelSky
  SynthCamera camera;  ///< the intrinsics, with pose = this view's camera-to-world
};

/// Renders the view of a camera with intrinsics of `camera` at camera-to-world `pose`.
SynthView render_view(const SynthScene& scene, const SynthCamera& camera,
                      const Eigen::Isometry3d& pose, const RenderOptions& options = {});

/// The true obstacle in one view.
struct ObstacleTruth {
  int id = 0;
  ObstacleKind kind = ObstacleKind::Box;
  bool textured = true;
  int area_px = 0;                         ///< pixels whose centre sees the obstacle
  cv::Rect bbox;                           ///< their bounding box (empty when not visible)
  double min_depth = 0, median_depth = 0;  ///< z of those pixels, metres (0 when not visible)
  Eigen::Vector3d visible_centroid = Eigen::Vector3d::Zero();  ///< mean point, camera frame
  /// Axis-aligned bounds of the whole obstacle (visible or not) in the camera frame, metres.
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero(), aabb_max = Eigen::Vector3d::Zero();
  bool visible() const { return area_px > 0; }
  /// True when some visible part is nearer than max_distance_m (a depth band [0, max)).
  bool within(double max_distance_m) const { return visible() && min_depth < max_distance_m; }
};

/// The true obstacle list of a view: one entry per scene obstacle, in id order.
std::vector<ObstacleTruth> obstacle_truth(const SynthScene& scene, const SynthView& view);

struct SynthStereo {
  SynthView left, right;
  /// Left ground truth: CV_32FC1 pixels, fx * baseline / depth; 0 where depth is 0. The left
  /// pixel (x, y) shows the point the right image shows at (x - d, y) unless it is occluded
  /// there (compare with disparity_right).
  cv::Mat disparity;
  cv::Mat disparity_right;               ///< right view: its pixel (x, y) matches left (x + d, y)
  std::vector<ObstacleTruth> obstacles;  ///< in the left view
};

/// Renders the stereo pair of `camera` (left at camera.pose) with ground truth.
SynthStereo render_stereo(const SynthScene& scene, const SynthCamera& camera,
                          const RenderOptions& options = {});

/// Parameters of render_mono_pair.
struct MonoOptions {
  double min_step = 0.2, max_step = 0.5;  ///< camera displacement, metres
  double max_angle = 1.2;     ///< step direction within +-max_angle of forward (x-z plane), rad
  double t0 = 1.0, dt = 0.5;  ///< timestamps of the two frames, seconds
};

/// Two views of one moving camera: PREV at camera.pose, CUR moved by a random step (seeded)
/// without rotation. Poses are camera-to-world, TUM-ready.
struct SynthMonoPair {
  SynthView prev, cur;
  Pose prev_pose, cur_pose;
  std::vector<ObstacleTruth> prev_obstacles, cur_obstacles;
};
SynthMonoPair render_mono_pair(const SynthScene& scene, const SynthCamera& camera, unsigned seed,
                               const MonoOptions& mono = {}, const RenderOptions& options = {});

/// Which obstacle course a flight goes through.
///  * Weave: a weaving path through rows of boxes and poles beside it and open frames over it.
///  * GapRow: a straight flight (x = 0) towards a row of boxes across the path (x in
///    [-4.5, 4.5], fronts 2 m ahead of the last frame's camera, each box 0.6-1.5 m wide, 0.3-0.6
///    m deep, 1.6-2.6 m high) with one gap 1.5-1.95 m wide centred within 0.8 m of the path,
///    and a post (0.2-0.3 m thick) 1.0-1.6 m behind the row, 0.3-0.7 m beside the gap's
///    centre. The goal lies 1.5 m past the post, behind the gap's centre.
enum class CourseLayout { Weave, GapRow };

/// Parameters of a flight through an obstacle course.
struct CourseOptions {
  CourseLayout layout = CourseLayout::Weave;
  int frames = 100;
  double fps = 20;
  double speed = 1.5;             ///< metres per second along z
  double camera_height = 1.2;     ///< above the ground, metres
  double weave_amplitude = 0.6;   ///< the path is x = A (1 - cos(2 pi z / period)), metres
  double weave_period = 12;       ///< metres
  double obstacle_spacing = 2.5;  ///< one row of obstacles per spacing metres along z
  double clearance = 0.8;         ///< free lateral distance from the path, metres
  double frame_fraction = 0.25;   ///< rows that are an open frame over the path
  double low_texture_fraction = 0.2;
  std::int64_t start_ns = 1600000000000000000;  ///< timestamp of frame 0, nanoseconds
};

/// One rendered frame of a flight.
struct SynthFrame {
  int index = 0;
  std::int64_t timestamp_ns = 0;
  Pose pose;  ///< left camera-to-world (t in seconds)
  SynthStereo stereo;
};

/// A flight along a weaving path (starting at the world origin, looking along +z, turning
/// with the path) through an obstacle course: boxes and poles beside the path, open frames
/// across it whose holes it passes through. Frames are rendered on demand, one at a time.
class FlightSequence {
 public:
  FlightSequence(unsigned seed, const SynthCamera& camera, const CourseOptions& course = {},
                 const RenderOptions& options = {});
  int size() const { return course_.frames; }
  const SynthScene& scene() const { return scene_; }
  const SynthCamera& camera() const { return camera_; }
  std::int64_t timestamp_ns(int index) const;
  /// Left camera-to-world at frame `index` (0 <= index < size()).
  Pose pose(int index) const;
  std::vector<Pose> poses() const;
  /// Renders frame `index`. Throws Error{InvalidArgument} outside 0..size()-1.
  SynthFrame frame(int index) const;
  /// Where the flight is meant to end (world, at the camera's height): the path's point at the
  /// last frame (Weave), the point 1.5 m past the post behind the gap (GapRow).
  Eigen::Vector3d goal() const { return goal_; }
  /// Renders only the left view of frame `index` (the same image as frame(index).stereo.left,
  /// for monocular flights). Throws Error{InvalidArgument} outside 0..size()-1.
  SynthView view(int index) const;

 private:
  SynthScene scene_;
  SynthCamera camera_;
  CourseOptions course_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  RenderOptions options_;
};

/// The lateral offset of the course path at forward distance z (x = A (1 - cos(2 pi z / P))).
double course_path_x(const CourseOptions& course, double z);

}  // namespace uav::synth
