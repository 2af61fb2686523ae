// uav_eval_mono: the monocular pipeline on the rendered pairs of mono_scenes.hpp (near weakly
// textured boxes, open frames of three shapes, far textured obstacles): solid obstacles over
// 2000 px reported (IoU >= 0.3 with their true box) and classified closed or convex, open
// frames `open`, solid obstacles called `open`, the depth error of the triangulated points
// against the rendered depth, and wall times (ours concurrent, ours sequential, the OpenCV-only
// SIFT pipeline), interleaved per pair.
// Usage: uav_eval_mono [--pairs N] [--seed S] [--runs R] [--verbose 1] [--flat G]
//                      [--flat-radius R] [--thin-radius R] [--mops-keep a,b,..] [--sift-max N]
//                      [--sift-grid G]
//                      [--depth-ratio-pct P] [--ground-pct P] [--coarse-pct P]
//                      [--few-points N] [--flat-area N] [--dump DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "median_time.hpp"
#include "mono_scenes.hpp"
#include "support/opencv_mono_reference.hpp"
#include "support/test_support.hpp"
#include "uav/image_io.hpp"
#include "uav/mono_detector.hpp"
#include "uav/mono_output.hpp"

namespace {

using namespace uav;

struct Options {
  int pairs = 20;
  unsigned seed = 1000;
  int runs = 3;  ///< timing rounds per pair (0: no timing)
  bool verbose = false;
  float flat_max_gradient = MonoParams{}.flat_max_gradient;      ///< --flat G
  int flat_radius = MonoParams{}.flat_radius;                    ///< --flat-radius R
  int thin_radius = MonoParams{}.thin_flat_radius;               ///< --thin-radius R (0: none)
  std::vector<int> mops_keep = MonoParams{}.mops.keep_by_level;  ///< --mops-keep a,b,..
  int sift_max = MonoParams{}.sift.max_features;                 ///< --sift-max N
  int sift_grid = MonoParams{}.sift.budget_grid;                 ///< --sift-grid G
  double depth_ratio = MonoParams{}.cluster_depth_ratio;         ///< --depth-ratio-pct P (percent)
  double ground_ratio = MonoParams{}.ground_tolerance_ratio;     ///< --ground-pct P (percent)
  /// --coarse-pct P (percent; 0: no outlines from points near the epipole)
  double coarse = MonoParams{}.coarse_max_depth_uncertainty;
  int few_points = MonoParams{}.interior_few_points;  ///< --few-points N (0: off)
  int flat_area = MonoParams{}.flat_min_area_px;      ///< --flat-area N (pixels)
  std::string dump;  ///< --dump DIR: each pair's `uavision mono` outputs in DIR/seed_S
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(
      stderr,
      "uav_eval_mono: %s\nusage: uav_eval_mono [--pairs N] [--seed S] [--runs R] "
      "[--verbose 0|1] [--flat G] [--flat-radius R] [--thin-radius R] [--mops-keep "
      "a,b,..] [--sift-max N] [--sift-grid G] "
      "[--depth-ratio-pct "
      "P] [--ground-pct P] [--coarse-pct P] [--few-points N] [--flat-area N] [--dump DIR]\n",
      why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage("missing value after " + flag);
    const std::string value = argv[++i];
    if (flag == "--dump") {
      o.dump = value;
      continue;
    }
    if (flag == "--mops-keep") {
      o.mops_keep.clear();
      for (std::size_t a = 0; a < value.size();) {
        const std::size_t b = std::min(value.find(',', a), value.size());
        const std::string item = value.substr(a, b - a);
        char* end = nullptr;
        const long k = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != '\0' || k < 0) usage("--mops-keep: not a count: " + item);
        o.mops_keep.push_back(int(k));
        a = b + 1;
      }
      continue;
    }
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (*end != '\0' || value.empty()) usage(flag + ": not an integer: " + value);
    if (flag == "--pairs")
      o.pairs = int(v);
    else if (flag == "--seed")
      o.seed = unsigned(v);
    else if (flag == "--runs")
      o.runs = int(v);
    else if (flag == "--depth-ratio-pct")
      o.depth_ratio = double(v) / 100;
    else if (flag == "--ground-pct")
      o.ground_ratio = double(v) / 100;
    else if (flag == "--coarse-pct")
      o.coarse = double(v) / 100;
    else if (flag == "--few-points")
      o.few_points = int(v);
    else if (flag == "--flat-area")
      o.flat_area = int(v);
    else if (flag == "--sift-max")
      o.sift_max = int(v);
    else if (flag == "--sift-grid")
      o.sift_grid = int(v);
    else if (flag == "--flat")
      o.flat_max_gradient = float(v);
    else if (flag == "--flat-radius")
      o.flat_radius = int(v);
    else if (flag == "--thin-radius")
      o.thin_radius = int(v);
    else if (flag == "--verbose")
      o.verbose = v != 0;
    else
      usage("unknown flag " + flag);
  }
  if (o.pairs < 1 || o.pairs > 10000) usage("--pairs must be in 1..10000");
  if (o.runs < 0 || o.runs > 100) usage("--runs must be in 0..100");
  if (o.flat_radius < 1 || o.flat_radius > 20) usage("--flat-radius must be in 1..20");
  if (o.thin_radius < 0 || o.thin_radius > 20) usage("--thin-radius must be in 0..20");
  return o;
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area(), uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0;
}

