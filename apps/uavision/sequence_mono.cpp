// The monocular pipeline of `uavision sequence`: MonoObstacleDetector on each new frame and the
// last key frame once the camera moved far enough, its triangulated points for the map.
#include <algorithm>
#include <nlohmann/json.hpp>

#include "sequence_pipeline.hpp"
#include "uav/calibration.hpp"
#include "uav/error.hpp"
#include "uav/mono_detector.hpp"
#include "uav/mono_output.hpp"

namespace uav::cli {

namespace {

using nlohmann::json;

constexpr double kGroundGapM = 0.3;   // ground candidates lie this far below the camera ...
constexpr int kGroundMinPoints = 20;  // ... and need this many points
constexpr double kGroundQuantile = 0.1;

/// Camera-to-ground distance from the points' heights below the camera (see the header).
std::optional<double> ground_below(const std::vector<cv::Vec3f>& pts, const cv::Vec3d& up_cam) {
  std::vector<double> below;
  for (const cv::Vec3f& p : pts) {
    const double h = up_cam.dot(cv::Vec3d(p));
    if (h < -kGroundGapM) below.push_back(-h);
  }
  if (int(below.size()) < kGroundMinPoints) return std::nullopt;
  // The 10th percentile of heights (lowest first) is the 90th of the distances below.
  const std::size_t k = std::size_t((1.0 - kGroundQuantile) * double(below.size() - 1));
  std::nth_element(below.begin(), below.begin() + std::ptrdiff_t(k), below.end());
  return below[k];
}

class MonoPipeline : public SequencePipeline {
 public:
  MonoPipeline(Runtime& rt, const CameraIntrinsics& intr, const MonoSequenceParams& p)
      : rt_(rt), camera_{intr.K, intr.D}, params_(p) {
    if (!(p.min_baseline_m > 0))
      throw Error(ErrorCode::InvalidArgument, "--min-baseline must be > 0");
  }

  FrameResult process(const SourceFrame& f, const Eigen::Isometry3d& sensor_to_world,
                      FrameStats& stats) override {
    FrameResult out;
    out.camera_to_world = sensor_to_world;
    if (key_.empty()) {
      keep(f, sensor_to_world);
      out.record = {{"note", "first key frame"}};
      return out;
    }
    const double baseline = (sensor_to_world.translation() - key_pose_.translation()).norm();
    if (baseline < params_.min_baseline_m) {
      out.record = {{"note", "baseline to the key frame below --min-baseline"},
                    {"baseline_m", baseline}};
      return out;
    }
    const Eigen::Vector3d up =
        sensor_to_world.linear().transpose() *
        Eigen::Vector3d(params_.up_world[0], params_.up_world[1], params_.up_world[2]);
    MonoParams mp;
    mp.up_camera = cv::Vec3d(up.x(), up.y(), up.z());
    MonoObstacleDetector det(rt_, camera_, mp);
    const MonoResult r = det.detect(key_, f.left, key_pose_, sensor_to_world);
    stats.add("mops", r.mops.ms);
    stats.add("sift", r.sift.ms);
    stats.add("merge", r.merge_ms);
    stats.add("total", r.total_ms);
    out.points.reserve(r.points.size());
    for (const MonoPoint& p : r.points)
      out.points.emplace_back(float(p.point.x), float(p.point.y), float(p.point.z));
    out.ground_below_m = ground_below(out.points, mp.up_camera);
    out.record = json::parse(mono_result_json(r, -1));
    out.record["key_frame"] = key_index_;
    out.record["baseline_m"] = baseline;
    keep(f, sensor_to_world);
    return out;
  }

  cv::Matx33d camera_matrix() const override { return camera_.K; }

 private:
  void keep(const SourceFrame& f, const Eigen::Isometry3d& pose) {
    key_ = f.left;
    key_pose_ = pose;
    key_index_ = f.index;
  }

  Runtime& rt_;
  PinholeCamera camera_;
  MonoSequenceParams params_;
  cv::Mat key_;
  Eigen::Isometry3d key_pose_ = Eigen::Isometry3d::Identity();
  std::size_t key_index_ = 0;
};

}  // namespace

CameraIntrinsics read_mono_intrinsics(const std::string& path) {
  CameraIntrinsics c = read_camera_intrinsics(path);
  if (c.model == LensModel::Equidistant)
    throw Error(ErrorCode::InvalidArgument,
                path +
                    ": an equidistant (fisheye) camera: the monocular pipeline supports "
                    "radial-tangential distortion only (undistort the frames first)");
  return c;
}

std::unique_ptr<SequencePipeline> make_mono_pipeline(Runtime& rt, const std::string& calib,
                                                     const MonoSequenceParams& params) {
  return std::make_unique<MonoPipeline>(rt, read_mono_intrinsics(calib), params);
}

}  // namespace uav::cli
