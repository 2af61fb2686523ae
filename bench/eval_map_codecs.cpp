// uav_eval_map_codecs: the same rendered flight (synth --sequence, the weave course) mapped from
// lossless frames and from JPEG frames of several qualities: occupied cells at the end, and each
// cell classified by its horizontal distance to the nearest true obstacle footprint or the back
// wall (inside, < 0.3 m, 0.3-0.6 m, >= 0.6 m: phantoms). The pipeline is `uavision sequence`'s:
// SGM detector, GlobalMap with stereo_map_params, ground from GroundHeightFilter, footprint
// clearing.
// Usage: uav_eval_map_codecs FIRST_SEED COUNT WxH FRAMES [Q ...] (Q: JPEG qualities, default 90
// 70; -1: the pairs side by side through an MJPG AVI written and read by OpenCV videoio, as
// `uavision sequence --video` reads one; -2: the rendered true depth through detect_from_depth,
// the map perfect disparity would give; the focal length is 450 px per 640 columns, baseline
// 0.12 m, as synth's defaults).
// The ceiling: the cells (inside the flight band) that true obstacle pixels fell in, at depths the
// map trusts (within max_sigma_depth at the matcher's sigma_d), along the flown track: what a
// perfect matcher could make occupied. Each map is scored against it: how many of its cells are
// ceiling cells ("true"), and the share of its cells 0.6 m or more from any true surface.
// UAV_EVAL_MAP_VERBOSE=1 lists every cell that a codec adds to or drops from the lossless map;
// UAV_EVAL_MAP_EXPLAIN=X,Y says, frame by frame, what each map did to global cell (X, Y): its
// points (depth, sigma, trust, fate), the nodes of cell means that fell in it, the rules that
// refused its hit, the rays that crossed it, and its log-odds before and after.
// UAV_EVAL_MAP_CACHE=DIR keeps each codec-flight's detections (and each flight's ceiling) in DIR:
// a flight whose codecs are all there is neither rendered nor matched again, so that map rules
// (UAV_EVAL_MAP_VARIANTS) can be compared on many flights in seconds (the phantoms' point sources
// are then not told).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "map_variant.hpp"
#include "uav/global_map.hpp"
#include "uav/ground_height.hpp"
#include "uav/runtime.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace {

using namespace uav;

struct Frame {
  cv::Mat left, right, depth, labels;
  Eigen::Isometry3d pose;
};

cv::Mat jpeg(const cv::Mat& img, int quality) {
  if (quality <= 0) return img;
  std::vector<uchar> bytes;
  cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
}

/// Horizontal (x, z) distance from a point to an obstacle's footprint (frames: their whole
/// outer footprint), synth world.
double footprint_distance(const synth::Obstacle& o, double x, double z) {
  const double dx = x - o.base.x(), dz = z - o.base.z();
  if (o.kind == synth::ObstacleKind::Pole) return std::max(0.0, std::hypot(dx, dz) - 0.5 * o.width);
  const double lx = std::cos(o.yaw) * dx - std::sin(o.yaw) * dz;
  const double lz = std::sin(o.yaw) * dx + std::cos(o.yaw) * dz;
  return std::hypot(std::max(0.0, std::fabs(lx) - 0.5 * o.width),
                    std::max(0.0, std::fabs(lz) - 0.5 * o.depth));
}

double truth_distance(const synth::SynthScene& s, double x, double z) {
  double d = std::max(0.0, s.wall_z - z);
  for (const synth::Obstacle& o : s.obstacles) d = std::min(d, footprint_distance(o, x, z));
  return d;
}

/// Per band point: how many of its point-grid neighbours at Chebyshev distance R (1, 2) ended
/// 0.6 m or more deeper, in tenths of the ring (0..10), summed per global cell.
using RingTally = std::map<std::pair<int, int>, std::array<std::array<int, 11>, 2>>;

