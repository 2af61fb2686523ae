// Scoring a stereo obstacle result against a rendered scene's ground truth, per band:
// recall and precision of one box per obstacle (IoU >= 0.3), median-distance error.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav::testkit {

/// The true obstacle of one band: its pixels nearer than the band (from the rendered labels
/// and depth), kept when their area reaches the band's minimum area.
struct BandTruth {
  int id = 0;
  cv::Rect bbox;
  int area_px = 0;
  double median_depth = 0;
};

/// Ground truth per band of a rendered left view (labels and depth of synth::SynthView).
std::vector<BandTruth> band_truth(const synth::SynthView& left, double band_m, double min_area_px);

/// Counts for recall / precision over many scenes.
struct BandScore {
  int truths = 0, found = 0;         ///< recall = found / truths
  int detections = 0, correct = 0;   ///< precision = correct / detections
  std::vector<double> depth_errors;  ///< |median - true median| / true median, matched pairs
  double recall() const { return truths ? double(found) / truths : 1.0; }
  double precision() const { return detections ? double(correct) / detections : 1.0; }
  double median_depth_error() const;
  void add(const BandScore& o);
  std::string describe() const;
};

/// Greedy one-to-one matching by IoU (>= min_iou, highest first) between the detections of
/// `band` and the truths: for each truth, the index of its detection, or -1.
std::vector<int> match_band(const BandResult& band, const std::vector<BandTruth>& truth,
                            double min_iou = 0.3);

/// Greedy one-to-one matching by IoU (>= min_iou) between the detections of `band` and the
/// truths. A detection is correct only when matched: a second box on one obstacle (a
/// fragment), the ground or a phantom lowers precision, as it should.
BandScore score_band(const BandResult& band, const std::vector<BandTruth>& truth,
                     double min_iou = 0.3);

/// A rendered disparity (CV_32FC1 px, 0 = none) as the detector's input: CV_16SC1 x16,
/// invalid -16 (StereoObstacleDetector::detect_from_disparity).
cv::Mat truth_disparity16(const cv::Mat& disparity_px);

/// IoU of two boxes.
double iou(const cv::Rect& a, const cv::Rect& b);

/// The camera of the scene evaluations: 640x480, focal 450 px, baseline 0.12 m.
synth::SynthCamera scene_camera();

/// Renders `scenes` random scenes (seeds seed0, seed0 + 1, ...; every obstacle textured, or
/// every obstacle low-texture) with scene_camera() and image noise sigma 1.5, and calls
/// `visit(seed, pair)` for each.
void for_each_scene(int scenes, bool low_texture, unsigned seed0,
                    const std::function<void(unsigned, const synth::SynthStereo&)>& visit);

}  // namespace uav::testkit