bool solid(synth::ObstacleKind k) {
  return k != synth::ObstacleKind::Frame;
}

constexpr int kMinArea = 2000;
constexpr double kMinIou = 0.3;

struct Tally {
  int solids = 0, solids_found = 0, solids_ok = 0;
  /// The same over the solids whose parallax reaches TriangulationParams::min_parallax_deg: the
  /// others the pair cannot range (no two-view depth: the ceiling).
  int ranged = 0, ranged_found = 0, ranged_ok = 0;
  int frames = 0, frames_found = 0, frames_open = 0;
  int solid_open = 0;
  std::vector<double> rel;     ///< |z - z_true| / z_true of every point
  std::vector<double> dm_rel;  ///< |DM - median true depth| / that, silhouette outlines
  std::vector<double> mops_ms, sift_ms, merge_ms;  ///< per branch, the scored run
  std::vector<double> mops_cpu, sift_cpu;          ///< the branch threads' CPU time, same run
  std::vector<double> cpu_ms;                      ///< process CPU time of the scored run
  std::vector<double> t_conc, t_seq, t_cv, ratio_cv, ratio_seq;
  std::vector<double> cpu_conc, cpu_cv;  ///< per pair, median process CPU time of the timed runs
};

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The result obstacle of largest IoU with `box` (nullptr below kMinIou).
const MonoObstacle* best_match(const MonoResult& r, const cv::Rect& box) {
  const MonoObstacle* best = nullptr;
  double best_iou = kMinIou;
  for (const auto& o : r.obstacles) {
    const double v = iou(o.bbox_px, cv::Rect2d(box));
    if (v >= best_iou) {
      best_iou = v;
      best = &o;
    }
  }
  return best;
}

// The angle between the rays from PREV's and CUR's camera centres to the obstacle's visible
// centroid, radians: what two views can range it with.
double parallax_rad(const bench::MonoScene& m, const synth::ObstacleTruth& o) {
  const Eigen::Vector3d X = o.visible_centroid;  // CUR camera frame
  const Eigen::Vector3d c_prev = (m.pose_cur.inverse() * m.pose_prev).translation();
  return std::acos(std::clamp(X.normalized().dot((X - c_prev).normalized()), -1.0, 1.0));
}