struct MapRun {
  std::vector<cv::Point> occupied;
  std::array<std::array<int, 11>, 2> ring_phantom{}, ring_true{};  // UAV_EVAL_MAP_RINGS
  int classes[4] = {0, 0, 0, 0};  // inside, < 0.3, 0.3-0.6, >= 0.6 m
  std::vector<double> distance;
  int phantom_sources[4] = {0, 0, 0, 0};  // band points in the phantom cells, by Source
};

/// What the rendered truth says a band point is: the pixel it was measured at shows an obstacle
/// and its depth is within 10 % of the true one, shows an obstacle at another depth, shows the
/// ground, or shows the back wall or the sky.
enum Source { kObstacle, kMisplaced, kGround, kFar };

/// Band points (within the map's trusted depth) of every frame, per global cell and Source.
using SourceTally = std::map<std::pair<int, int>, std::array<int, 4>>;

/// A point of frame `f` in the world (`w`) when it lies inside the flight band within the map's
/// trusted depth.
bool band_point(const GlobalMap& map, const Frame& f, const cv::Vec3f& p, cv::Vec3d& w) {
  if (!(p[2] > 0) || p[2] > map.max_sigma_depth()) return false;
  const Eigen::Vector3d q = f.pose * Eigen::Vector3d(p[0], p[1], p[2]);
  w = cv::Vec3d(q.x(), q.y(), q.z());
  const double h = map.height_above_ground(w);
  return h >= map.params().flight_band_min_m && h <= map.params().flight_band_max_m;
}

void tally_sources(const GlobalMap& map, const RectifiedStereo& rig, const Frame& f,
                   const std::vector<cv::Vec3f>& pts, SourceTally& tally) {
  if (f.labels.empty()) return;  // replayed from the cache: not rendered
  for (const cv::Vec3f& p : pts) {
    cv::Vec3d w;
    if (!band_point(map, f, p, w)) continue;
    const int u = int(std::lround(rig.fx * p[0] / p[2] + rig.cx));
    const int v = int(std::lround(rig.fy * p[1] / p[2] + rig.cy));
    if (u < 0 || v < 0 || u >= f.labels.cols || v >= f.labels.rows) continue;
    const int label = f.labels.at<int>(v, u);
    const double zt = f.depth.at<float>(v, u);
    const Source src = label >= 0 ? (std::fabs(p[2] - zt) <= 0.1 * zt ? kObstacle : kMisplaced)
                       : label == synth::kLabelGround ? kGround
                                                      : kFar;
    const cv::Point c = map.cell_of_world(w);
    ++tally[{c.x, c.y}][src];
  }
}

void tally_rings(const GlobalMap& map, const RectifiedStereo& rig, const Frame& f,
                 const std::vector<cv::Vec3f>& pts, RingTally& tally) {
  constexpr int step = StereoObstacleDetector::kPointStepPx;
  const int gw = f.left.cols / step + 1, gh = f.left.rows / step + 1;
  cv::Mat grid(gh, gw, CV_32F, cv::Scalar(0));
  auto at = [&](const cv::Vec3f& p) {
    return cv::Point(int(std::lround((rig.fx * p[0] / p[2] + rig.cx) / step)),
                     int(std::lround((rig.fy * p[1] / p[2] + rig.cy) / step)));
  };
  for (const cv::Vec3f& p : pts) {
    if (!(p[2] > 0)) continue;
    const cv::Point g = at(p);
    if (g.x >= 0 && g.y >= 0 && g.x < gw && g.y < gh) grid.at<float>(g) = p[2];
  }
  for (const cv::Vec3f& p : pts) {
    cv::Vec3d w;
    if (!band_point(map, f, p, w)) continue;
    const cv::Point g = at(p);
    const cv::Point c = map.cell_of_world(w);
    for (int R = 1; R <= 2; ++R) {
      int deeper = 0, ring = 0;
      for (int dy = -R; dy <= R; ++dy)
        for (int dx = -R; dx <= R; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != R) continue;
          ++ring;
          const int x = g.x + dx, y = g.y + dy;
          if (x < 0 || y < 0 || x >= gw || y >= gh) continue;
          const float zn = grid.at<float>(y, x);
          deeper += zn > p[2] + 0.6f;
        }
      ++tally[{c.x, c.y}][R - 1][10 * deeper / ring];
    }
  }
}

