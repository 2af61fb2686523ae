// The merge's clustering test "near in the image and in relative depth" for one point against
// a run of others at once: the clusters' pair loops run it over all pairs of outline points.
#pragma once
#include <cstdint>
#include <vector>

namespace uav::mono {

/// Points as arrays: pixel x, y (float, as MonoPoint::pixel) and depth z.
struct NearPoints {
  std::vector<float> x, y;
  std::vector<double> z;
  double px2 = 0;     ///< squared pixel distance limit
  double ratio1 = 1;  ///< 1 + the relative depth limit
};

/// mask[j - j0] = 1 for j in [j0, j1) where points i and j are near: the float d = pixel_i -
/// pixel_j has d.x d.x + d.y d.y (in float) <= px2, and max(z_i, z_j) <= min(z_i, z_j) ratio1;
/// 0 elsewhere.
void near_row(const NearPoints& p, int i, int j0, int j1, std::uint8_t* mask);

/// mask[j] = 1 for j in [0, n) where the float d = (x[j] - xi, y[j] - yi) has d.x d.x + d.y d.y
/// (in float) <= r2 (the pixel test alone); 0 elsewhere.
void near_pixels(const float* x, const float* y, float xi, float yi, float r2, int n,
                 std::uint8_t* mask);

}  // namespace uav::mono