// Why an obstacle was missed or misclassified: the triangulated points inside its true box
// (MOPS / SIFT), those within 10 % of its median depth, their horizontal spread against the
// box's width, the result obstacles overlapping the box, and what the motion allows there
// at best: the parallax at its visible centroid and the depth change per pixel of disparity.
void diagnose_miss(const bench::MonoScene& m, const MonoResult& r, const synth::ObstacleTruth& o) {
  int mops = 0, sift = 0, on_mops = 0, on_sift = 0;
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : r.points) {
    if (!o.bbox.contains(cv::Point(int(p.pixel.x), int(p.pixel.y)))) continue;
    (p.from_mops ? mops : sift)++;
    if (std::abs(p.point.z - o.median_depth) > 0.1 * o.median_depth) continue;
    (p.from_mops ? on_mops : on_sift)++;
    lo = std::min(lo, p.pixel.x);
    hi = std::max(hi, p.pixel.x);
  }
  std::printf(
      "    in the true box: %d MOPS + %d SIFT points, at its depth %d + %d, x-spread %.0f "
      "of %d px;",
      mops, sift, on_mops, on_sift, on_mops + on_sift ? double(hi - lo) : 0.0, o.bbox.width);
  for (const auto& ob : r.obstacles) {
    const cv::Rect2d inter = ob.bbox_px & cv::Rect2d(o.bbox);
    if (inter.area() <= 0) continue;
    std::printf(" [obstacle %s %s DM %.2f box %dx%d at %d,%d, %d pts]", to_string(ob.kind),
                ob.silhouette ? "silhouette" : "mops", ob.outline_distance_m, int(ob.bbox_px.width),
                int(ob.bbox_px.height), int(ob.bbox_px.x), int(ob.bbox_px.y), ob.outline_points);
  }
  const double parallax = parallax_rad(m, o);
  const double f = m.camera.K(0, 0);
  std::printf(" (truth at %d,%d); parallax %.2f deg, %.1f px: %.1f %% depth per px\n", o.bbox.x,
              o.bbox.y, parallax * 180 / CV_PI, parallax * f, 100 / std::max(1e-9, parallax * f));
}

void score(const bench::MonoScene& m, const MonoResult& r, Tally& t, bool verbose) {
  const auto& truth = m.pair.cur_obstacles;
  const cv::Mat& depth = m.pair.cur.depth;
  for (const auto& o : truth) {
    if (verbose && o.visible() && o.area_px < kMinArea)
      std::printf("  seed %u %s %d px at %.1f m, truth box %dx%d at %d,%d (under %d px)\n", m.seed,
                  synth::to_string(o.kind), o.area_px, o.median_depth, o.bbox.width, o.bbox.height,
                  o.bbox.x, o.bbox.y, kMinArea);
    if (o.area_px < kMinArea) continue;
    const MonoObstacle* hit = best_match(r, o.bbox);
    const char* what = hit ? to_string(hit->kind) : "missed";
    if (hit && hit->silhouette)
      t.dm_rel.push_back(std::abs(hit->outline_distance_m - o.median_depth) / o.median_depth);
    if (solid(o.kind)) {
      ++t.solids;
      t.solids_found += hit != nullptr;
      const bool ok =
          hit && (hit->kind == ObstacleKind::Closed || hit->kind == ObstacleKind::Convex);
      t.solids_ok += ok;
      if (parallax_rad(m, o) * 180 / CV_PI >= TriangulationParams{}.min_parallax_deg) {
        ++t.ranged;
        t.ranged_found += hit != nullptr;
        t.ranged_ok += ok;
      }
    } else {
      ++t.frames;
      t.frames_found += hit != nullptr;
      t.frames_open += hit && hit->kind == ObstacleKind::Open;
    }
    if (verbose) {
      std::printf("  seed %u %s%s %d px at %.1f m: %s", m.seed, synth::to_string(o.kind),
                  o.textured ? "" : " (weak texture)", o.area_px, o.median_depth, what);
      if (hit)
        std::printf(
            "%s DM %.2f (%d points, %d near the epipole), DS %s%.2f (%d interior points%s, %d "
            "beside), box %dx%d",
            hit->silhouette ? " silhouette" : "", hit->outline_distance_m, hit->outline_points,
            hit->near_epipole_points, hit->interior_distance_m ? "" : "none ",
            hit->interior_distance_m.value_or(0.0), hit->interior_points,
            hit->interior_from_sweep ? ", sweep" : "", hit->beside_points, int(hit->bbox_px.width),
            int(hit->bbox_px.height));
      std::printf("; truth box %dx%d\n", o.bbox.width, o.bbox.height);
      const bool right = hit && (solid(o.kind) ? hit->kind == ObstacleKind::Closed ||
                                                     hit->kind == ObstacleKind::Convex
                                               : hit->kind == ObstacleKind::Open);
      if (!right) diagnose_miss(m, r, o);
    }
  }
  // Solid obstacles called open: an open result whose best-overlapping truth is solid.
  for (const auto& ob : r.obstacles) {
    if (ob.kind != ObstacleKind::Open) continue;
    const synth::ObstacleTruth* best = nullptr;
    double best_iou = 0;
    for (const auto& o : truth) {
      const double v = o.visible() ? iou(ob.bbox_px, cv::Rect2d(o.bbox)) : 0;
      if (v > best_iou) {
        best_iou = v;
        best = &o;
      }
    }
    if (best && solid(best->kind)) {
      ++t.solid_open;
      if (verbose)
        std::printf(
            "  seed %u: a solid %s (%d px at %.1f m, truth box %dx%d at %d,%d) called open: %s DM "
            "%.2f (%d points), DS %.2f (%d interior points%s), box %dx%d at %d,%d\n",
            m.seed, synth::to_string(best->kind), best->area_px, best->median_depth,
            best->bbox.width, best->bbox.height, best->bbox.x, best->bbox.y,
            ob.silhouette ? "silhouette" : "mops", ob.outline_distance_m, ob.outline_points,
            ob.interior_distance_m.value_or(0.0), ob.interior_points,
            ob.interior_from_sweep ? ", sweep" : "", int(ob.bbox_px.width), int(ob.bbox_px.height),
            int(ob.bbox_px.x), int(ob.bbox_px.y));
    }
  }
  for (const auto& p : r.points) {
    const int x = int(std::lround(p.pixel.x)), y = int(std::lround(p.pixel.y));
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
    const double gt = depth.at<float>(y, x);
    if (gt > 0) t.rel.push_back(std::abs(p.point.z - gt) / gt);
  }
}