constexpr int kTruth = -2;  // the codec "rendered true depth"
constexpr int kMjpeg = -1;  // the codec "side by side through an MJPG AVI"
const cv::Vec3d kUp(0, -1, 0);

bool has(const std::vector<cv::Point>& v, cv::Point p) {
  return std::find(v.begin(), v.end(), p) != v.end();
}

/// The ceiling (see the file comment): the global cells of a map made as map_flight makes it,
/// with the scene's true ground, that true obstacle pixels (every kPointStepPx-th) fell in,
/// inside the flight band and within the map's trusted depth at the matcher's sigma_d.
std::vector<cv::Point> ceiling_cells(const synth::SynthScene& scene,
                                     const std::vector<Frame>& frames,
                                     const StereoObstacleDetector& det) {
  const RectifiedStereo& rig = det.rig();
  GlobalMapParams gp =
      stereo_map_params(det.disparity_sigma_px(), rig.fx * rig.baseline, det.point_spacing_rad());
  gp.up = kUp;
  gp.ground_height_m = -scene.ground_y;
  const GlobalMap map(gp);
  const double z_max = map.max_sigma_depth();
  std::vector<cv::Point> out;
  constexpr int step = StereoObstacleDetector::kPointStepPx;
  for (const Frame& f : frames)
    for (int v = 0; v < f.depth.rows; v += step)
      for (int u = 0; u < f.depth.cols; u += step) {
        const double z = f.depth.at<float>(v, u);
        if (f.labels.at<int>(v, u) < 0 || !(z > 0) || z > z_max) continue;
        const Eigen::Vector3d q =
            f.pose * Eigen::Vector3d((u - rig.cx) * z / rig.fx, (v - rig.cy) * z / rig.fy, z);
        const cv::Vec3d w(q.x(), q.y(), q.z());
        const double h = map.height_above_ground(w);
        if (h < gp.flight_band_min_m || h > gp.flight_band_max_m) continue;
        const cv::Point c = map.cell_of_world(w);
        if (!has(out, c)) out.push_back(c);
      }
  return out;
}

/// The frames' pairs side by side through an MJPG AVI (FFmpeg's MJPEG encoder and decoder).
std::vector<Frame> through_mjpeg(const std::vector<Frame>& frames) {
  // One file per process, so that runs side by side do not read each other's video.
  const std::string path = "/tmp/uav_eval_map_codecs." + std::to_string(getpid()) + ".avi";
  const cv::Size size(2 * frames.front().left.cols, frames.front().left.rows);
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, size, false);
    if (!w.isOpened()) throw std::runtime_error("cannot write MJPG to " + path);
    for (const Frame& f : frames) {
      cv::Mat both;
      cv::hconcat(f.left, f.right, both);
      w.write(both);
    }
  }
  cv::VideoCapture cap(path);
  std::vector<Frame> out = frames;
  for (Frame& f : out) {
    cv::Mat img, grey;
    if (!cap.read(img)) throw std::runtime_error("short read of " + path);
    if (img.channels() == 3)
      cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    else
      grey = img;
    f.left = grey(cv::Rect(0, 0, size.width / 2, size.height)).clone();
    f.right = grey(cv::Rect(size.width / 2, 0, size.width / 2, size.height)).clone();
  }
  std::remove(path.c_str());
  return out;
}

/// The matcher's sigma_d (what `sequence` gives its map); with UAV_EVAL_MAP_NOISE_SCALE=K the
/// frame's measured sigma (frame_disparity_sigma_px's rule with the scale K; "default": the
/// detector's own).
double frame_sigma(const StereoObstacleDetector& det, const StereoResult& r) {
  const char* k = std::getenv("UAV_EVAL_MAP_NOISE_SCALE");
  if (!k || !std::isfinite(r.disparity_noise_px)) return det.disparity_sigma_px();
  if (std::string(k) == "default") return det.frame_disparity_sigma_px(r);
  const double m = r.disparity_noise_px, ref = StereoObstacleDetector::kReferenceNoisePx;
  const double scale = std::atof(k), s = det.disparity_sigma_px();
  return std::sqrt(s * s + scale * scale * std::max(0.0, m * m - ref * ref));
}

