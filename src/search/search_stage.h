/// @file search_stage.h
/// @brief Stage "search": the user's fixed cuts applied to the root, then the beam search
/// (with the grid partitions competing) under the part limit and the time limit.
#pragma once

#include <string>
#include <vector>

#include "beam_search.h"

namespace chopper {

struct SearchRequest {
  std::string input;                 ///< for messages
  std::vector<FixedCut> fixed_cuts;  ///< --cut, INPUT's units
  double mm_per_unit = 1;
  double model_volume_mm3 = 0;  ///< bounds the parts from below (--max-parts)
  double time_limit_s = 0;      ///< for messages; the search stops at the deadline itself
  bool cut = true;              ///< the model will be cut: cast the fragility rays
};

struct SearchOutcome {
  SearchResult found;
  size_t fixed_cuts = 0;  ///< the first cuts of found.best
  std::vector<std::string> warnings;
};

/// Θ and the OBB diagonal of the whole model (eq. 2 and 7 normalise by them), from @p root.
void normalise_by_root(SearchContext& ctx, const BspTree& root, double model_diagonal);

/// @throws InputError when --max-parts cannot be met or a fixed cut misses the model;
/// TimeLimitReached when the deadline passes before any partition fits.
SearchOutcome run_search(SearchContext& ctx, const BspTree& root, const SearchRequest& request);

}  // namespace chopper