void time_pair(const bench::MonoScene& m, MonoObstacleDetector& conc, MonoObstacleDetector& seq,
               int runs, Tally& t) {
  auto sift = cv::SIFT::create();
  const cv::Mat Pa = testkit::projection_matrix(m.camera, m.pose_prev),
                Pb = testkit::projection_matrix(m.camera, m.pose_cur);
  const cv::Mat &a = m.pair.prev.image, &b = m.pair.cur.image;
  std::vector<double> cpu_ours, cpu_cv;  // process CPU time (all threads) of each call
  auto timed = [](std::vector<double>& v, const std::function<void()>& f) {
    const double c0 = cpu_ms();
    f();
    v.push_back(cpu_ms() - c0);
  };
  const std::vector<double> ms = bench::median_ms(
      runs,
      {[&] { timed(cpu_ours, [&] { conc.detect(a, b, m.pose_prev, m.pose_cur); }); },
       [&] { seq.detect(a, b, m.pose_prev, m.pose_cur); },
       [&] { timed(cpu_cv, [&] { testkit::opencv_sift_triangulate(*sift, a, b, Pa, Pb); }); }});
  t.cpu_conc.push_back(median(cpu_ours));
  t.cpu_cv.push_back(median(cpu_cv));
  t.t_conc.push_back(ms[0]);
  t.t_seq.push_back(ms[1]);
  t.t_cv.push_back(ms[2]);
  t.ratio_cv.push_back(ms[0] / ms[2]);
  t.ratio_seq.push_back(ms[0] / ms[1]);
}

