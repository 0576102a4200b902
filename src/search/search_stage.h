/// @file search_stage.h
/// @brief Stage "search": the user's fixed cuts applied to the root, then the beam search
/// (with the grid partitions competing) and, on large models, the independent search, under the
/// part limit and the time limit.
#pragma once

#include <string>
#include <vector>

#include "beam_search.h"

namespace chopper {

/// --search-mode: run the independent sub-searches above kIndependentTheta printer volumes
/// (automatic), whenever the model takes more than kSplitTheta (always), or never (never).
enum class IndependentMode { automatic, always, never };

struct SearchRequest {
  std::string input;                 ///< for messages
  std::vector<FixedCut> fixed_cuts;  ///< --cut, INPUT's units
  double mm_per_unit = 1;
  double model_volume_mm3 = 0;  ///< bounds the parts from below (--max-parts)
  double time_limit_s = 0;      ///< for messages; the search stops at the deadline itself
  bool cut = true;              ///< the model will be cut: cast the fragility rays
  IndependentMode independent = IndependentMode::automatic;
};

/// Models whose root takes more printer volumes than this are also searched part by part
/// (independent_search.h) after a first stage that cuts them to at most kSplitTheta each.
constexpr double kIndependentTheta = 32;
constexpr double kSplitTheta = 8;

struct IndependentSummary {
  bool ran = false, chosen = false;
  int parts = 0;  ///< of its best tree at goal (0: none)
  int subproblems = 0, splits = 0, merged = 0;
  int islands = 0;  ///< pieces too far apart to share a part, searched apart (0: one piece)
  double score = 0, split_seconds = 0, sub_seconds = 0;
};

struct SearchOutcome {
  SearchResult
      found;  ///< best: the chosen tree (the beam's, a grid partition or the independent's)
  IndependentSummary independent;
  size_t fixed_cuts = 0;  ///< the first cuts of found.best
  std::vector<std::string> warnings;
};

/// Θ and the OBB diagonal of the whole model (eq. 2 and 7 normalise by them), from @p root.
void normalise_by_root(SearchContext& ctx, const BspTree& root, double model_diagonal);

/// @throws InputError when --max-parts cannot be met or a fixed cut misses the model;
/// TimeLimitReached when the deadline passes before any partition fits.
SearchOutcome run_search(SearchContext& ctx, const BspTree& root, const SearchRequest& request);

}  // namespace chopper
