// StereoObstacleDetector: the per-frame stereo pipeline on the kernels.
#include "uav/stereo_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "stereo/band_obstacles.hpp"
#include "stereo/disparity_noise.hpp"
#include "stereo/edge_snap.hpp"
#include "stereo/feasible_region.hpp"
#include "stereo/flying_pixels.hpp"
#include "stereo/ground_plane.hpp"
#include "stereo/height_grid.hpp"
#include "stereo/hybrid_fill.hpp"
#include "stereo/mixed_pixels.hpp"
#include "stereo/sift_stereo.hpp"
#include "stereo/speckles.hpp"
#include "stereo/surface_planes.hpp"
#include "uav/band_mask.hpp"
#include "uav/depth.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"
#include "uav/remap.hpp"
#include "util/parallel.hpp"
#include "util/trace.hpp"

namespace uav {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

[[noreturn]] void bad(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, what);
}

stereo::Pinhole pinhole(const RectifiedStereo& r) {
  return {r.fx, r.fy, r.cx, r.cy};
}

cv::Mat to_grey(const cv::Mat& m, const char* name, int bits) {
  if (m.empty()) bad(std::string(name) + " image is empty");
  if (m.depth() != CV_8U && m.depth() != CV_16U)
    bad(std::string(name) + " image: unsupported depth " + cv::typeToString(m.type()));
  if (m.channels() != 1 && m.channels() != 3 && m.channels() != 4)
    bad(std::string(name) + " image: unsupported channel count");
  return to_gray8(m, bits, std::string(name) + " image");
}

void validate(const StereoParams& p, const RectifiedStereo& rig) {
  check_input_bits(p.input_bits);
  if (p.bands.distances_m.empty()) bad("bands: at least one distance band is needed");
  for (std::size_t i = 0; i < p.bands.distances_m.size(); ++i) {
    if (!(p.bands.distances_m[i] > 0) || !std::isfinite(p.bands.distances_m[i]))
      bad("bands: " + std::to_string(p.bands.distances_m[i]) + " m is not a positive distance");
    if (i && p.bands.distances_m[i] <= p.bands.distances_m[i - 1])
      bad("bands: distances must be ascending");
  }
  if (!(p.vehicle.diameter_m > 0) || !std::isfinite(p.vehicle.diameter_m))
    bad("uav-diameter: must be a positive number of metres");
  if (!(p.vehicle.margin_m >= 0) || !std::isfinite(p.vehicle.margin_m))
    bad("margin: must be >= 0 metres");
  if (!(p.bands.min_obstacle_area_m2 >= 0)) bad("min-area: must be >= 0 m^2");
  if (!(p.grid.cell_m > 0)) bad("grid-cell: must be > 0 m");
  if (!(p.grid.flying_pixel_ratio >= 0) || !std::isfinite(p.grid.flying_pixel_ratio))
    bad("flying_pixel_ratio: must be >= 0");
  if (!(p.bands.mixed_pixel_ratio >= 0) || !std::isfinite(p.bands.mixed_pixel_ratio))
    bad("mixed_pixel_ratio: must be >= 0");
  if (p.matcher.num_disparities < 0 || p.matcher.num_disparities > 256)
    bad("num_disparities: " + std::to_string(p.matcher.num_disparities) +
        " is outside 1..256 (0 = from the rig and min_range)");
  if (p.matcher.num_disparities == 0 &&
      !(p.matcher.min_range_m > 0 && std::isfinite(p.matcher.min_range_m)))
    bad("min_range: must be a positive number of metres");
  // A search wider than the image leaves no column with a full disparity range.
  if (p.matcher.sad.num_disparities > 0 &&
      p.matcher.sad.min_disparity + p.matcher.sad.num_disparities > rig.size.width)
    bad("num_disparities: " + std::to_string(p.matcher.sad.num_disparities) + " disparities from " +
        std::to_string(p.matcher.sad.min_disparity) + " reach past the " +
        std::to_string(rig.size.width) + " px wide image");
}

