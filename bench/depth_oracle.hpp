// The depth oracle of the rendered-scene evaluation: the obstacles a depth-only segmenter
// could at best extract from a view, from its exact depth and its ground labels.
#pragma once
#include <vector>

#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav::bench {

/// Relative depth step below which 4-neighbours belong to one part: |z1 - z2| < 0.04 min(z).
constexpr double kOracleDepthStep = 0.04;

/// One band of the oracle, as the pipeline reports a band: the view's pixels that are not
/// ground (by label) and nearer than band_m (0 < z < band_m), cut into depth-continuous
/// parts (4-neighbours within kOracleDepthStep); each part with at least min_area_px pixels
/// is an obstacle (bbox_px, area_px, min_distance_m = its nearest z, median_distance_m). No
/// depth-based segmenter separates what this joins or joins what it separates.
BandResult depth_oracle_band(const synth::SynthView& view, double band_m, double min_area_px);

}  // namespace uav::bench
