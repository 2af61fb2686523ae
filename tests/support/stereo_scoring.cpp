// Stereo scoring against synthetic ground truth.
#include "support/stereo_scoring.hpp"
#include <cmath>

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace uav::testkit {

std::vector<BandTruth> band_truth(const synth::SynthView& left, double band_m, double min_area_px) {
  std::map<int, std::vector<cv::Point>> pixels;
  std::map<int, std::vector<float>> depths;
  for (int y = 0; y < left.labels.rows; ++y) {
    const int* l = left.labels.ptr<int>(y);
    const float* z = left.depth.ptr<float>(y);
    for (int x = 0; x < left.labels.cols; ++x)
      if (l[x] >= 0 && z[x] > 0 && z[x] < band_m) {
        pixels[l[x]].push_back({x, y});
        depths[l[x]].push_back(z[x]);
      }
  }
  std::vector<BandTruth> out;
  for (auto& [id, px] : pixels) {
    if (px.size() < min_area_px) continue;
    BandTruth t;
    t.id = id;
    t.bbox = cv::boundingRect(px);
    t.area_px = int(px.size());
    auto& z = depths[id];
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    t.median_depth = z[z.size() / 2];
    out.push_back(t);
  }
  return out;
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = double(a.area()) + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<int> match_band(const BandResult& band, const std::vector<BandTruth>& truth,
                            double min_iou) {
  const int detections = int(band.obstacles.size()), truths = int(truth.size());
  struct Pair {
    double iou;
    int d, t;
  };
  std::vector<Pair> pairs;
  for (int d = 0; d < detections; ++d)
    for (int t = 0; t < truths; ++t) {
      const double v = iou(band.obstacles[d].bbox_px, truth[t].bbox);
      if (v >= min_iou) pairs.push_back({v, d, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::vector<bool> dused(detections, false);
  std::vector<int> match(truths, -1);
  for (const auto& p : pairs) {
    if (dused[p.d] || match[p.t] >= 0) continue;
    dused[p.d] = true;
    match[p.t] = p.d;
  }
  return match;
}

BandScore score_band(const BandResult& band, const std::vector<BandTruth>& truth, double min_iou) {
  BandScore s;
  s.truths = int(truth.size());
  s.detections = int(band.obstacles.size());
  const std::vector<int> match = match_band(band, truth, min_iou);
  for (int t = 0; t < s.truths; ++t) {
    if (match[t] < 0) continue;
    ++s.found;
    ++s.correct;
    const double zt = truth[t].median_depth;
    s.depth_errors.push_back(std::abs(band.obstacles[match[t]].median_distance_m - zt) / zt);
  }
  return s;
}

double BandScore::median_depth_error() const {
  if (depth_errors.empty()) return 0;
  std::vector<double> v = depth_errors;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void BandScore::add(const BandScore& o) {
  truths += o.truths;
  found += o.found;
  detections += o.detections;
  correct += o.correct;
  depth_errors.insert(depth_errors.end(), o.depth_errors.begin(), o.depth_errors.end());
}

std::string BandScore::describe() const {
  std::ostringstream s;
  s << "recall " << found << "/" << truths << " = " << recall() << ", precision " << correct << "/"
    << detections << " = " << precision() << ", median depth error " << median_depth_error();
  return s.str();
}

synth::SynthCamera scene_camera() {
  return synth::SynthCamera::make({640, 480}, 450, 0.12);
}

void for_each_scene(int scenes, bool low_texture, unsigned seed0,
                    const std::function<void(unsigned, const synth::SynthStereo&)>& visit) {
  const synth::SynthCamera cam = scene_camera();
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  for (int i = 0; i < scenes; ++i) {
    synth::SceneOptions so;
    so.low_texture_fraction = low_texture ? 1.0 : 0.0;
    const unsigned seed = seed0 + unsigned(i);
    visit(seed, synth::render_stereo(synth::random_scene(seed, so), cam, ro));
  }
}

cv::Mat truth_disparity16(const cv::Mat& disparity_px) {
  cv::Mat d16(disparity_px.size(), CV_16SC1);
  for (int y = 0; y < disparity_px.rows; ++y) {
    const float* d = disparity_px.ptr<float>(y);
    short* o = d16.ptr<short>(y);
    for (int x = 0; x < disparity_px.cols; ++x)
      o[x] = d[x] > 0 ? cv::saturate_cast<short>(std::lround(16.0 * d[x])) : short(-16);
  }
  return d16;
}

}  // namespace uav::testkit
