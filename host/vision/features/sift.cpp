// detect_sift: scale space (sift_scale_space) -> extrema -> orientations -> descriptors.
#include "uav/sift.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "features/sift_descriptor.hpp"
#include "features/sift_extrema.hpp"
#include "features/sift_gradients.hpp"
#include "features/sift_orientation.hpp"
#include "features/workspace_pool.hpp"
#include "ops/validate.hpp"
#include "uav/pyramid.hpp"
#include "util/parallel_tasks.hpp"

namespace uav {

namespace {

using features::SiftCandidate;

constexpr float kRadToDeg = 57.2957795130823f;
constexpr int kScanPixelsPerTask = 1 << 16;
constexpr int kKeypointsPerTask = 64;

struct Gradients {
  cv::Mat mag, ori;
};

// One unit of the first parallel phase: the gradients of one Gaussian level, or the extrema
// scan of a band of rows of one DoG level.
struct ScanTask {
  bool gradients;
  int octave, layer, row_begin, row_end;
};

// Octave pixels -> input pixels. Octave o samples octave 0 at every 2^o-th pixel; a doubled
// octave 0 puts input pixel x at 2x + 0.5 (linear upsampling aligned on pixel centres).
struct OctaveFrame {
  bool upsampled;
  float to_input(float v, int o) const {
    const float v0 = std::ldexp(v, o);
    return upsampled ? 0.5f * (v0 - 0.5f) : v0;
  }
  float scale(int o) const { return std::ldexp(upsampled ? 0.5f : 1.0f, o); }
};

// Scratch images reused between calls (see WorkspacePool).
struct Workspace {
  ScaleSpace ss;
  std::vector<std::vector<Gradients>> grads;
};

features::WorkspacePool<Workspace>& workspaces() {
  static features::WorkspacePool<Workspace> pool;
  return pool;
}

struct Oriented {
  int candidate;
  float angle;  // radians
};

void validate(const cv::Mat& image, const SiftParams& p) {
  constexpr const char* op = "detect_sift";
  ops::require_image(op, "image", image, {CV_8UC1});
  ops::require_range(op, "intervals", p.intervals, 1, 8);
  ops::require_range(op, "sigma", p.sigma, 0.5, 10);
  ops::require_range(op, "contrast_threshold", p.contrast_threshold, 0, 1);
  ops::require_range(op, "edge_threshold", p.edge_threshold, 1, 1e6);
  ops::require_range(op, "max_features", p.max_features, 0, 1e9);
  ops::require_range(op, "budget_grid", p.budget_grid, 0, 1024);
}

std::vector<ScanTask> make_tasks(const ScaleSpace& ss) {
  std::vector<ScanTask> tasks;
  for (int o = 0; o < int(ss.dogs.size()); ++o) {
    const cv::Mat& d = ss.dogs[o][0];
    const int band = std::max(8, kScanPixelsPerTask / std::max(d.cols, 1));
    for (int i = 1; i <= ss.intervals; ++i) {
      tasks.push_back({true, o, i, 0, 0});
      for (int y = 0; y < d.rows; y += band) tasks.push_back({false, o, i, y, y + band});
    }
  }
  return tasks;  // largest octave first: balances the threads (order does not change results)
}

// The order in which a budget takes the candidates. Without a grid: strongest first. With a
// grid of G x G cells an octave: by round (the rank of a candidate among those of its octave
// and cell, strongest first), then strongest first; ties by index (deterministic).
std::vector<int> budget_order(const std::vector<SiftCandidate>& cands, const ScaleSpace& ss,
                              int grid) {
  const int n = int(cands.size());
  std::vector<int> order(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) order[std::size_t(i)] = i;
  auto stronger = [&](int a, int b) { return cands[a].response > cands[b].response; };
  if (grid <= 0) {
    std::stable_sort(order.begin(), order.end(), stronger);
    return order;
  }
  auto cell_of = [&](const SiftCandidate& c) {
    const cv::Mat& d = ss.dogs[c.octave][0];
    const int cx = std::clamp(int(c.x * float(grid) / float(d.cols)), 0, grid - 1);
    const int cy = std::clamp(int(c.y * float(grid) / float(d.rows)), 0, grid - 1);
    return (c.octave * grid + cy) * grid + cx;
  };
  std::vector<int> cell(std::size_t(n), 0), round(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) cell[std::size_t(i)] = cell_of(cands[std::size_t(i)]);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cell[a] != cell[b] ? cell[a] < cell[b] : stronger(a, b);
  });
  for (int k = 1; k < n; ++k) {
    const int i = order[std::size_t(k)], prev = order[std::size_t(k - 1)];
    round[std::size_t(i)] = cell[i] == cell[prev] ? round[prev] + 1 : 0;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (round[a] != round[b]) return round[a] < round[b];
    if (cands[a].response != cands[b].response) return stronger(a, b);
    return a < b;
  });
  return order;
}

}  // namespace