/// The map variants (UAV_EVAL_MAP_VARIANTS="spec;spec", each spec as bench::apply_map_variant
/// takes it), fed the same detections as the default map ("", first).
std::vector<std::string> variants() {
  std::vector<std::string> out{""};
  if (const char* v = std::getenv("UAV_EVAL_MAP_VARIANTS")) {
    std::stringstream list(v);
    for (std::string one; std::getline(list, one, ';');) out.push_back(one);
  }
  return out;
}

/// Integrates one frame; with UAV_EVAL_MAP_EXPLAIN=X,Y (a global cell) the map watches that cell
/// and prints its account (GlobalMap::describe) for every frame that touched it.
void explain_frame(GlobalMap& map, const std::vector<cv::Vec3f>& pts, const Eigen::Isometry3d& pose,
                   double stamp, std::size_t frame, const std::string& variant) {
  const char* cell = std::getenv("UAV_EVAL_MAP_EXPLAIN");
  int x = 0, y = 0;
  if (cell && !map.watching() && std::sscanf(cell, "%d,%d", &x, &y) == 2)
    map.watch_cell(cv::Point(x, y));
  map.integrate(pts, pose, stamp);
  if (!map.watching()) return;
  const GlobalMap::CellAccount& a = map.last_account();
  if (a.points.empty() && a.nodes.empty() && a.crossed_bins == 0 &&
      a.log_odds_before == a.log_odds_after)
    return;
  std::printf("   frame %zu%s%s: %s", frame, variant.empty() ? "" : " variant ", variant.c_str(),
              GlobalMap::describe(a).c_str());
}

/// What the map takes from one frame's detection (the cache's record).
struct Detection {
  bool has_ground = false;
  double ground_d = 0;                                         // the ground plane's offset, metres
  double noise_px = std::numeric_limits<double>::quiet_NaN();  // StereoResult::disparity_noise_px
  double sigma_px = 0;                                         // frame_sigma()
  std::vector<cv::Vec3f> points;
};

/// Reads a cache file written by save_detections; false when absent or of another length.
bool load_detections(const std::string& path, std::size_t frames, std::vector<Detection>& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::uint32_t n = 0;
  bool ok = std::fread(&n, sizeof n, 1, f) == 1 && n == frames;
  out.assign(ok ? n : 0, Detection{});
  for (Detection& d : out) {
    std::uint8_t g = 0;
    std::uint32_t np = 0;
    ok = ok && std::fread(&g, 1, 1, f) == 1 && std::fread(&d.ground_d, 8, 1, f) == 1 &&
         std::fread(&d.noise_px, 8, 1, f) == 1 && std::fread(&d.sigma_px, 8, 1, f) == 1 &&
         std::fread(&np, 4, 1, f) == 1;
    if (!ok) break;
    d.has_ground = g != 0;
    d.points.resize(np);
    ok = np == 0 || std::fread(d.points.data(), sizeof(cv::Vec3f), np, f) == np;
  }
  std::fclose(f);
  return ok;
}

void save_detections(const std::string& path, const std::vector<Detection>& ds) {
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp);
  const auto n = static_cast<std::uint32_t>(ds.size());
  std::fwrite(&n, sizeof n, 1, f);
  for (const Detection& d : ds) {
    const std::uint8_t g = d.has_ground;
    const auto np = static_cast<std::uint32_t>(d.points.size());
    std::fwrite(&g, 1, 1, f);
    std::fwrite(&d.ground_d, 8, 1, f);
    std::fwrite(&d.noise_px, 8, 1, f);
    std::fwrite(&d.sigma_px, 8, 1, f);
    std::fwrite(&np, 4, 1, f);
    std::fwrite(d.points.data(), sizeof(cv::Vec3f), np, f);
  }
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write " + path);
}