// Bands where the UAV (with its margin) is wider than the view can never be free: they read
// blocked. Said once, when the detector is built.
void warn_bands_too_narrow(const StereoParams& p, const RectifiedStereo& rig) {
  std::string bands;
  double need_first = 0, band_first = 0;
  for (double b : p.bands.distances_m) {
    const double need =
        2.0 * stereo::clearance_px(pinhole(rig), p.vehicle.diameter_m, p.vehicle.margin_m, b);
    if (need < std::min(rig.size.width, rig.size.height)) continue;
    if (bands.empty()) need_first = need, band_first = b;
    bands += (bands.empty() ? "" : ", ") + std::to_string(b).substr(0, 4) + " m";
  }
  if (bands.empty()) return;
  std::cerr << "warning: uav-diameter: a " << p.vehicle.diameter_m << " m UAV with "
            << p.vehicle.margin_m << " m margin needs " << int(need_first) << " px at "
            << band_first << " m, more than the " << rig.size.width << "x" << rig.size.height
            << " view: the band(s) at " << bands << " read blocked\n";
}

const char* matcher_name(StereoMatcher m) {
  switch (m) {
    case StereoMatcher::Sgm:
      return "sgm";
    case StereoMatcher::Sad:
      return "sad";
    case StereoMatcher::Sift:
      return "sift";
    case StereoMatcher::Hybrid:
      return "hybrid";
  }
  return "sgm";
}

/// The disparities the rig needs to see min_range_m: ceil(fx B / M) up to a multiple of 16,
/// capped at 256 and half the image width (in multiples of 16 where the width allows).
int disparities_for_range(const RectifiedStereo& rig, double min_range_m) {
  const double need = std::ceil(rig.fx * rig.baseline / min_range_m - 1e-9);
  const int rounded = std::max(16, int(std::ceil(need / 16.0)) * 16);
  const int half = rig.size.width / 2;
  const int cap = std::min(256, half >= 16 ? half / 16 * 16 : std::max(1, half));
  if (rounded > cap) {
    std::cerr << "warning: min_range " << min_range_m << " m needs " << int(need)
              << " disparities; capped at " << cap << ", the nearest measurable distance is "
              << rig.fx * rig.baseline / std::max(1, cap - 1) << " m\n";
    return cap;
  }
  return rounded;
}

}  // namespace

StereoObstacleDetector::StereoObstacleDetector(Runtime& rt, const StereoCalibration& calib,
                                               StereoParams params)
    : rt_(rt), calib_(calib), rig_(make_rectification(calib)), params_(std::move(params)) {
  if (rig_.size.width <= 0 || rig_.size.height <= 0)
    bad(calib.source +
        ": image size unknown (the calibration gives no image_width / image_height): take it "
        "from the frames (with_image_size) before building the detector");
  if (params_.matcher.num_disparities > 0 && params_.matcher.num_disparities <= 256) {
    params_.matcher.sad.num_disparities = params_.matcher.num_disparities;
  } else if (params_.matcher.num_disparities == 0 && params_.matcher.min_range_m > 0 &&
             std::isfinite(params_.matcher.min_range_m)) {
    params_.matcher.sad.num_disparities = disparities_for_range(rig_, params_.matcher.min_range_m);
  }
  params_.matcher.sgm.num_disparities = params_.matcher.sad.num_disparities;
  params_.matcher.sgm.min_disparity = params_.matcher.sad.min_disparity;
  validate(params_, rig_);
  warn_bands_too_narrow(params_, rig_);
}

double StereoObstacleDetector::disparity_sigma_px() const {
  return params_.matcher.kind == StereoMatcher::Sift ? 0.5 : 0.4;
}

// Not given to the maps of `sequence` and `fly`: at 320x240 it cost the JPEG maps 14-29 % of
// their cells on unseen flights and failed the MJPEG video test (bench/README.md, issue 16).
double StereoObstacleDetector::frame_disparity_sigma_px(const StereoResult& r) const {
  const double m = r.disparity_noise_px, s = disparity_sigma_px();
  if (!std::isfinite(m)) return s;
  const double extra = std::max(0.0, m * m - kReferenceNoisePx * kReferenceNoisePx);
  return std::sqrt(s * s + kNoiseScale * kNoiseScale * extra);
}

