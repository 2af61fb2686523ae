// near_row, near_pixels: one loop over the points' arrays (vectorised in its SIMD clones; the same
// operations per pair as the scalar test).
#include "mono/near_rows.hpp"

#include "fallback/simd_clones.hpp"

namespace uav::mono {

namespace {

UAV_SIMD_CLONES void near_loop(const float* x, const float* y, const double* z, float xi, float yi,
                               double zi, double px2, double ratio1, int j0, int j1,
                               std::uint8_t* mask) {
  for (int j = j0; j < j1; ++j) {
    const float dx = xi - x[j], dy = yi - y[j];
    const float d2 = dx * dx + dy * dy;
    const double zj = z[j];
    const double hi = zi < zj ? zj : zi, lo = zj < zi ? zj : zi;  // std::max, std::min
    mask[j - j0] = std::uint8_t((double(d2) <= px2) & (hi <= lo * ratio1));
  }
}

UAV_SIMD_CLONES void pixels_loop(const float* x, const float* y, float xi, float yi, float r2,
                                 int n, std::uint8_t* mask) {
  for (int j = 0; j < n; ++j) {
    const float dx = x[j] - xi, dy = y[j] - yi;
    mask[j] = std::uint8_t(dx * dx + dy * dy <= r2);
  }
}

}  // namespace

void near_pixels(const float* x, const float* y, float xi, float yi, float r2, int n,
                 std::uint8_t* mask) {
  pixels_loop(x, y, xi, yi, r2, n, mask);
}

void near_row(const NearPoints& p, int i, int j0, int j1, std::uint8_t* mask) {
  near_loop(p.x.data(), p.y.data(), p.z.data(), p.x[std::size_t(i)], p.y[std::size_t(i)],
            p.z[std::size_t(i)], p.px2, p.ratio1, j0, j1, mask);
}

}  // namespace uav::mono