/// The flight's detections, frame by frame. With UAV_EVAL_MAP_CACHE=DIR they are read from
/// DIR/`key`.det when there (written there otherwise), so that map rules can be compared on many
/// flights without matching them again (not with UAV_EVAL_MAP_NOISE or _NOISE_SCALE, which need
/// the matcher's own output).
template <class Observe>
std::vector<Detection> detections(StereoObstacleDetector& det, const std::vector<Frame>& frames,
                                  int quality, const std::string& key, Observe observe) {
  const char* dir = std::getenv("UAV_EVAL_MAP_CACHE");
  const bool cached =
      dir && !std::getenv("UAV_EVAL_MAP_NOISE") && !std::getenv("UAV_EVAL_MAP_NOISE_SCALE");
  const std::string path = cached ? std::string(dir) + "/" + key + ".det" : "";
  std::vector<Detection> out;
  if (cached && load_detections(path, frames.size(), out)) return out;
  out.clear();
  const std::vector<Frame> mjpeg = quality == kMjpeg ? through_mjpeg(frames) : std::vector<Frame>{};
  const std::vector<Frame>& in = quality == kMjpeg ? mjpeg : frames;
  for (const Frame& f : in) {
    const StereoResult r = quality == kTruth
                               ? det.detect_from_depth(f.depth, f.left)
                               : det.detect(jpeg(f.left, quality), jpeg(f.right, quality));
    observe(r, f);
    Detection d;
    d.has_ground = r.ground.has_value();
    d.ground_d = r.ground ? r.ground->d : 0.0;
    d.noise_px = r.disparity_noise_px;
    d.sigma_px = frame_sigma(det, r);
    d.points.assign(r.points.begin(), r.points.end());
    out.push_back(std::move(d));
  }
  if (cached) save_detections(path, out);
  return out;
}

