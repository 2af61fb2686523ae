// Seeded value noise and the multi-scale surface texture built from it.
#include "synth/texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace uav::synth::detail {

namespace {

// A fixed shuffle of 0..511 (twice, so sums of two indices need no wrap): Perlin-style
// lattice hashing with two table lookups per corner.
struct Permutation {
  std::array<std::uint16_t, 1024> p;
  Permutation() {
    for (int i = 0; i < 512; ++i) p[std::size_t(i)] = std::uint16_t(i);
    std::uint32_t state = 0x2545F491u;
    for (int i = 511; i > 0; --i) {
      state = state * 1664525u + 1013904223u;
      std::swap(p[std::size_t(i)], p[std::size_t((state >> 8) % std::uint32_t(i + 1))]);
    }
    for (int i = 0; i < 512; ++i) p[std::size_t(i + 512)] = p[std::size_t(i)];
  }
};
const Permutation kPerm;

double fade(double t) {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

constexpr int kOctaves = 9;
constexpr double kLongest = 0.9;  // metres
constexpr double kGain = 0.8;     // amplitude ratio of successive octaves
// 1 / (sum of all octave amplitudes): fading octaves lowers the contrast, as averaging does.
const double kNorm = (1 - kGain) / (1 - std::pow(kGain, kOctaves));
// Per-octave rotation (cos, sin) so the lattices of successive octaves do not line up.
constexpr double kRot[kOctaves][2] = {{1.0, 0.0},        {0.8660, 0.5},     {0.5, 0.8660},
                                      {0.0, 1.0},        {-0.5, 0.8660},    {0.9659, -0.2588},
                                      {0.7071, -0.7071}, {0.2588, -0.9659}, {-0.7071, -0.7071}};

// tanh for the contrast curve: a Pade approximant, exact to 2% and saturating at |x| = 3.
double soft_clip(double x) {
  if (x > 3) return 1;
  if (x < -3) return -1;
  const double x2 = x * x;
  return x * (27 + x2) / (27 + 9 * x2);
}

}  // namespace

double value_noise(double u, double v, unsigned seed) {
  const double fu = std::floor(u), fv = std::floor(v);
  // The seed shifts the lattice; 511 values in [-1, 1].
  const auto x = unsigned(std::int64_t(fu) + seed) & 511u;
  const auto y = unsigned(std::int64_t(fv) + (seed >> 9) * 7u) & 511u;
  const double su = fade(u - fu), sv = fade(v - fv);
  const auto& p = kPerm.p;
  const unsigned px0 = p[x], px1 = p[x + 1];
  constexpr double kScale = 2.0 / 511.0;
  const double a = p[px0 + y] * kScale - 1, b = p[px1 + y] * kScale - 1;
  const double c = p[px0 + y + 1] * kScale - 1, d = p[px1 + y + 1] * kScale - 1;
  const double top = a + (b - a) * su, bottom = c + (d - c) * su;
  return top + (bottom - top) * sv;
}

double surface_albedo(double u, double v, unsigned seed, bool textured, double base,
                      double footprint_m, double scale) {
  // Stretching the texture by `scale` = shrinking the coordinates and the footprint (x / 1
  // is exact: scale 1 gives the unscaled texture bit for bit).
  u /= scale;
  v /= scale;
  footprint_m /= scale;
  double sum = 0, amplitude = 1, wavelength = kLongest;
  for (int k = 0; k < kOctaves; ++k, wavelength *= 0.5, amplitude *= kGain) {
    const double w = std::clamp((wavelength / footprint_m - 2.0) * 0.5, 0.0, 1.0);
    if (w <= 0) break;
    const double ru = kRot[k][0] * u - kRot[k][1] * v, rv = kRot[k][1] * u + kRot[k][0] * v;
    sum += w * amplitude *
           value_noise(ru / wavelength + 17.3 * k, rv / wavelength - 5.1 * k,
                       seed * 131u + unsigned(k));
  }
  const double n = sum * kNorm;  // roughly [-0.6, 0.6]
  const double a = textured ? base + 0.3 * soft_clip(3.0 * n) : base + 0.015 * n;
  return std::clamp(a, 0.02, 0.98);
}

}  // namespace uav::synth::detail
