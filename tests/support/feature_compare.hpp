// Comparing two feature sets (the same detector on two backends, or an image and its
// rotation): one-to-one pairing of keypoints and the largest differences of the pairs.
#pragma once
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "uav/keypoint.hpp"

namespace uav::testkit {

/// How two feature sets agree. Pairs: each keypoint of `a` with the nearest unpaired one of
/// `b` in the same octave within the position tolerance and with an angle within
/// `angle_tol` degrees of `a`'s angle + `angle_offset`.
struct FeatureAgreement {
  int paired = 0, only_a = 0, only_b = 0;
  double max_pos = 0;                      ///< largest position difference of a pair, pixels
  double max_response_rel = 0;             ///< largest |dr| / max(|r_a|, |r_b|)
  double max_size_rel = 0;                 ///< largest |ds| / s_a
  double max_angle = 0;                    ///< largest angle difference (after the offset), degrees
  double max_descriptor = 0;               ///< largest L2 distance of paired descriptors
  double mean_descriptor = 0;              ///< mean L2 distance of paired descriptors
  std::vector<std::pair<int, int>> pairs;  ///< (index in a, index in b)

  /// Keypoints without a partner, as a fraction of the larger set.
  double unpaired_fraction() const {
    const int n = std::max(paired + only_a, paired + only_b);
    return n == 0 ? 0.0 : double(std::max(only_a, only_b)) / n;
  }
  std::string summary() const {
    std::ostringstream s;
    s << "paired " << paired << ", only_a " << only_a << ", only_b " << only_b << ", max_pos "
      << max_pos << ", max_response_rel " << max_response_rel << ", max_size_rel " << max_size_rel
      << ", max_angle " << max_angle << ", descriptor max " << max_descriptor << " mean "
      << mean_descriptor;
    return s.str();
  }
};

inline double angle_difference(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180 ? 360 - d : d;
}

/// `map(x, y)` takes a's positions into b's frame (identity for backend parity).
template <class Map>
FeatureAgreement compare_features(const Features& a, const Features& b, double pos_tol,
                                  double angle_tol, double angle_offset, Map map) {
  FeatureAgreement r;
  std::vector<char> used(b.keypoints.size(), 0);
  double desc_sum = 0;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const Keypoint& ka = a.keypoints[i];
    float mx = 0, my = 0;
    map(ka.x, ka.y, mx, my);
    int best = -1;
    double best_d = pos_tol;
    for (std::size_t j = 0; j < b.keypoints.size(); ++j) {
      const Keypoint& kb = b.keypoints[j];
      if (used[j] || kb.octave != ka.octave) continue;
      const double d = std::hypot(double(kb.x) - mx, double(kb.y) - my);
      if (d > best_d) continue;
      if (angle_difference(ka.angle + angle_offset, kb.angle) > angle_tol) continue;
      best = int(j);
      best_d = d;
    }
    if (best < 0) {
      ++r.only_a;
      continue;
    }
    used[best] = 1;
    ++r.paired;
    r.pairs.push_back({int(i), best});
    const Keypoint& kb = b.keypoints[best];
    r.max_pos = std::max(r.max_pos, best_d);
    const double rs = std::max(std::fabs(double(ka.response)), std::fabs(double(kb.response)));
    if (rs > 0)
      r.max_response_rel =
          std::max(r.max_response_rel, std::fabs(double(ka.response) - kb.response) / rs);
    r.max_size_rel = std::max(r.max_size_rel, double(std::fabs(ka.size - kb.size) / ka.size));
    r.max_angle = std::max(r.max_angle, angle_difference(ka.angle + angle_offset, kb.angle));
    if (!a.descriptors.empty() && !b.descriptors.empty()) {
      const double dd = cv::norm(a.descriptors.row(int(i)), b.descriptors.row(best), cv::NORM_L2);
      r.max_descriptor = std::max(r.max_descriptor, dd);
      desc_sum += dd;
    }
  }
  r.only_b = int(b.keypoints.size()) - r.paired;
  r.mean_descriptor = r.paired ? desc_sum / r.paired : 0;
  return r;
}

/// Backend parity: same frame, same angles.
inline FeatureAgreement compare_features(const Features& a, const Features& b, double pos_tol,
                                         double angle_tol) {
  return compare_features(a, b, pos_tol, angle_tol, 0.0,
                          [](float x, float y, float& mx, float& my) { mx = x, my = y; });
}

}  // namespace uav::testkit