Features detect_sift(Runtime& rt, const cv::Mat& image, const SiftParams& p) {
  validate(image, p);
  SiftScaleSpaceParams sp;
  sp.intervals = p.intervals;
  sp.sigma = p.sigma;
  sp.upsample = p.upsample;
  auto lease = workspaces().acquire();
  Workspace& ws = *lease;
  ScaleSpace& ss = ws.ss;
  sift_scale_space(rt, image, ss, sp);  // u8 -> [0, 1]
  const int s = ss.intervals, octaves = int(ss.dogs.size());

  features::SiftExtremaConfig cfg;
  cfg.intervals = s;
  cfg.sigma = ss.sigma;
  cfg.contrast_threshold = p.contrast_threshold;
  cfg.edge_threshold = p.edge_threshold;

  // Phase 1: gradient images of levels 1..s and extrema of DoG levels 1..s, all octaves.
  std::vector<std::vector<Gradients>>& grads = ws.grads;
  grads.resize(octaves);
  for (auto& g : grads) g.resize(s + 1);
  const std::vector<ScanTask> tasks = make_tasks(ss);
  std::vector<std::vector<SiftCandidate>> found(tasks.size());
  util::parallel_tasks(int(tasks.size()), [&](int t) {
    const ScanTask& k = tasks[t];
    if (k.gradients) {
      Gradients& g = grads[k.octave][k.layer];
      features::sift_gradients(ss.gaussians[k.octave][k.layer], g.mag, g.ori);
    } else {
      features::find_sift_extrema(ss.dogs[k.octave], k.octave, k.layer, k.row_begin, k.row_end, cfg,
                                  found[t]);
    }
  });
  std::vector<SiftCandidate> cands;
  for (const auto& f : found) cands.insert(cands.end(), f.begin(), f.end());

  // Phase 2: orientations (one keypoint per histogram peak). With a budget, only of the
  // candidates it takes first (budget_order). Without a grid: a candidate's keypoints share
  // its response, so once the budget is filled by candidates of response >= r, one weaker than
  // r cannot be among the strongest. With a grid: the first max_features keypoints in that
  // order.
  const int n_cand = int(cands.size());
  const bool budget = p.max_features > 0 && n_cand > p.max_features;
  const bool spread = budget && p.budget_grid > 0;
  std::vector<int> todo;
  if (budget) {
    todo = budget_order(cands, ss, p.budget_grid);
  } else {
    todo.resize(std::size_t(n_cand));
    for (int i = 0; i < n_cand; ++i) todo[std::size_t(i)] = i;
  }
  std::vector<std::vector<Oriented>> oriented;
  for (int done = 0, count = 0; done < n_cand;) {
    const int end =
        budget ? std::min(n_cand, done + std::max(kKeypointsPerTask, p.max_features - count))
               : n_cand;
    const int n_chunks = (end - done + kKeypointsPerTask - 1) / kKeypointsPerTask;
    const std::size_t first = oriented.size();
    oriented.resize(first + std::size_t(n_chunks));
    util::parallel_tasks(n_chunks, [&](int t) {
      float angles[features::kSiftOrientationBins];
      const int stop = std::min(end, done + (t + 1) * kKeypointsPerTask);
      for (int k = done + t * kKeypointsPerTask; k < stop; ++k) {
        const int i = todo[std::size_t(k)];
        const SiftCandidate& c = cands[i];
        const Gradients& g = grads[c.octave][c.layer];
        const int n = features::sift_orientations(g.mag, g.ori, c.x, c.y, c.sigma, angles);
        for (int a = 0; a < n; ++a) oriented[first + std::size_t(t)].push_back({i, angles[a]});
      }
    });
    for (std::size_t t = first; t < oriented.size(); ++t) count += int(oriented[t].size());
    done = end;
    if (budget && count >= p.max_features && done < n_cand &&
        (spread ||
         cands[todo[std::size_t(done)]].response < cands[todo[std::size_t(done - 1)]].response))
      break;
  }

  // Keypoints in input pixels, strongest first with a total tie-break (deterministic).
  const OctaveFrame frame{ss.upsampled};
  std::vector<std::pair<Keypoint, Oriented>> all;
  // With a grid the chunks hold the keypoints in budget order: the first max_features stay.
  const std::size_t keep = spread ? std::size_t(p.max_features) : std::size_t(-1);
  for (const auto& chunk : oriented)
    for (const Oriented& o : chunk) {
      if (all.size() >= keep) break;
      const SiftCandidate& c = cands[o.candidate];
      Keypoint k;
      k.x = frame.to_input(c.x, c.octave);
      k.y = frame.to_input(c.y, c.octave);
      k.size = 2 * c.sigma * frame.scale(c.octave);
      k.angle = o.angle * kRadToDeg;
      k.angle = k.angle >= 360 ? k.angle - 360 : k.angle;
      k.response = c.response;
      k.octave = c.octave - (ss.upsampled ? 1 : 0);
      all.push_back({k, o});
    }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    const Keypoint &u = a.first, &v = b.first;
    return std::make_tuple(-u.response, u.x, u.y, u.size, u.angle) <
           std::make_tuple(-v.response, v.x, v.y, v.size, v.angle);
  });
  if (p.max_features > 0 && int(all.size()) > p.max_features) all.resize(p.max_features);

  // Phase 3: descriptors, computed in scan order (candidates are sorted by octave, level and
  // row) so that neighbouring windows share the cache; stored in response order.
  Features out;
  const int n = int(all.size());
  out.keypoints.resize(n);
  out.descriptors.create(n, kSiftDescriptorSize, CV_32F);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return all[a].second.candidate < all[b].second.candidate; });
  const int d_chunks = (n + kKeypointsPerTask - 1) / kKeypointsPerTask;
  util::parallel_tasks(d_chunks, [&](int t) {
    const int end = std::min(n, (t + 1) * kKeypointsPerTask);
    for (int r = t * kKeypointsPerTask; r < end; ++r) {
      const int i = order[r];
      out.keypoints[i] = all[i].first;
      const SiftCandidate& c = cands[all[i].second.candidate];
      const Gradients& g = grads[c.octave][c.layer];
      features::sift_descriptor(g.mag, g.ori, c.x, c.y, c.sigma, all[i].second.angle,
                                out.descriptors.ptr<float>(i));
    }
  });
  return out;
}

}  // namespace uav