double StereoObstacleDetector::point_spacing_rad() const {
  return kPointStepPx / rig_.fx;
}

double StereoObstacleDetector::max_map_range(double max_sigma_m) const {
  return std::sqrt(max_sigma_m * rig_.fx * rig_.baseline / disparity_sigma_px());
}

DisparityRange StereoObstacleDetector::disparity_range() const {
  DisparityRange d;
  d.min_disparity = params_.matcher.sad.min_disparity;
  d.num_disparities = params_.matcher.sad.num_disparities;
  const int dmax = d.min_disparity + d.num_disparities - 1;
  d.min_range_m = dmax > 0 ? rig_.fx * rig_.baseline / dmax : 0.0;
  return d;
}

StereoResult StereoObstacleDetector::detect(const cv::Mat& left_in, const cv::Mat& right_in) {
  const util::TraceSpan frame("frame");
  const auto t0 = Clock::now();
  // One bit depth for both views, so that they scale alike.
  const int bits = input_bit_depth(params_.input_bits, left_in, right_in);
  cv::Mat left = to_grey(left_in, "left", bits), right = to_grey(right_in, "right", bits);
  if (left.size() != right.size())
    bad("left (" + std::to_string(left.cols) + "x" + std::to_string(left.rows) + ") and right (" +
        std::to_string(right.cols) + "x" + std::to_string(right.rows) + ") differ in size");
  if (left.size() != rig_.size)
    bad("images are " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
        " but the calibration is for " + std::to_string(rig_.size.width) + "x" +
        std::to_string(rig_.size.height));
  StereoResult r;
  auto t = Clock::now();
  if (rig_.map_left_x.empty()) {
    r.rectified_left = left;
    r.rectified_right = right;
  } else {
    remap_bilinear(rt_, left, rig_.map_left_x, rig_.map_left_y, r.rectified_left);
    remap_bilinear(rt_, right, rig_.map_right_x, rig_.map_right_y, r.rectified_right);
  }
  r.timing.rectify = ms_since(t);
  t = Clock::now();
  const SadParams& sp = params_.matcher.sad;
  // Mixed pixels at depth edges, kept out of the bands (not of the 3-D points): computed in
  // finish() beside the ground fit, after the depth-ready callback (the fan does not read them).
  std::function<cv::Mat()> mixed;
  if (params_.matcher.kind == StereoMatcher::Sgm) {
    const bool fill = params_.matcher.segment_fill && params_.matcher.hybrid.flat_threshold > 0;
    stereo::SegmentFillParams fp;
    fp.texture_threshold = params_.matcher.hybrid.flat_threshold;
    fp.focal_px = rig_.fx;
    fp.keep_unfilled = true;
    fp.max_sad_smooth = 1.01;  // SGM is smooth everywhere: the plane decides
    fp.matched_agree_px = params_.matcher.segment_fill_agree_px;
    stereo::SegmentFillPlan plan;
    auto plan_fill = [&](const cv::Mat& matched) {
      const util::TraceSpan span("fill.plan");
      plan = stereo::plan_low_texture_segments(rt_, r.rectified_left, r.rectified_right, {},
                                               sp.min_disparity, sp.num_disparities, fp, matched);
    };
    auto match = [&] {
      const util::TraceSpan span("sgm");
      sgm_disparity(rt_, r.rectified_left, r.rectified_right, r.disparity16, params_.matcher.sgm);
      if (params_.matcher.sgm_edge_snap_ratio > 0) {
        const util::TraceSpan snap("sgm.edge_snap");
        stereo::EdgeSnapParams ep;
        ep.jump_ratio = params_.matcher.sgm_edge_snap_ratio;
        ep.reach_x = params_.matcher.sgm.census_width / 2 + 1;
        ep.reach_y = params_.matcher.sgm.census_height / 2 + 1;
        ep.invalid = short((params_.matcher.sgm.min_disparity - 1) * 16);
        stereo::snap_fattened_edges(r.disparity16, r.rectified_left, r.rectified_right, ep);
      }
    };
    if (fill && fp.matched_agree_px <= 0) {
      // The fill's segments and planes come from the two views alone: planned by one thread
      // while the matching starts on the other (which the planning thread then joins).
      util::parallel_bands(2, 2, [&](int i0, int i1) {
        for (int i = i0; i < i1; ++i) i == 0 ? match() : plan_fill(cv::Mat());
      });
    } else {
      match();
      if (fill) plan_fill(r.disparity16);
    }
    if (fill) {
      const util::TraceSpan span("fill.apply");
      stereo::apply_low_texture_segments(plan, r.disparity16, fp);
    }
  } else if (params_.matcher.kind != StereoMatcher::Sift) {
    sad_disparity(rt_, r.rectified_left, r.rectified_right, r.disparity16, sp);
  }
  if (params_.matcher.kind != StereoMatcher::Sift) {
    const short invalid = short((sp.min_disparity - 1) * 16);
    const util::TraceSpan speckles("speckles");
    stereo::remove_speckles(r.disparity16,
                            params_.matcher.speckle_max_px < 0 ? stereo::auto_speckle_px(rig_.size)
                                                               : params_.matcher.speckle_max_px,
                            invalid);
    // A strip beside an edge is as wide as about half the matching window.
    const bool sgm = params_.matcher.kind == StereoMatcher::Sgm;
    const int reach_x = (sgm ? params_.matcher.sgm.census_width : sp.block_size) / 2 + 1;
    const int reach_y = (sgm ? params_.matcher.sgm.census_height : sp.block_size) / 2 + 1;
    // The matched disparity: the hybrid's fill below changes r.disparity16 in place.
    const cv::Mat matched =
        params_.matcher.kind == StereoMatcher::Hybrid ? r.disparity16.clone() : r.disparity16;
    // The frame's disparity noise is measured in the same task, beside the ground fit (on the
    // final disparity: the header shares r.disparity16's pixels, filled by then).
    mixed = [matched, final = r.disparity16, &noise = r.disparity_noise_px,
             ratio = params_.bands.mixed_pixel_ratio, reach_x, reach_y, invalid] {
      const util::TraceSpan span("noise.mixed");
      noise = stereo::disparity_noise_px(final);
      return stereo::mixed_pixel_mask(matched, ratio, reach_x, reach_y, invalid);
    };
  }
  r.timing.disparity = ms_since(t);
  if (params_.matcher.kind == StereoMatcher::Sift ||
      params_.matcher.kind == StereoMatcher::Hybrid) {
    const auto ts = Clock::now();
    const bool need_sift = params_.matcher.kind == StereoMatcher::Sift ||
                           params_.matcher.hybrid.sift_points || params_.matcher.hybrid.hole_fill;
    const auto pts = need_sift ? stereo::sift_support_points(
                                     rt_, r.rectified_left, r.rectified_right, sp.min_disparity,
                                     sp.num_disparities, params_.matcher.sift.detector,
                                     params_.matcher.sift.ratio)
                               : std::vector<stereo::SupportPoint>{};
    r.sift_points = int(pts.size());
    if (params_.matcher.kind == StereoMatcher::Sift)
      r.disparity16 = stereo::sparse_disparity16(pts, rig_.size, short((sp.min_disparity - 1) * 16),
                                                 params_.matcher.sift.disc_min_radius_px);
    else {
      stereo::SegmentFillParams fp;
      fp.texture_threshold = params_.matcher.hybrid.flat_threshold;
      fp.focal_px = rig_.fx;
      if (fp.texture_threshold > 0)
        stereo::fill_low_texture_segments(rt_, r.disparity16, r.rectified_left, r.rectified_right,
                                          pts, sp.min_disparity, sp.num_disparities, fp);
      if (params_.matcher.hybrid.hole_fill)
        stereo::fill_holes_from_support(
            r.disparity16,
            params_.matcher.hybrid.texture_threshold > 0
                ? stereo::low_texture_mask(rt_, r.rectified_left,
                                           params_.matcher.hybrid.texture_ksize,
                                           params_.matcher.hybrid.texture_threshold)
                : cv::Mat(),
            pts, sp.min_disparity, sp.num_disparities, params_.matcher.hybrid.margin_px, 1.0f,
            params_.matcher.hybrid.min_inlier_fraction);
    }
    r.timing.sift = ms_since(ts);
  }
  t = Clock::now();
  DepthParams dp;
  dp.focal_px = float(rig_.fx);
  dp.baseline_m = float(rig_.baseline);
  dp.min_disparity = params_.matcher.sad.min_disparity;
  {
    const util::TraceSpan span("depth");
    disparity_to_depth(rt_, r.disparity16, r.depth, dp);
  }
  r.timing.disparity += ms_since(t);
  finish(r, std::chrono::duration<double, std::milli>(t0.time_since_epoch()).count(), mixed);
  return r;
}

