// Argument checks of the op entry points.
#include "ops/validate.hpp"

#include <cmath>
#include <sstream>

#include "uav/error.hpp"

namespace uav::ops {

namespace {
std::string type_name(int type) {
  return cv::typeToString(type);
}
}  // namespace

void require_image(const char* op, const char* arg, const cv::Mat& m,
                   std::initializer_list<int> types) {
  if (m.empty())
    throw Error(ErrorCode::InvalidArgument, std::string(op) + ": " + arg + " is empty");
  for (int t : types)
    if (m.type() == t) return;
  std::string want;
  for (int t : types) want += (want.empty() ? "" : " or ") + type_name(t);
  throw Error(ErrorCode::InvalidArgument, std::string(op) + ": " + arg + " has type " +
                                              type_name(m.type()) + ", expected " + want);
}

void require_range(const char* op, const char* arg, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << op << ": " << arg << " = " << v << " is outside [" << lo << ", " << hi << "]";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
}

void require_odd(const char* op, const char* arg, int v) {
  if (v % 2 == 0)
    throw Error(ErrorCode::InvalidArgument,
                std::string(op) + ": " + arg + " = " + std::to_string(v) + " must be odd");
}

void require_same_size(const char* op, const char* a_name, const cv::Mat& a, const char* b_name,
                       const cv::Mat& b, bool same_type) {
  if (a.size() != b.size() || (same_type && a.type() != b.type())) {
    std::ostringstream s;
    s << op << ": " << a_name << " (" << a.cols << "x" << a.rows << " " << type_name(a.type())
      << ") and " << b_name << " (" << b.cols << "x" << b.rows << " " << type_name(b.type())
      << ") differ";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
}

void prepare_output(const char* op, const cv::Mat& src, cv::Mat& dst, int rows, int cols,
                    int type) {
  if (!dst.empty() && dst.data == src.data)
    throw Error(ErrorCode::InvalidArgument,
                std::string(op) + ": dst must not alias src (in-place is not supported)");
  dst.create(rows, cols, type);
  const uchar* s0 = src.datastart;
  const uchar* s1 = src.dataend;
  if (dst.data < s1 && s0 < dst.dataend)
    throw Error(ErrorCode::InvalidArgument, std::string(op) + ": dst overlaps src");
}

void require_finite(const char* op, const char* arg, double v) {
  if (!std::isfinite(v)) {
    std::ostringstream s;
    s << op << ": " << arg << " = " << v << " is not finite";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
}

void require_positive(const char* op, const char* arg, double v) {
  require_finite(op, arg, v);
  if (!(v > 0)) {
    std::ostringstream s;
    s << op << ": " << arg << " = " << v << " must be > 0";
    throw Error(ErrorCode::InvalidArgument, s.str());
  }
}

}  // namespace uav::ops
