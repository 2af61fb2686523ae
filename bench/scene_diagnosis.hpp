// Why the pipeline missed an obstacle that the depth oracle found: merged with a neighbour,
// split in pieces, cut short, removed as ground or dropped by the band mask's filtering; and
// what a box that matches no obstacle covers.
#pragma once
#include <string>
#include <vector>

#include "support/stereo_scoring.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav::bench {

enum class LossCause { Merged, Touching, Split, Partial, Ground, Small, Mask };
constexpr int kLossCauses = 7;
/// "merged", "touching", "split", "partial", "ground", "small", "mask".
const char* to_string(LossCause c);

/// One obstacle of a band lost by a pipeline run.
struct Loss {
  LossCause cause = LossCause::Mask;
  std::string text;         ///< what was lost and how, one line
  int detection = -1;       ///< Merged: the detection it was merged into
  std::vector<int> merged;  ///< Merged: it and the other truths that detection covers
};

/// The cause of losing `truth` (found by no detection of `band`): Merged when a detection
/// covers over half of its box and is over twice its size (or covers another truth too),
/// Touching when one of those other truths is the box touching its side; Split when two or
/// more detections each cover over 15 % of it; Partial when one covers part of it; else
/// Ground when over 30 % of its band pixels are in r.ground_mask, else Small when its whole
/// visible area at its median depth (area_px z^2 / (fx fy)) is under `min_area_m2` (the
/// pipeline's metric minimum, which the truths and the oracle do not have) and the view does
/// not cut it on two opposite sides, else Mask (no kept obstacle holds it: the band mask's
/// cleaning, the layer split or the sizes of its pieces). `scene` and `view` describe the
/// obstacle (kind, hanging, touching neighbour).
Loss diagnose_loss(const synth::SynthScene& scene, const synth::SynthView& view,
                   const StereoResult& r, std::size_t band,
                   const std::vector<testkit::BandTruth>& truths, std::size_t truth,
                   double min_area_m2);

/// What an unmatched detection of `band` covers: the share of its mask pixels on ground,
/// on each obstacle, on the wall (labels of `view`), one line.
std::string describe_false_box(const synth::SynthView& view, const BandResult& band,
                               std::size_t detection);

}  // namespace uav::bench
