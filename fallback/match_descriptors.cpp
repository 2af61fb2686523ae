// match_descriptors (CPU): blocks of query rows packed d-major so that each SIMD lane is one
// query (stages in match_descriptors_simd.inc, per instruction set); threads over blocks.
#include "match_descriptors.hpp"

#include "util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace uav::fallback {

namespace {

// Everything the stages read, and where they write.
struct KnnJob {
  const cv::Mat* query;
  const float* train;  // continuous Nt x D
  int nq, nt, dim;
  const cv::Vec4f* lines;  // per query row; nullptr without the epipolar filter
  const cv::Point2f* train_points;
  float max_d;
  KnnMatch* out;
};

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
  if (p.epipolar) lines = match_descriptors_lines(*p.epipolar);
  out.assign(query.rows, KnnMatch{});
  const KnnJob job{&query,
                   t.ptr<float>(),
                   query.rows,
                   t.rows,
                   query.cols,
                   p.epipolar ? lines.data() : nullptr,
                   p.epipolar ? p.epipolar->train_points.data() : nullptr,
                   p.epipolar ? p.epipolar->max_distance_px : 0.0f,
                   out.data()};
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
