// The stereo pipeline of `uavision sequence`: StereoObstacleDetector per pair, its points in the
// rectified left camera, the nearest band's feasible regions as the free image regions.
#include <nlohmann/json.hpp>
#include <optional>

#include "fan_orientation.hpp"
#include "sequence_pipeline.hpp"
#include "stereo_shared.hpp"
#include "uav/calibration.hpp"
#include "uav/error.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_output.hpp"

namespace uav::cli {

namespace {

/// The nearest band's feasible regions, free up to the band's distance.
std::vector<FreeImageRegion> free_regions(const StereoResult& r) {
  std::vector<FreeImageRegion> out;
  if (r.bands.empty()) return out;
  const BandResult& b = r.bands.front();
  for (const FeasibleRegion& f : b.feasible)
    out.push_back({cv::Rect2d(f.bbox_px), f.center_px, b.max_distance_m});
  return out;
}

class StereoPipeline : public SequencePipeline {
 public:
  StereoPipeline(Runtime& rt, const StereoCalibration& calib, const StereoParams& params,
                 const MavlinkOptions* fan, const cv::Vec3d& up_world)
      : rt_(rt),
        calib_(calib),
        params_(params),
        fan_(fan ? std::optional<MavlinkOptions>(*fan) : std::nullopt),
        down_(-up_world[0], -up_world[1], -up_world[2]) {
    // A calibration without an image size takes the first frame's (with_image_size); one with
    // a size builds the detector now, so that its errors come before any frame.
    if (!calib_.left.image_size.empty()) build(calib_);
  }

  FrameResult process(const SourceFrame& f, const Eigen::Isometry3d& sensor_to_world,
                      FrameStats& stats) override {
    if (f.right.empty())
      throw Error(ErrorCode::InvalidArgument,
                  "sequence: stereo frame " + f.name + " has no right image");
    if (!det_) build(with_image_size(calib_, f.left.size(), f.name));
    StereoObstacleDetector& det = *det_;
    FrameResult out;
    out.camera_to_world = sensor_to_world * rect_to_cam_;
    det.set_expected_up(up_in_camera(out.camera_to_world.linear(), down_));
    const StereoResult r = det.detect(f.left, f.right);
    out.points.assign(r.points.begin(), r.points.end());
    if (r.ground) out.ground_below_m = r.ground->d;  // never assumed: unset without a plane
    out.depth_noise = DepthNoise{det.disparity_sigma_px(), det.rig().fx * det.rig().baseline,
                                 det.point_spacing_rad()};
    out.free = free_regions(r);
    out.record = nlohmann::json::parse(stereo_result_json(r, params_, -1));
    if (fan_) out.fan = stereo_fan(*fan_, det, r, out.camera_to_world.linear(), down_);
    add_stereo_timing(stats, r.timing);
    return out;
  }

  cv::Matx33d camera_matrix() const override { return K_; }

 private:
  void build(const StereoCalibration& calib) {
    det_.emplace(rt_, calib, params_);
    const RectifiedStereo& rig = det_->rig();
    Eigen::Matrix3d R1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R1(i, j) = rig.R1(i, j);
    rect_to_cam_.linear() = R1.transpose();
    K_ = cv::Matx33d(rig.fx, 0, rig.cx, 0, rig.fy, rig.cy, 0, 0, 1);
  }

  Runtime& rt_;
  const StereoCalibration calib_;
  const StereoParams params_;
  std::optional<StereoObstacleDetector> det_;  // built at the first frame without a size
  std::optional<MavlinkOptions> fan_;
  Eigen::Vector3d down_;  // the world's down
  Eigen::Isometry3d rect_to_cam_ = Eigen::Isometry3d::Identity();
  cv::Matx33d K_;
};

}  // namespace

std::unique_ptr<SequencePipeline> make_stereo_pipeline(Runtime& rt, const std::string& calib,
                                                       const std::string& calib_right,
                                                       const StereoParams& params,
                                                       const MavlinkOptions* fan,
                                                       const cv::Vec3d& up_world) {
  return std::make_unique<StereoPipeline>(rt, read_stereo_calibration(calib, calib_right), params,
                                          fan, up_world);
}

}  // namespace uav::cli