double share_within(std::vector<double> v, double limit) {
  if (v.empty()) return 0;
  return double(std::count_if(v.begin(), v.end(), [&](double e) { return e <= limit; })) /
         double(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  Runtime& rt = testkit::fallback_runtime();
  Tally t;
  for (int i = 0; i < opt.pairs; ++i) {
    const unsigned seed = opt.seed + unsigned(i);
    const bench::MonoScene m = bench::render_mono_scene(seed);
    MonoParams pc;
    pc.flat_max_gradient = opt.flat_max_gradient;
    pc.flat_radius = opt.flat_radius;
    pc.thin_flat_radius = opt.thin_radius;
    pc.mops.keep_by_level = opt.mops_keep;
    pc.sift.max_features = opt.sift_max;
    pc.sift.budget_grid = opt.sift_grid;
    pc.cluster_depth_ratio = opt.depth_ratio;
    pc.ground_tolerance_ratio = opt.ground_ratio;
    pc.coarse_max_depth_uncertainty = opt.coarse;
    pc.interior_few_points = opt.few_points;
    pc.flat_min_area_px = opt.flat_area;
    MonoParams ps = pc;
    ps.concurrent = false;
    MonoObstacleDetector conc(rt, m.camera, pc), seq(rt, m.camera, ps);
    const double c0 = cpu_ms();
    const MonoResult r = conc.detect(m.pair.prev.image, m.pair.cur.image, m.pose_prev, m.pose_cur);
    t.cpu_ms.push_back(cpu_ms() - c0);
    if (opt.verbose)
      std::printf("seed %u: frame %s %s %s, box %s; %zu points, %zu obstacles\n", seed,
                  m.frame_shape.c_str(), m.frame_near ? "near" : "far",
                  m.frame_textured ? "textured" : "weak", m.box_textured ? "smooth" : "weak",
                  r.points.size(), r.obstacles.size());
    score(m, r, t, opt.verbose);
    t.mops_ms.push_back(r.mops.ms);
    t.sift_ms.push_back(r.sift.ms);
    t.mops_cpu.push_back(r.mops.cpu_ms);
    t.sift_cpu.push_back(r.sift.cpu_ms);
    t.merge_ms.push_back(r.merge_ms);
    if (!opt.dump.empty()) {
      const std::string dir = opt.dump + "/seed_" + std::to_string(seed);
      ensure_output_dir(dir);
      write_mono_outputs(dir, r, m.pair.prev.image, m.pair.cur.image);
    }
    if (opt.runs > 0) time_pair(m, conc, seq, opt.runs, t);
  }
  std::sort(t.rel.begin(), t.rel.end());
  std::printf(
      "\n| pairs (seeds) | solids >= %d px: reported / closed or convex | open frames: "
      "reported / open | solids called open | points | median depth error | within "
      "10 %% |\n|---|---|---|---|---|---|---|\n",
      kMinArea);
  std::printf("| %d (%u-%u) | %d / %d of %d | %d / %d of %d | %d | %zu | %.2f %% | %.1f %% |\n",
              opt.pairs, opt.seed, opt.seed + unsigned(opt.pairs) - 1, t.solids_found, t.solids_ok,
              t.solids, t.frames_found, t.frames_open, t.frames, t.solid_open, t.rel.size(),
              100 * median(t.rel), 100 * share_within(t.rel, 0.10));
  std::printf(
      "\nsolids >= %d px with a parallax of at least %.1f deg (the others no two views can "
      "range): reported %d, closed or convex %d of %d (%.0f %%); over all solids %d of %d "
      "(%.0f %%)\n",
      kMinArea, TriangulationParams{}.min_parallax_deg, t.ranged_found, t.ranged_ok, t.ranged,
      t.ranged ? 100.0 * t.ranged_ok / t.ranged : 0.0, t.solids_ok, t.solids,
      t.solids ? 100.0 * t.solids_ok / t.solids : 0.0);
  std::printf(
      "\nsilhouette outlines on true obstacles: %zu, DM against the true median depth: "
      "median error %.1f %%\nbranches (first run of each pair, median): MOPS %.1f ms, "
      "SIFT %.1f ms, merge %.1f ms; CPU time (all threads) %.1f ms; branch threads' CPU time "
      "MOPS %.1f ms, SIFT + silhouettes %.1f ms\n",
      t.dm_rel.size(), 100 * median(t.dm_rel), median(t.mops_ms), median(t.sift_ms),
      median(t.merge_ms), median(t.cpu_ms), median(t.mops_cpu), median(t.sift_cpu));
  if (opt.runs > 0)
    std::printf(
        "\nwall time per pair (median over pairs of the median of %d runs, fallback): "
        "ours %.1f ms, ours --sequential %.1f ms, OpenCV pipeline %.1f ms; ours / "
        "OpenCV %.2f (median of per-pair ratios %.2f), concurrent / sequential %.2f "
        "(%.2f)\n",
        opt.runs, median(t.t_conc), median(t.t_seq), median(t.t_cv),
        median(t.t_conc) / median(t.t_cv), median(t.ratio_cv), median(t.t_conc) / median(t.t_seq),
        median(t.ratio_seq));
  if (opt.runs > 0)
    std::printf(
        "CPU time per pair (all threads, median over pairs): ours %.1f ms, OpenCV pipeline "
        "%.1f ms; ours / OpenCV %.2f\n",
        median(t.cpu_conc), median(t.cpu_cv), median(t.cpu_conc) / median(t.cpu_cv));
  return 0;
}