StereoResult StereoObstacleDetector::detect_from_disparity(const cv::Mat& disparity16,
                                                           const cv::Mat& left) {
  const auto t0 = Clock::now();
  if (disparity16.empty()) bad("disparity image is empty");
  if (disparity16.size() != rig_.size)
    bad("disparity image is " + std::to_string(disparity16.cols) + "x" +
        std::to_string(disparity16.rows) + " but the calibration is for " +
        std::to_string(rig_.size.width) + "x" + std::to_string(rig_.size.height));
  StereoResult r;
  r.matcher = "input";
  if (disparity16.type() == CV_16UC1) {
    // Guidance / PNG: unsigned x16, 0 = invalid.
    disparity16.convertTo(r.disparity16, CV_16SC1);
    r.disparity16.setTo(-16, disparity16 == 0);
    r.disparity16.setTo(-16, disparity16 > 32767);
  } else if (disparity16.type() == CV_16SC1) {
    r.disparity16 = disparity16.clone();
  } else {
    bad("disparity image must be 16-bit (x16 fixed point), got " +
        cv::typeToString(disparity16.type()));
  }
  if (!left.empty())
    r.rectified_left = to_grey(left, "left", input_bit_depth(params_.input_bits, left));
  auto t = Clock::now();
  DepthParams dp;
  dp.focal_px = float(rig_.fx);
  dp.baseline_m = float(rig_.baseline);
  dp.min_disparity = 0;
  disparity_to_depth(rt_, r.disparity16, r.depth, dp);
  r.timing.disparity = ms_since(t);
  finish(r, std::chrono::duration<double, std::milli>(t0.time_since_epoch()).count());
  return r;
}

