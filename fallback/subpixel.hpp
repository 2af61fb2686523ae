// The sub-pixel step both disparity twins share (sad_disparity, sgm_disparity): the vertex of
// the parabola through three costs, x16, rounded half away from zero; integer only.
#pragma once
#include <cstdint>
#include <cstdlib>

namespace uav::fallback {

/// Offset x16 of the vertex of the parabola through (d-1, cm), (d, c0), (d+1, cp):
/// n = 16 (cm - cp), q = 2 (cm + cp - 2 c0), sign(n) floor((2 |n| + q) / (2 q)); 0 when q <= 0.
/// In 64 bits, which hold 32 times any SAD sum.
inline int subpixel_offset(std::int64_t cm, std::int64_t c0, std::int64_t cp) {
  const std::int64_t n = 16 * (cm - cp), q = 2 * (cm + cp - 2 * c0);
  if (q <= 0) return 0;
  const std::int64_t a = (2 * (n < 0 ? -n : n) + q) / (2 * q);
  return int(n < 0 ? -a : a);
}

/// The same for costs of at most 2^20 (SGM sums), with the quotient of a double division:
/// numerator and divisor are below 2^26, and a correctly rounded double quotient of such
/// integers reaches an integer only where the exact one does, so its truncation is the
/// integer quotient. (A pipelined division: the integer one stalls the select's pixel loop.)
inline int subpixel_offset_small(int cm, int c0, int cp) {
  const int n = 16 * (cm - cp), q = 2 * (cm + cp - 2 * c0);
  if (q <= 0) return 0;
  const int a = int(double(2 * (n < 0 ? -n : n) + q) / double(2 * q));
  return n < 0 ? -a : a;
}

}  // namespace uav::fallback
