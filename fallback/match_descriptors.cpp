// match_descriptors (CPU): blocks of query rows packed d-major so that each SIMD lane is one
// query (stages in match_descriptors_simd.inc, per instruction set); threads over blocks. With
// the epipolar filter the queries are ordered along the pencil of their lines first, and the
// train points are bucketed in a grid so that a block tests only the rows near its band.
#include "match_descriptors.hpp"

#include "util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace uav::fallback {

namespace {

// The train points bucketed in a uniform grid over their bounding box (finite points only: the
// others are no candidate of any line): cell c holds rows[start[c] .. start[c + 1]), ascending,
// its centre (cx, cy) and half extents (hx, hy).
struct TrainGrid {
  std::vector<int> start, rows;
  std::vector<float> cx, cy, hx, hy;
};

// Per-thread scratch of the grid path: a bitmap of candidate rows and their list.
struct KnnScratch {
  std::vector<std::uint64_t> bits;
  std::vector<int> rows;
};

// Everything the stages read, and where they write.
struct KnnJob {
  const cv::Mat* query;
  const float* train;  // continuous Nt x D
  int nq, nt, dim;
  const cv::Vec4f* lines;  // per query row; nullptr without the epipolar filter
  const int* order;        // query row of each lane position (blocks take them in this order)
  const cv::Point2f* train_points;
  float max_d;
  KnnMatch* out;
  const TrainGrid* grid;  // with the epipolar filter and enough train rows; else null
};

// Below this many train rows the band test runs over every row (no grid).
constexpr int kGridMinRows = 256;
constexpr int kPointsPerCell = 8;

// False (no grid: every row is tested) without finite points or when their extent overflows
// float, where the cells' bounds would not be finite.
bool train_grid(const std::vector<cv::Point2f>& pts, TrainGrid& g) {
  float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const cv::Point2f& p : pts)
    if (std::isfinite(p.x) && std::isfinite(p.y)) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  if (!std::isfinite(x1 - x0) || !std::isfinite(y1 - y0)) return false;
  const int side = std::clamp(int(std::sqrt(double(pts.size()) / kPointsPerCell)), 1, 64);
  const float w = std::max(x1 - x0, 1.0f) / float(side), h = std::max(y1 - y0, 1.0f) / float(side);
  std::vector<int> cell(pts.size(), -1);
  g.start.assign(std::size_t(side * side) + 1, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cv::Point2f& p = pts[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y))) continue;
    const int cx = std::clamp(int((p.x - x0) / w), 0, side - 1);
    const int cy = std::clamp(int((p.y - y0) / h), 0, side - 1);
    cell[i] = cy * side + cx;
    ++g.start[std::size_t(cell[i]) + 1];
  }
  for (std::size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  g.rows.resize(std::size_t(g.start.back()));
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (cell[i] >= 0) g.rows[std::size_t(fill[std::size_t(cell[i])]++)] = int(i);
  // Each cell's extent from its own points (an empty cell is never visited).
  for (int c = 0; c < side * side; ++c) {
    float a0 = INFINITY, b0 = INFINITY, a1 = -INFINITY, b1 = -INFINITY;
    for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
      const cv::Point2f& p = pts[std::size_t(g.rows[k])];
      a0 = std::min(a0, p.x), a1 = std::max(a1, p.x);
      b0 = std::min(b0, p.y), b1 = std::max(b1, p.y);
    }
    const bool empty = g.start[c + 1] == g.start[c];
    // The centre as the low end plus half the extent: finite where a0 + a1 may not be.
    g.cx.push_back(empty ? 0.0f : a0 + 0.5f * (a1 - a0));
    g.cy.push_back(empty ? 0.0f : b0 + 0.5f * (b1 - b0));
    g.hx.push_back(empty ? 0.0f : 0.5f * (a1 - a0));
    g.hy.push_back(empty ? 0.0f : 0.5f * (b1 - b0));
  }
  return true;
}

// Baseline x86-64 (SSE2) or whatever the build targets.
namespace base {
#if defined(__AVX__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif
constexpr int kSteps = 4;
#include "match_descriptors_simd.inc"
}  // namespace base

// AVX2 (no FMA, so the same roundings), chosen at run time where the CPU has it.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX__)
#define UAV_MATCH_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
constexpr int kLanes = 8;
constexpr int kSteps = 8;
#include "match_descriptors_simd.inc"
}  // namespace avx2
#pragma GCC pop_options
#endif

