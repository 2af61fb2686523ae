// Argument checks shared by the op entry points; each throws Error{InvalidArgument} naming
// the operation and the argument.
#pragma once
#include <initializer_list>
#include <opencv2/core.hpp>
#include <string>

namespace uav::ops {

/// `m` is non-empty, single-channel and of one of `types` (CV_8UC1, CV_32FC1, ...).
void require_image(const char* op, const char* arg, const cv::Mat& m,
                   std::initializer_list<int> types);
/// lo <= v <= hi.
void require_range(const char* op, const char* arg, double v, double lo, double hi);
/// v is odd.
void require_odd(const char* op, const char* arg, int v);
/// a and b have the same size (and type when same_type).
void require_same_size(const char* op, const char* a_name, const cv::Mat& a, const char* b_name,
                       const cv::Mat& b, bool same_type = true);
/// `dst` is (re)allocated as rows x cols of `type` and does not share memory with `src`.
void prepare_output(const char* op, const cv::Mat& src, cv::Mat& dst, int rows, int cols, int type);
/// v is finite (not NaN, not +-inf).
void require_finite(const char* op, const char* arg, double v);
/// v is finite and > 0.
void require_positive(const char* op, const char* arg, double v);

}  // namespace uav::ops
