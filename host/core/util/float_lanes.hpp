// Four-float vectors (SSE2, the build's baseline: wider GCC vector types would change the ABI
// of these helpers) for host loops that reduce in float: loads, stores, sums, dot products.
#pragma once
#include <cstring>

namespace uav::util {

constexpr int kFloatLanes = 4;
typedef float FloatLanes __attribute__((vector_size(kFloatLanes * sizeof(float))));

inline FloatLanes load_lanes(const float* p) {
  FloatLanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void store_lanes(float* p, FloatLanes v) {
  std::memcpy(p, &v, sizeof v);
}

inline float lane_sum(FloatLanes v) {
  return (v[0] + v[1]) + (v[2] + v[3]);
}

/// sum a[i] b[i] over n, a multiple of kFloatLanes (lane-wise partial sums, then lane_sum).
inline float dot_lanes(const float* a, const float* b, int n) {
  FloatLanes acc{};
  for (int i = 0; i < n; i += kFloatLanes) acc += load_lanes(a + i) * load_lanes(b + i);
  return lane_sum(acc);
}

}  // namespace uav::util