StereoResult StereoObstacleDetector::detect_from_depth(const cv::Mat& depth, const cv::Mat& left) {
  const auto t0 = Clock::now();
  if (depth.empty()) bad("depth image is empty");
  if (depth.type() != CV_32FC1) bad("depth image must be CV_32FC1 metres");
  if (depth.size() != rig_.size)
    bad("depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
        " but the calibration is for " + std::to_string(rig_.size.width) + "x" +
        std::to_string(rig_.size.height));
  StereoResult r;
  r.matcher = "input";
  r.depth = depth.clone();
  // Non-finite or negative depth is invalid.
  r.depth.setTo(0, ~(r.depth == r.depth));
  r.depth.setTo(0, r.depth < 0);
  if (!left.empty())
    r.rectified_left = to_grey(left, "left", input_bit_depth(params_.input_bits, left));
  finish(r, std::chrono::duration<double, std::milli>(t0.time_since_epoch()).count());
  return r;
}

// 3-D: points (every kPointStepPx-th pixel) and the height grid, from the depth and the ground
// plane.
void StereoObstacleDetector::reconstruct(StereoResult& r) const {
  const stereo::Pinhole cam = pinhole(rig_);
  r.points.clear();
  r.point_colors.clear();
  constexpr int step = kPointStepPx;
  r.points.reserve(std::size_t((r.depth.rows + step - 1) / step) *
                   ((r.depth.cols + step - 1) / step));
  r.point_colors.reserve(r.points.capacity());
  // A flying pixel: its inverse depth (disparity) differs from a valid 4-neighbour's by more
  // than flying_pixel_ratio of its own (flagged per sampled row, all columns at once).
  const float fly = static_cast<float>(params_.grid.flying_pixel_ratio);
  thread_local std::vector<std::uint8_t> flying_kept;
  std::vector<std::uint8_t>& flying = flying_kept;
  flying.resize(std::size_t(r.depth.cols));
  // The rays' x of the sampled columns, computed once (as cam.ray computes them).
  thread_local std::vector<double> ray_x_kept;
  std::vector<double>& ray_x = ray_x_kept;
  ray_x.resize(std::size_t(r.depth.cols));
  for (int u = 0; u < r.depth.cols; u += step) ray_x[std::size_t(u)] = cam.ray(u, 0)[0];
  for (int v = 0; v < r.depth.rows; v += step) {
    const float* z = r.depth.ptr<float>(v);
    const uchar* g = r.rectified_left.empty() ? nullptr : r.rectified_left.ptr<uchar>(v);
    const double ray_y = cam.ray(0, v)[1];
    stereo::flying_pixels_of_row(r.depth, v, fly, flying.data());
    for (int u = 0; u < r.depth.cols; u += step) {
      if (!(z[u] > 0) || z[u] > params_.grid.max_range_m || flying[std::size_t(u)]) continue;
      const cv::Vec3d p = cv::Vec3d(ray_x[std::size_t(u)], ray_y, 1.0) * double(z[u]);
      r.points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
      const uchar c = g ? g[u] : 200;
      r.point_colors.emplace_back(c, c, c);
    }
  }
  r.grid = stereo::height_grid(r.points, r.ground, params_.grid.cell_m, params_.grid.max_range_m);
}

