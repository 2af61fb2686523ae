// The sub-pixel step both disparity twins share (sad_disparity, sgm_disparity): the vertex of
// the parabola through three costs, x16, rounded half away from zero; integer only.
#pragma once
#include <cstdint>
#include <cstdlib>

namespace uav::fallback {

/// Offset x16 of the vertex of the parabola through (d-1, cm), (d, c0), (d+1, cp):
/// n = 16 (cm - cp), q = 2 (cm + cp - 2 c0), sign(n) floor((2 |n| + q) / (2 q)); 0 when q <= 0.
/// In the integer type I, which must hold 32 times the costs (SAD sums: 64 bits; SGM sums, at
/// most 32767: int, whose division is the cheaper one).
template <class I>
inline int subpixel_offset_in(I cm, I c0, I cp) {
  const I n = 16 * (cm - cp), q = 2 * (cm + cp - 2 * c0);
  if (q <= 0) return 0;
  const I a = (2 * (n < 0 ? -n : n) + q) / (2 * q);
  return int(n < 0 ? -a : a);
}
inline int subpixel_offset(std::int64_t cm, std::int64_t c0, std::int64_t cp) {
  return subpixel_offset_in<std::int64_t>(cm, c0, cp);
}

}  // namespace uav::fallback
