// apply_map_variant: see map_variant.hpp.
#include "map_variant.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace uav::bench {

void apply_map_variant(const std::string& spec, GlobalMapParams& gp) {
  std::stringstream list(spec);
  for (std::string kv; std::getline(list, kv, ',');) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) throw std::runtime_error("map variant: '" + kv + "' is not k=v");
    const std::string k = kv.substr(0, eq), text = kv.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
      throw std::runtime_error("map variant: " + k + " = '" + text + "' is not a number");
    if (k == "thr")
      gp.occupied_threshold = v;
    else if (k == "pass")
      gp.max_pass_ratio = v;
    else if (k == "points")
      gp.min_hit_points = static_cast<int>(v);
    else if (k == "nshare")
      gp.min_neighbour_share = v;
    else if (k == "share")
      gp.min_measured_share = v;
    else if (k == "hit")
      gp.log_odds_hit = v;
    else if (k == "miss")
      gp.log_odds_miss = v;
    else if (k == "sigma")
      gp.max_sigma_m = v;
    else if (k == "tail_hold")
      gp.tail_holds = static_cast<int>(v);
    else if (k == "tail_hysteresis")
      gp.tail_hysteresis = v;
    else if (k == "tail_memory")
      gp.tail_memory = v;
    else if (k == "taper")
      gp.trust_taper = v;
    else
      throw std::runtime_error("map variant: unknown key " + k);
  }
}

}  // namespace uav::bench