// Query rows ordered along the pencil of their epipolar lines (all lines l = F x pass through
// the epipole e, F^T e = 0): the key is the angle of l in a basis of the plane orthogonal to e,
// so the lines of one block of lanes are neighbours and their bands overlap, and a train row
// is a candidate of several lanes at once. Each lane's answer does not depend on its block.
std::vector<int> pencil_order(const EpipolarFilter& f, const std::vector<cv::Vec4f>& lines) {
  std::vector<int> order(lines.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  const cv::Matx33d F(f.F);
  cv::Vec3d e;
  double best = 0;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const cv::Vec3d c =
        cv::Vec3d(F(0, a), F(1, a), F(2, a)).cross(cv::Vec3d(F(0, b), F(1, b), F(2, b)));
    if (cv::norm(c) > best) best = cv::norm(c), e = c;
  }
  if (!(best > 0)) return order;
  e /= best;
  // u1, u2: orthonormal, both orthogonal to e.
  const cv::Vec3d seed = std::abs(e[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0);
  const cv::Vec3d u1 = cv::normalize(seed - e * seed.dot(e)), u2 = e.cross(u1);
  std::vector<double> key(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::Vec3d l(lines[i][0], lines[i][1], lines[i][2]);
    double t = std::atan2(l.dot(u2), l.dot(u1));
    if (t < 0) t += 3.141592653589793;  // l and -l are one line
    key[i] = std::isfinite(t) ? t : -1.0;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

// Below this many multiply-adds (Nq * Nt * D) the search runs on the calling thread only.
constexpr double kThreadWork = 4e6;

}  // namespace

std::vector<cv::Vec4f> match_descriptors_lines(const EpipolarFilter& f) {
  const cv::Matx33d F(f.F);
  std::vector<cv::Vec4f> lines;
  lines.reserve(f.query_points.size());
  for (const cv::Point2f& p : f.query_points) {
    const double u = p.x, v = p.y;
    const double a = F(0, 0) * u + F(0, 1) * v + F(0, 2);
    const double b = F(1, 0) * u + F(1, 1) * v + F(1, 2);
    const double c = F(2, 0) * u + F(2, 1) * v + F(2, 2);
    const double n = std::hypot(a, b);
    if (std::isfinite(u) && std::isfinite(v) && n > 0)
      lines.emplace_back(float(a / n), float(b / n), float(c / n), 0.0f);
    else if (std::isfinite(u) && std::isfinite(v) && c == 0)
      lines.emplace_back(0.0f, 0.0f, 0.0f, 0.0f);
    else
      lines.emplace_back(0.0f, 0.0f, INFINITY, 0.0f);
  }
  return lines;
}

KnnMatch knn_from_squared(int query, int best, int second, float best_d2, float second_d2) {
  KnnMatch m;
  m.query = query;
  m.best = best;
  m.second = second;
  m.best_dist = best < 0 ? INFINITY : std::sqrt(best_d2);
  m.second_dist = second < 0 ? INFINITY : std::sqrt(second_d2);
  return m;
}

void match_descriptors(const cv::Mat& query, const cv::Mat& train, std::vector<KnnMatch>& out,
                       const MatchParams& p, bool simd_baseline) {
  const cv::Mat t = train.isContinuous() ? train : train.clone();
  std::vector<cv::Vec4f> lines;
  std::vector<int> order(std::size_t(query.rows));
  for (int i = 0; i < query.rows; ++i) order[i] = i;
  if (p.epipolar) {
    lines = match_descriptors_lines(*p.epipolar);
    order = pencil_order(*p.epipolar, lines);
  }
  out.assign(query.rows, KnnMatch{});
  KnnJob job{&query,
             t.ptr<float>(),
             query.rows,
             t.rows,
             query.cols,
             p.epipolar ? lines.data() : nullptr,
             order.data(),
             p.epipolar ? p.epipolar->train_points.data() : nullptr,
             p.epipolar ? p.epipolar->max_distance_px : 0.0f,
             out.data(),
             nullptr};
  TrainGrid grid;
  if (p.epipolar && t.rows >= kGridMinRows && train_grid(p.epipolar->train_points, grid))
    job.grid = &grid;
#ifdef UAV_MATCH_AVX2
  const bool wide = __builtin_cpu_supports("avx2") && !simd_baseline;
  const int lanes = wide ? avx2::kLanes : base::kLanes;
#else
  const int lanes = base::kLanes;
#endif
  auto run_blocks = [&](int first, int stride) {
    std::vector<float> scratch(std::size_t(job.dim + 3) * lanes);
#ifdef UAV_MATCH_AVX2
    if (wide) return avx2::knn_blocks(job, first, stride, scratch.data());
#endif
    base::knn_blocks(job, first, stride, scratch.data());
  };
  const int blocks = (job.nq + lanes - 1) / lanes;
  const double work = double(job.nq) * job.nt * job.dim;
  const int threads = work < kThreadWork ? 1 : std::clamp(util::thread_budget(), 1, blocks);
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(run_blocks, w, threads);
  run_blocks(0, threads);
  for (std::thread& th : pool) th.join();
}

}  // namespace uav::fallback
