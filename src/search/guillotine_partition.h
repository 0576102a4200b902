/// @file guillotine_partition.h
/// @brief The fewest boxes a three-level guillotine cut can make: slabs across one world axis,
/// rows across the next inside each slab, cells along the last inside each row — every slab
/// and row placed by dynamic programming over the search grid's voxel faces (not on a fixed
/// lattice, and not greedily from each part's end as the grid partition does), the cells of a
/// row greedily (optimal in one dimension). A part's box is its material's own box (the same
/// samples, reach and clipping the search's part boxes use), so a slab ending in thin air or a
/// cap of surface takes what it holds, not a printer box. On models of dozens of printer boxes
/// this is where the part count's floor is; its trees compete in the final beam and split the
/// independent search's first stage.
#pragma once

#include <functional>
#include <vector>

#include "bsp_tree.h"
#include "search_context.h"

namespace chopper {

/// The guillotine partitions of @p start's one part (the best over the axis orders, best
/// first; empty when @p start has fixed cuts); a tree is at goal unless a part could not be
/// made to fit.
/// @p tick is called now and then (from any thread) while the programme runs: a progress bar's
/// clock.
std::vector<BspTree> guillotine_partitions(const SearchContext& ctx, const BspTree& start,
                                           const std::function<void()>& tick = {});

}  // namespace chopper
