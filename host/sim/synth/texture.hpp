// Procedural surface textures for the synthetic renderer (internal): seeded multi-octave value
// noise in surface coordinates (metres), faded per octave by the pixel footprint so that a
// surface looks the same from both cameras of a stereo pair (no aliasing).
#pragma once

namespace uav::synth::detail {

/// Smooth value noise in [-1, 1] on a unit lattice (quintic interpolation of hashed corners).
double value_noise(double u, double v, unsigned seed);

/// Reflectance of a surface point with texture coordinates (u, v) in metres.
/// textured: base + multi-scale blobs (wavelengths scale x (0.9 m .. 3.5 mm)); else base +
/// faint noise. Octaves with a wavelength under 4 `footprint_m` (the pixel size on the
/// surface) fade out, none remain under 2. Clamped to [0.02, 0.98].
double surface_albedo(double u, double v, unsigned seed, bool textured, double base,
                      double footprint_m, double scale);

}  // namespace uav::synth::detail