void StereoObstacleDetector::finish(StereoResult& r, double t_start_ms,
                                    const std::function<cv::Mat()>& not_obstacle_of) {
  const stereo::Pinhole cam = pinhole(rig_);
  r.backend = rt_.describe();
  r.image_size = rig_.size;
  r.disparity_range = disparity_range();
  if (r.matcher.empty()) r.matcher = matcher_name(params_.matcher.kind);
  r.valid_fraction = double(cv::countNonZero(r.depth > 0)) / double(r.depth.total());

  // Ground: fit, then hide its pixels from the band masks; the mixed pixels meanwhile as a
  // second task.
  auto t = Clock::now();
  cv::Mat obstacle_depth = r.depth, not_obstacle;
  r.ground_mask = cv::Mat::zeros(r.depth.size(), CV_8UC1);
  auto fit_ground = [&] {
    if (!params_.ground.remove) return;
    stereo::GroundSearch search;
    search.max_tilt_deg = kSearchGroundTiltDeg;
    r.ground_source = "search";
    if (expected_up_ && cv::norm(*expected_up_) > 1e-9) {
      search.up = *expected_up_;
      search.max_tilt_deg = kPoseGroundToleranceDeg;
      r.ground_source = "pose";
    }
    {
      const util::TraceSpan span("ground.fit");
      r.ground = stereo::fit_ground_plane(r.depth, cam, params_.ground.tolerance_m, 4, search);
    }
    const util::TraceSpan span("ground.mask");
    if (r.ground) {
      r.ground_mask = stereo::ground_mask(r.depth, cam, *r.ground, params_.ground.tolerance_m);
      stereo::reclaim_vertical_faces(r.depth, r.ground_mask);
      obstacle_depth = r.depth.clone();
      obstacle_depth.setTo(0, r.ground_mask);
    }
  };
  util::parallel_bands(2, not_obstacle_of ? 2 : 1, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
      if (i == 0)
        fit_ground();
      else if (not_obstacle_of)
        not_obstacle = not_obstacle_of();
    }
  });
  r.timing.ground = ms_since(t);
  if (depth_ready_) depth_ready_(r);

  // Bands: fused mask chain on the kernels, then obstacles per band.
  t = Clock::now();
  std::vector<float> bands(params_.bands.distances_m.begin(), params_.bands.distances_m.end());
  std::vector<cv::Mat> masks;
  BandMaskParams bp;
  bp.mean_ksize = params_.bands.mean_ksize;
  bp.erode_ksize = params_.bands.erode_ksize;
  bp.dilate_ksize = params_.bands.dilate_ksize;
  if (!not_obstacle.empty() && cv::countNonZero(not_obstacle)) {
    if (obstacle_depth.data == r.depth.data) obstacle_depth = r.depth.clone();
    obstacle_depth.setTo(0, not_obstacle);
  }
  // Two tasks: the surfaces, then the 3-D points and height grid (they read the depth and the
  // ground only); the planar surfaces and their refit, on a copy that replaces the obstacle
  // depths once both are done (the surfaces are labelled on the depths before the refit).
  cv::Mat surfaces, planes, refit_depth;
  stereo::SurfacePlaneParams sp;
  sp.focal_baseline = rig_.fx * rig_.baseline;
  sp.sigma_px = disparity_sigma_px();
  const bool refit = params_.bands.refit_planes;
  util::parallel_bands(2, 2, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
      if (i == 0) {
        {
          const util::TraceSpan span("surfaces");
          surfaces = stereo::surface_labels(obstacle_depth);
        }
        const auto tr = Clock::now();
        const util::TraceSpan span("reconstruct");
        reconstruct(r);
        r.timing.reconstruct = ms_since(tr);
      } else if (refit) {
        const util::TraceSpan span("planes.refit");
        planes = stereo::plane_segments(obstacle_depth, sp.focal_baseline, 0.25);
        refit_depth = obstacle_depth.clone();
        stereo::refit_surface_planes(refit_depth, planes, sp);
      }
    }
  });
  if (refit) obstacle_depth = refit_depth;
  {
    const util::TraceSpan span("band_masks");
    band_masks(rt_, obstacle_depth, bands, masks, bp);
  }
  r.bands.resize(bands.size());
  // Obstacles of every band at once (their regions spread over the pool), then each band's
  // merge and feasible regions in one task per band.
  const int nb = int(bands.size());
  std::vector<stereo::BandObstacleParams> ops(bands.size());
  for (int b = 0; b < nb; ++b) {
    BandResult& band = r.bands[std::size_t(b)];
    band.max_distance_m = bands[std::size_t(b)];
    band.min_area_px =
        stereo::min_area_px_at(params_.bands.min_obstacle_area_m2, cam, bands[std::size_t(b)]);
    stereo::BandObstacleParams& op = ops[std::size_t(b)];
    op.band_m = bands[std::size_t(b)];
    op.min_area_px = band.min_area_px;
    op.min_area_m2 = params_.bands.min_obstacle_area_m2;
    op.split_ratio = params_.bands.depth_split_ratio;
    // The matcher's noise at the edge as a depth fraction (capped: a surface that spreads
    // wider is not judged whole); a given disparity or depth has no matcher noise.
    const double edge_d = rig_.fx * rig_.baseline / op.band_m;
    op.edge_tolerance =
        r.matcher != "input" && edge_d > 0
            ? std::min(0.2, params_.bands.edge_noise_multiple * disparity_sigma_px() / edge_d)
            : 0.0;
  }
  // Each band's feasible regions in its own task, as soon as its obstacles are ready.
  std::vector<cv::Mat> kept;
  std::vector<double> feasible_ms(bands.size(), 0.0);
  const util::TraceSpan obstacles_span("obstacles");
  stereo::band_obstacles_of_bands(
      masks, ops, obstacle_depth, r.depth, cam, kept, surfaces,
      [&](int b, std::vector<StereoObstacle>& obstacles, const cv::Mat& mask) {
        const auto tf = Clock::now();
        const util::TraceSpan span("feasible");
        BandResult& band = r.bands[std::size_t(b)];
        band.obstacles = std::move(obstacles);
        band.mask = mask;
        const double need = stereo::clearance_px(cam, params_.vehicle.diameter_m,
                                                 params_.vehicle.margin_m, band.max_distance_m);
        band.feasible =
            stereo::feasible_regions(band.mask, cam, need, band.max_distance_m, band.steer_deg);
        band.blocked = !band.steer_deg.has_value();
        feasible_ms[std::size_t(b)] = ms_since(tf);
      });
  // The feasible regions' share: the longest band's.
  for (double ms : feasible_ms) r.timing.feasible = std::max(r.timing.feasible, ms);
  r.timing.obstacles = ms_since(t) - r.timing.feasible;

  r.timing.total =
      std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count() -
      t_start_ms;
}

}  // namespace uav
