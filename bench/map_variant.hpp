// Map parameter variants for the map evaluation tools: "k=v,k=v" applied to GlobalMapParams.
#pragma once
#include <string>

#include "uav/global_map.hpp"

namespace uav::bench {

/// Applies `spec` ("k=v,k=v"; "" changes nothing) to `gp`. Keys: thr (occupied_threshold), pass
/// (max_pass_ratio), points (min_hit_points), nshare (min_neighbour_share), share
/// (min_measured_share), hit, miss (log_odds_hit, log_odds_miss), sigma (max_sigma_m), taper
/// (trust_taper), tail_hold (tail_holds: 0, 1, 2). Throws
/// std::runtime_error naming an unknown key or a value that is not a number.
void apply_map_variant(const std::string& spec, GlobalMapParams& gp);

}  // namespace uav::bench