std::vector<MapRun> map_flight(Runtime& rt, const synth::FlightSequence& seq,
                               const std::vector<Frame>& frames, int quality,
                               const std::string& key) {
  StereoObstacleDetector det(rt, synth::rectified_calibration(seq.camera()), StereoParams{});
  const cv::Vec3d up = kUp;
  GroundHeightFilter ground;
  std::unique_ptr<GlobalMap> map;
  std::vector<std::unique_ptr<GlobalMap>> others;  // the variants after the first
  const std::vector<std::string> specs = variants();
  std::vector<double> noise;         // robust disparity sigma on obstacles per frame, px
  std::vector<double> outlier_rate;  // share of obstacle pixels off by > 1 px
  std::vector<double> measured;      // StereoResult::disparity_noise_px
  SourceTally sources;
  RingTally rings;
  const bool want_rings = std::getenv("UAV_EVAL_MAP_RINGS") != nullptr;
  const double radius = 0.5 * StereoParams{}.vehicle.diameter_m;
  // UAV_EVAL_MAP_NOISE: the disparity's error on obstacle pixels against the rendered truth.
  auto observe = [&](const StereoResult& r, const Frame& f) {
    if (!std::getenv("UAV_EVAL_MAP_NOISE")) return;
    const double fb = det.rig().fx * det.rig().baseline;
    std::vector<float> e;
    int valid = 0, outliers = 0;
    for (int y = 0; y < r.depth.rows; ++y)
      for (int x = 0; x < r.depth.cols; ++x) {
        const float ze = r.depth.at<float>(y, x), zt = f.depth.at<float>(y, x);
        if (!(ze > 0) || !(zt > 0) || f.labels.at<int>(y, x) < 0) continue;
        const float d = float(fb / ze - fb / zt);
        ++valid;
        outliers += std::fabs(d) > 1;
        if (std::fabs(d) < 3) e.push_back(d);
      }
    if (!e.empty()) {
      std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
      const float med = e[e.size() / 2];
      for (float& v : e) v = std::fabs(v - med);
      std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
      noise.push_back(1.4826 * e[e.size() / 2]);
      outlier_rate.push_back(double(outliers) / valid);
    }
  };
  const std::vector<Detection> ds = detections(det, frames, quality, key, observe);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    const Detection& r = ds[k];
    if (std::isfinite(r.noise_px)) measured.push_back(r.noise_px);
    const Eigen::Vector3d c = f.pose.translation();
    const cv::Vec3d cam(c.x(), c.y(), c.z());
    if (r.has_ground) {
      ground.add(cam.dot(up) - r.ground_d);
      if (map) map->set_ground_height(*ground.value());
      for (auto& m : others) m->set_ground_height(*ground.value());
    }
    if (map) map->set_disparity_sigma(r.sigma_px);
    for (auto& m : others) m->set_disparity_sigma(r.sigma_px);
    if (!map && ground.value()) {
      GlobalMapParams gp =
          stereo_map_params(r.sigma_px, det.rig().fx * det.rig().baseline, det.point_spacing_rad());
      gp.up = up;
      if (const char* a = std::getenv("UAV_EVAL_MAP_AREA")) gp.min_hit_area_m2 = std::atof(a);
      if (const char* a = std::getenv("UAV_EVAL_MAP_POINTS")) gp.min_hit_points = std::atoi(a);
      if (const char* a = std::getenv("UAV_EVAL_MAP_PASS")) gp.max_pass_ratio = std::atof(a);
      if (const char* a = std::getenv("UAV_EVAL_MAP_THRESHOLD"))
        gp.occupied_threshold = std::atof(a);
      gp.ground_height_m = *ground.value();
      for (std::size_t v = 1; v < specs.size(); ++v) {
        GlobalMapParams g = gp;
        bench::apply_map_variant(specs[v], g);
        others.push_back(std::make_unique<GlobalMap>(g));
      }
      map = std::make_unique<GlobalMap>(gp);
    }
    if (!map) continue;
    const std::vector<cv::Vec3f>& pts = r.points;
    tally_sources(*map, det.rig(), f, pts, sources);
    if (want_rings) tally_rings(*map, det.rig(), f, pts, rings);
    const double stamp = 0.05 * double(k);
    explain_frame(*map, pts, f.pose, stamp, k, "");
    map->clear_footprint(cam, radius, stamp);
    for (std::size_t v = 0; v < others.size(); ++v) {
      explain_frame(*others[v], pts, f.pose, stamp, k, specs[v + 1]);
      others[v]->clear_footprint(cam, radius, stamp);
    }
  }
  std::vector<MapRun> runs(specs.size());
  if (!measured.empty()) {
    std::sort(measured.begin(), measured.end());
    std::printf("   measured disparity noise: median %.3f px, range %.3f .. %.3f\n",
                measured[measured.size() / 2], measured.front(), measured.back());
  }
  if (!noise.empty()) {
    std::sort(noise.begin(), noise.end());
    std::printf("   disparity sigma on obstacles (MAD): median %.3f px, quartiles %.3f %.3f\n",
                noise[noise.size() / 2], noise[noise.size() / 4], noise[noise.size() * 3 / 4]);
    std::sort(outlier_rate.begin(), outlier_rate.end());
    std::printf("   off by > 1 px: median %.4f\n", outlier_rate[outlier_rate.size() / 2]);
  }
  if (!map) return runs;
  for (std::size_t v = 0; v < specs.size(); ++v) {
    const GlobalMap& mv = v == 0 ? *map : *others[v - 1];
    MapRun& out = runs[v];
    const cv::Point o = mv.window_origin();
    const int n = mv.window_cells();
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const cv::Point cell(o.x + c, o.y + r);
        if (!mv.occupied(cell)) continue;
        const cv::Vec3d w = mv.to_world(mv.cell_center(cell), 1.0);
        const double d = truth_distance(seq.scene(), w[0], w[2]);
        out.occupied.push_back(cell);
        out.distance.push_back(d);
        ++out.classes[d <= 0 ? 0 : d < 0.3 ? 1 : d < 0.6 ? 2 : 3];
        const auto rt = rings.find({cell.x, cell.y});
        if (rt != rings.end())
          for (int R = 0; R < 2; ++R)
            for (int k = 0; k <= 10; ++k)
              (d < 0.6 ? out.ring_true : out.ring_phantom)[R][k] += rt->second[R][k];
        if (d < 0.6) continue;
        const auto it = sources.find({cell.x, cell.y});
        if (it != sources.end())
          for (int k = 0; k < 4; ++k) out.phantom_sources[k] += it->second[k];
      }
  }
  return runs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: uav_eval_map_codecs FIRST_SEED COUNT WxH FRAMES [Q ...]\n");
    return 2;
  }
  const unsigned first = unsigned(std::atoi(argv[1]));
  const int count = std::atoi(argv[2]);
  int w = 0, h = 0, frames_n = std::atoi(argv[4]);
  if (std::sscanf(argv[3], "%dx%d", &w, &h) != 2 || w < 16 || h < 16 || count < 1 || frames_n < 2) {
    std::fprintf(stderr, "uav_eval_map_codecs: bad COUNT, WxH or FRAMES\n");
    return 2;
  }
  std::vector<int> qualities;
  for (int i = 5; i < argc; ++i) qualities.push_back(std::atoi(argv[i]));
  if (qualities.empty()) qualities = {90, 70};
  const char* verbose_env = std::getenv("UAV_EVAL_MAP_VERBOSE");
  const bool verbose = verbose_env && std::string(verbose_env) == "1";

  RuntimeOptions ro;
  ro.backend = Backend::Fallback;
  Runtime rt(ro);
  std::printf("%5s %8s %6s %9s %7s %7s %8s %-16s %8s %5s\n", "seed", "size", "codec", "occupied",
              "change", "inside", "<0.3m", "0.3-0.6m+phantom", "phantom%", "true");
  for (int s = 0; s < count; ++s) {
    const unsigned seed = first + unsigned(s);
    synth::CourseOptions co;
    co.frames = frames_n;
    synth::RenderOptions render;
    render.noise_sigma = 1.0;
    render.noise_seed = seed;
    const synth::SynthCamera cam = synth::SynthCamera::make({w, h}, 450.0 * w / 640, 0.12);
    const synth::FlightSequence seq(seed, cam, co, render);
    std::vector<int> codecs = {0};  // PNG first, once (a 0 among the Q: nothing else)
    for (const int q : qualities)
      if (q != 0) codecs.push_back(q);
    const std::string flight = std::to_string(seed) + "_" + std::to_string(w) + "x" +
                               std::to_string(h) + "_" + std::to_string(frames_n);
    // Every codec's detections and the ceiling cached: the frames are not rendered (their poses
    // suffice; the phantoms' point sources are then not told).
    const char* cache = std::getenv("UAV_EVAL_MAP_CACHE");
    const std::string ceiling_path =
        cache ? std::string(cache) + "/" + flight + "_ceiling.txt" : std::string();
    bool replay = cache && !std::getenv("UAV_EVAL_MAP_NOISE") &&
                  !std::getenv("UAV_EVAL_MAP_NOISE_SCALE") && !std::getenv("UAV_EVAL_MAP_RINGS");
    for (const int q : codecs)
      replay =
          replay &&
          access((std::string(cache) + "/" + flight + "_q" + std::to_string(q) + ".det").c_str(),
                 R_OK) == 0;
    std::vector<cv::Point> ceiling;
    if (replay) {
      std::FILE* f = std::fopen(ceiling_path.c_str(), "r");
      replay = f != nullptr;
      for (int x = 0, y = 0; f && std::fscanf(f, "%d %d", &x, &y) == 2;) ceiling.push_back({x, y});
      if (f) std::fclose(f);
    }
    std::vector<Frame> frames;
    for (int i = 0; i < seq.size(); ++i) {
      const Pose p = replay ? seq.pose(i) : Pose{};
      const synth::SynthFrame f = replay ? synth::SynthFrame{} : seq.frame(i);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = (replay ? p : f.pose).q.toRotationMatrix();
      pose.translation() = (replay ? p : f.pose).p;
      frames.push_back({f.stereo.left.image, f.stereo.right.image, f.stereo.left.depth,
                        f.stereo.left.labels, pose});
    }
    const StereoObstacleDetector det(rt, synth::rectified_calibration(cam), StereoParams{});
    if (!replay) ceiling = ceiling_cells(seq.scene(), frames, det);
    if (cache && !replay) {
      std::FILE* f = std::fopen(ceiling_path.c_str(), "w");
      for (const cv::Point& c : ceiling)
        if (f) std::fprintf(f, "%d %d\n", c.x, c.y);
      if (f) std::fclose(f);
    }
    std::printf("%5u %4dx%-3d %6s %9zu (true obstacle cells seen within %.2f m)\n", seed, w, h,
                "ceil", ceiling.size(), det.max_map_range(0.5 * GlobalMapParams{}.cell_m));
    std::vector<MapRun> pngs;
    const std::vector<std::string> specs = variants();
    for (const int q : codecs) {
      const std::vector<MapRun> ms =
          map_flight(rt, seq, frames, q, flight + "_q" + std::to_string(q));
      if (q == 0) pngs = ms;
      for (std::size_t v = 0; v < ms.size(); ++v) {
        const MapRun& m = ms[v];
        const MapRun& png = pngs[v];
        if (v > 0) std::printf("   variant %s\n", specs[v].c_str());
        const int n = int(m.occupied.size()), n0 = int(png.occupied.size());
        const double change = n0 > 0 ? 100.0 * (n - n0) / n0 : 0.0;
        const int on_ceiling = int(std::count_if(m.occupied.begin(), m.occupied.end(),
                                                 [&](cv::Point c) { return has(ceiling, c); }));
        const std::string codec = q == kMjpeg   ? "mjpeg"
                                  : q == kTruth ? "truth"
                                  : q           ? "q" + std::to_string(q)
                                                : "png";
        std::printf("%5u %4dx%-3d %6s %9d %6.1f%% %7d %8d %4d+%-11d %7.1f%% %5d\n", seed, w, h,
                    codec.c_str(), n, change, m.classes[0], m.classes[1], m.classes[2],
                    m.classes[3], n > 0 ? 100.0 * m.classes[3] / n : 0.0, on_ceiling);
        const int* ps = m.phantom_sources;
        const int total = std::max(1, ps[0] + ps[1] + ps[2] + ps[3]);
        std::printf(
            "   phantom cells' band points: %d, obstacle %.0f %% / misplaced obstacle %.0f %% "
            "/ ground %.0f %% / wall or sky %.0f %%\n",
            ps[0] + ps[1] + ps[2] + ps[3], 100.0 * ps[0] / total, 100.0 * ps[1] / total,
            100.0 * ps[2] / total, 100.0 * ps[3] / total);
        if (std::getenv("UAV_EVAL_MAP_RINGS"))
          for (int R = 0; R < 2; ++R)
            for (const bool ph : {false, true}) {
              std::printf("   ring %d %-7s deeper tenths:", R + 1, ph ? "phantom" : "true");
              for (int k = 0; k <= 10; ++k)
                std::printf(" %d", (ph ? m.ring_phantom : m.ring_true)[R][k]);
              std::printf("\n");
            }
        if (verbose && q != 0) {
          for (std::size_t i = 0; i < m.occupied.size(); ++i)
            if (!has(png.occupied, m.occupied[i]))
              std::printf("   + cell (%d, %d) %.2f m from the truth%s\n", m.occupied[i].x,
                          m.occupied[i].y, m.distance[i],
                          has(ceiling, m.occupied[i]) ? ", ceiling" : "");
          for (std::size_t i = 0; i < png.occupied.size(); ++i)
            if (!has(m.occupied, png.occupied[i]))
              std::printf("   - cell (%d, %d) %.2f m from the truth%s\n", png.occupied[i].x,
                          png.occupied[i].y, png.distance[i],
                          has(ceiling, png.occupied[i]) ? ", ceiling" : "");
        }
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
