// SgmParams from key=value words on an evaluation tool's command line (uav_eval_sgm,
// uav_eval_scenes): paths p1 p2 edge uniq lr ct cw ch median.
#pragma once
#include <string>

#include "uav/sgm_disparity.hpp"

namespace uav::bench {

/// Sets the field named by `key` (see above) to `value`; false for an unknown key.
bool set_sgm_key(SgmParams& p, const std::string& key, int value);

/// Applies "key=value" (one word); false when the key is unknown or the word has no '='.
bool apply_sgm_word(SgmParams& p, const std::string& word);

}  // namespace uav::bench
