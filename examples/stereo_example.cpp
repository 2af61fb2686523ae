// A stereo obstacle detector on one pair, through the installed package. With three arguments
// it reads the pair and its calibration (stereo_example LEFT RIGHT CALIB, any calibration kind
// `uavision stereo --calib` reads); without arguments it renders a pair itself: a 1 m wide box
// whose front is 2.8 m ahead of a level 640x480 rig (fx 450 px, baseline 12 cm).
#include <iostream>
#include <uav/calibration.hpp>
#include <uav/error.hpp>
#include <uav/image_io.hpp>
#include <uav/runtime.hpp>
#include <uav/stereo_detector.hpp>
#include <uav/synth.hpp>

namespace {

// The box scene of the usage note, rendered into a rectified pair.
void render_pair(cv::Mat& left, cv::Mat& right, uav::StereoCalibration& calib) {
  uav::synth::SynthScene scene;  // textured ground 1.2 m below the camera, wall at 15 m
  uav::synth::Obstacle box;
  box.base = Eigen::Vector3d(0.0, scene.ground_y, 3.0);  // bottom centre, on the ground
  box.width = 1.0;
  box.height = 1.6;
  box.depth = 0.4;
  scene.obstacles.push_back(box);
  const uav::synth::SynthCamera camera = uav::synth::SynthCamera::make({640, 480}, 450, 0.12);
  const uav::synth::SynthStereo pair = uav::synth::render_stereo(scene, camera);
  left = pair.left.image;
  right = pair.right.image;
  calib = uav::synth::rectified_calibration(camera);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 1 && argc != 4) {
    std::cerr << "usage: " << argv[0] << " [LEFT RIGHT CALIB]\n";
    return 2;
  }
  try {
    cv::Mat left, right;
    uav::StereoCalibration calib;
    if (argc == 4) {
      uav::read_pair_gray(argv[1], argv[2], 0, left, right);
      calib = uav::with_image_size(uav::read_stereo_calibration(argv[3]), left.size(), argv[1]);
    } else {
      render_pair(left, right, calib);
    }
    uav::Runtime rt;           // Auto: a GPU if there is one, else the CPU fallback
    uav::StereoParams params;  // grouped by stage: matcher, bands, vehicle, ground, grid
    params.matcher.kind = uav::StereoMatcher::Sgm;
    params.bands.distances_m = {2.0, 4.5};
    params.vehicle.diameter_m = 0.6;
    uav::StereoObstacleDetector detector(rt, calib, params);
    const uav::StereoResult r = detector.detect(left, right);
    std::cout << "matcher " << r.matcher << " on " << r.backend << ", " << r.image_size.width << "x"
              << r.image_size.height << ", " << r.timing.total << " ms\n";
    double nearest = 0;
    for (const uav::BandResult& band : r.bands) {
      std::cout << "band up to " << band.max_distance_m << " m: " << band.obstacles.size()
                << " obstacle(s)" << (band.blocked ? ", blocked" : "") << "\n";
      for (const uav::StereoObstacle& o : band.obstacles) {
        std::cout << "  obstacle " << o.id << ": " << o.min_distance_m << " m, " << o.size_m[0]
                  << " x " << o.size_m[1] << " m\n";
        if (nearest == 0 || o.min_distance_m < nearest) nearest = o.min_distance_m;
      }
    }
    if (nearest > 0)
      std::cout << "nearest obstacle: " << nearest << " m\n";
    else
      std::cout << "no obstacle\n";
    return 0;
  } catch (const uav::Error& e) {
    std::cerr << "stereo_example: " << e.what() << "\n";
    return 1;
  }
}
