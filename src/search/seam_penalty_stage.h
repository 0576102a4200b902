/// @file seam_penalty_stage.h
/// @brief Stage "seam penalty": per surface sample, how much a seam there costs (eq. 8) — one
/// minus the ambient occlusion, so seams run where the surface is hidden — with the user's
/// avoid / prefer regions and paint applied.
#pragma once

#include <string>
#include <vector>

#include "search_grid_stage.h"
#include "src/input/guidance.h"

namespace chopper {

struct SeamPenalty {
  std::vector<float> penalty;  ///< per surface sample
  GuidanceCounts guidance;     ///< samples the regions and paint changed
  std::vector<std::string> warnings;
};

/// @param cut  the model will be cut (else the occlusion is not computed: the penalty is 1)
/// @param occlusion_reach  mm the occlusion rays look (a tenth of the model's diagonal)
SeamPenalty seam_penalty(const SearchGrid& grid, const SeamGuidance& guidance, bool cut,
                         double occlusion_reach);

}  // namespace chopper
