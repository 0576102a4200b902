/// @file grid_partition.h
/// @brief The partition a user would cut by hand, done well: slabs cut along the world axes from
/// each part's own end, one printer side thick or the part split evenly into as many slabs as
/// it needs (no sliver slab at the far end), until every part fits. The beam search's
/// greedy steps can lose to it on models of dozens of printer boxes (a wedge here, two blobs
/// to separate there, each a part more), so its trees join the final beam and the objective
/// chooses.
#pragma once

#include <vector>

#include "bsp_tree.h"
#include "search_context.h"

namespace chopper {

/// Grid and guillotine cuts stop this far short of a printer side, for the rounding of the
/// files (mm).
constexpr double kPrinterShort = 0.05;

/// The grid partitions of @p start (one per printer orientation that tiles the model's box in
/// the fewest printer boxes), each at goal unless some part could not be cut.
std::vector<BspTree> grid_partitions(const SearchContext& ctx, const BspTree& start);

}  // namespace chopper
