#include "sgm_keys.hpp"

#include <cstdlib>

namespace uav::bench {

bool set_sgm_key(SgmParams& p, const std::string& key, int value) {
  if (key == "median") {
    p.median = value != 0;
    return true;
  }
  int* field = key == "paths"   ? &p.paths
               : key == "p1"    ? &p.p1
               : key == "p2"    ? &p.p2
               : key == "edge"  ? &p.p2_edge
               : key == "floor" ? &p.p2_edge_floor
               : key == "uniq"  ? &p.uniqueness_ratio
               : key == "lr"    ? &p.lr_max_diff
               : key == "ct"    ? &p.census_threshold
               : key == "cw"    ? &p.census_width
               : key == "ch"    ? &p.census_height
                                : nullptr;
  if (!field) return false;
  *field = value;
  return true;
}

bool apply_sgm_word(SgmParams& p, const std::string& word) {
  const auto eq = word.find('=');
  if (eq == std::string::npos) return false;
  return set_sgm_key(p, word.substr(0, eq), std::atoi(word.c_str() + eq + 1));
}

}  // namespace uav::bench
