// detect_mops: pyramid -> Harris (harmonic mean) -> 3x3 maxima -> ANMS -> sub-pixel ->
// orientation -> 8 x 8 bias/gain-normalised patches.
#include "uav/mops.hpp"

#include <cmath>

#include "features/mops_patch.hpp"
#include "features/workspace_pool.hpp"
#include "ops/validate.hpp"
#include "uav/anms.hpp"
#include "uav/gaussian.hpp"
#include "uav/harris.hpp"
#include "uav/pyramid.hpp"
#include "util/parallel_tasks.hpp"

namespace uav {

namespace {

constexpr double kGreyScale = 255.0;  // mops_pyramid maps u8 to [0, 1]; strengths scale by 255^2
constexpr float kMinSd = 1e-6f;       // flat patch, on the [0, 1] grey range
constexpr float kRadToDeg = 57.2957795130823f;
constexpr int kWindow = 40;  // descriptor window side at level 0, pixels
constexpr int kPointsPerTask = 64;

// Scratch images reused between calls (see WorkspacePool).
// One strength and one blurred image per level, so that each keeps its size between calls.
// The descriptor rows (rows: those kept, in order; level: one level's, by ANMS rank) likewise.
struct Workspace {
  std::vector<cv::Mat> levels, strength, blurred;
  std::vector<float> rows, level_rows;
};

features::WorkspacePool<Workspace>& workspaces() {
  static features::WorkspacePool<Workspace> pool;
  return pool;
}

void validate(const cv::Mat& image, const MopsParams& p) {
  constexpr const char* op = "detect_mops";
  ops::require_image(op, "image", image, {CV_8UC1});
  ops::require_range(op, "levels", p.levels, 1, 16);
  ops::require_range(op, "sigma_p", p.sigma_p, 1e-3, 100);
  ops::require_range(op, "sigma_d", p.sigma_d, 1e-3, 100);
  ops::require_range(op, "sigma_i", p.sigma_i, 1e-3, 100);
  ops::require_range(op, "sigma_o", p.sigma_o, 1e-3, 100);
  ops::require_range(op, "threshold", p.threshold, 0, 1e12);
  ops::require_range(op, "keep_per_level", p.keep_per_level, 0, 1e9);
  for (int k : p.keep_by_level) ops::require_range(op, "keep_by_level", k, 0, 1e9);
  ops::require_range(op, "c_robust", p.c_robust, 1e-9, 1);
}

}  // namespace

Features detect_mops(Runtime& rt, const cv::Mat& image, const MopsParams& p) {
  validate(image, p);
  auto lease = workspaces().acquire();
  Workspace& ws = *lease;
  MopsPyramidParams pp;
  pp.sigma_p = p.sigma_p;
  pp.levels = p.levels;
  pp.min_size = 1;
  mops_pyramid(rt, image, ws.levels, pp);

  HarrisParams hp;
  hp.mode = HarrisMode::HarmonicMean;
  hp.sigma_d = p.sigma_d;
  hp.sigma_i = p.sigma_i;
  const float grey2 = float(kGreyScale * kGreyScale);
  const double sigma_s = std::sqrt(5.0) * p.sigma_p;  // level l + 2's blur relative to level l
  GaussianParams blur_s;
  blur_s.sigma = sigma_s;  // ksize from sigma, border replicate

  Features out;
  std::vector<float>& rows = ws.rows;
  rows.clear();
  ws.strength.resize(ws.levels.size());
  ws.blurred.resize(ws.levels.size());
  for (int l = 0; l < int(ws.levels.size()); ++l) {
    const cv::Mat& level = ws.levels[l];
    if (level.cols < 3 || level.rows < 3) break;
    cv::Mat &strength = ws.strength[l], &blurred = ws.blurred[l];
    harris_response(rt, level, strength, hp);
    std::vector<Corner> corners = harris_nms(rt, strength, p.threshold / grey2);
    std::vector<cv::Point2f> pts;
    std::vector<float> f;
    for (const Corner& c : corners)
      if (c.x >= 1 && c.y >= 1 && c.x <= level.cols - 2 && c.y <= level.rows - 2) {
        pts.push_back({c.x, c.y});
        f.push_back(c.score);
      }
    const int budget = l < int(p.keep_by_level.size()) ? p.keep_by_level[l] : p.keep_per_level;
    const std::vector<int> kept = anms(pts, f, budget, p.c_robust);
    if (kept.empty()) continue;
    gaussian_blur(rt, level, blurred, blur_s);
    const float scale = std::ldexp(1.0f, l);
    // The points' steps are independent: tasks of consecutive ANMS ranks on the threads the
    // caller's budget gives, the results kept in rank order.
    const int n = int(kept.size());
    std::vector<Keypoint> kps(static_cast<std::size_t>(n));
    std::vector<float>& desc = ws.level_rows;
    desc.resize(std::size_t(n) * kMopsDescriptorSize);
    std::vector<char> ok(static_cast<std::size_t>(n), 0);
    util::parallel_tasks((n + kPointsPerTask - 1) / kPointsPerTask, [&](int t) {
      for (int r = t * kPointsPerTask; r < std::min(n, (t + 1) * kPointsPerTask); ++r) {
        const int i = kept[std::size_t(r)];
        const cv::Point2f q = features::mops_subpixel_peak(strength, int(pts[i].x), int(pts[i].y));
        const float theta = features::mops_orientation(level, q, p.sigma_o);
        float* d = desc.data() + std::size_t(r) * kMopsDescriptorSize;
        if (!features::mops_descriptor(blurred, q, theta, float(kMopsSampleSpacing), kMinSd, d))
          continue;
        Keypoint& k = kps[std::size_t(r)];
        k.x = q.x * scale;
        k.y = q.y * scale;
        k.size = float(kWindow) * scale;
        k.angle = theta * kRadToDeg;
        k.angle = k.angle >= 360 ? k.angle - 360 : k.angle;
        k.response = f[i] * grey2;
        k.octave = l;
        ok[std::size_t(r)] = 1;
      }
    });
    for (int r = 0; r < n; ++r) {
      if (!ok[std::size_t(r)]) continue;
      out.keypoints.push_back(kps[std::size_t(r)]);
      const float* d = desc.data() + std::size_t(r) * kMopsDescriptorSize;
      rows.insert(rows.end(), d, d + kMopsDescriptorSize);
    }
  }
  out.descriptors.create(int(out.keypoints.size()), kMopsDescriptorSize, CV_32F);
  if (!rows.empty()) std::copy(rows.begin(), rows.end(), out.descriptors.ptr<float>());
  return out;
}

}  // namespace uav
