// match_descriptors entry point: validate -> OpenCL launcher -> fallback.
#include <cmath>
#include <string>

#include "fallback/match_descriptors.hpp"
#include "ops/dispatch.hpp"
#include "ops/validate.hpp"
#include "uav/error.hpp"
#include "uav/match.hpp"
#ifdef UAV_HAVE_OPENCL
#include "cl/launchers.hpp"
#endif

namespace uav {

namespace {

constexpr const char* kOp = "match_descriptors";

[[noreturn]] void fail(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, std::string(kOp) + ": " + what);
}

// Whether every value of the CV_32FC1 m is finite: v - v is 0 for finite v and NaN for NaN
// and +-inf (an AND over the comparisons, which vectorises; cv::checkRange goes value by value).
bool all_finite(const cv::Mat& m) {
  for (int r = 0; r < m.rows; ++r) {
    const float* p = m.ptr<float>(r);
    int finite = 1;
    for (int c = 0; c < m.cols; ++c) finite &= int(p[c] - p[c] == 0.0f);
    if (!finite) return false;
  }
  return true;
}

// Type and finiteness of a non-empty descriptor matrix.
void check_descriptors(const char* arg, const cv::Mat& m) {
  if (m.empty()) return;
  ops::require_image(kOp, arg, m, {CV_32FC1});
  if (!all_finite(m)) fail(std::string(arg) + " contains NaN or infinite values");
}

void check_epipolar(const EpipolarFilter& f, int nq, int nt) {
  if (int(f.query_points.size()) != nq)
    fail("epipolar.query_points has " + std::to_string(f.query_points.size()) +
         " points, query has " + std::to_string(nq) + " rows");
  if (int(f.train_points.size()) != nt)
    fail("epipolar.train_points has " + std::to_string(f.train_points.size()) +
         " points, train has " + std::to_string(nt) + " rows");
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(f.F.val[i])) fail("epipolar.F is not finite");
  if (!(f.max_distance_px >= 0) || !std::isfinite(f.max_distance_px))
    fail("epipolar.max_distance_px = " + std::to_string(f.max_distance_px) +
         " must be finite and >= 0");
}

}  // namespace

void match_descriptors(Runtime& rt, const cv::Mat& query, const cv::Mat& train,
                       std::vector<KnnMatch>& out, const MatchParams& p) {
  check_descriptors("query", query);
  check_descriptors("train", train);
  if (!query.empty() && !train.empty() && query.cols != train.cols)
    fail("query has D = " + std::to_string(query.cols) +
         " columns, train has D = " + std::to_string(train.cols));
  const int nq = query.empty() ? 0 : query.rows, nt = train.empty() ? 0 : train.rows;
  if (p.epipolar) check_epipolar(*p.epipolar, nq, nt);
  out.assign(nq, KnnMatch{});
  for (int i = 0; i < nq; ++i) out[i].query = i;
  if (nq == 0 || nt == 0) return;
  ops::run_op(
      rt, kOp,
      [&] {
#ifdef UAV_HAVE_OPENCL
        return cl_launch::match_descriptors(rt, query, train, out, p);
#else
        return false;
#endif
      },
      [&] {
        fallback::match_descriptors(query, train, out, p,
                                    detail::RuntimeAccess::impl(rt).match_simd_baseline);
      });
}

}  // namespace uav
