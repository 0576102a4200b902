/// @file beam_search.h
/// @brief Algorithm 1 of the paper: beam search over BSP trees. Each step replaces every tree
/// not at its goal by its best extensions (cutting its part with the largest Θ), keeps the b
/// best trees, and stops when every part of every tree fits the printer.
#pragma once

#include <vector>

#include "bsp_tree.h"
#include "search_context.h"

namespace chopper {

struct SearchStats {
  int steps = 0;
  int parts_enumerated = 0;          ///< parts whose candidates were enumerated (part_cuts)
  size_t candidates = 0;             ///< cut candidates with cheap terms
  size_t connector_evaluations = 0;  ///< connector feasibilities computed
  int trees_bounded = 0;  ///< extensions dropped: no tree they grow into beats the best grid
  // Wall seconds of the search's phases (where a slow search spends its time).
  double candidate_seconds = 0;   ///< part_cuts: every normal and offset of the parts cut
  double selection_seconds = 0;   ///< select_cuts: lazy connector terms, diversity
  double extension_seconds = 0;   ///< apply_cut: the new trees' parts
  double grid_seconds = 0;        ///< grid_partitions
  double guillotine_seconds = 0;  ///< guillotine_partitions
  /// Another search's counts and seconds added to these (a search made of several).
  SearchStats& operator+=(const SearchStats& o);
};

struct SearchResult {
  bool timed_out = false;  ///< stopped at the deadline; `best` is at goal only if a tree was
  BspTree best;
  std::vector<BspTree> beam;  ///< the final beam and the grid partitions, best first
  SearchStats stats;
  int beam_parts = 0;        ///< parts of the beam's best tree at goal (0: none reached it)
  int grid_parts = 0;        ///< parts of the best grid partition at goal (0: none reached it)
  int guillotine_parts = 0;  ///< parts of the best guillotine partition at goal (0: none)
};

/// The root tree: one part holding every sample.
BspTree root_tree(const SearchContext& ctx);

/// A cut the user fixes (`--cut`): a plane, and the leaf it cuts (its BSP node id), or every leaf
/// it crosses (node −1).
struct FixedCut {
  vdbops::Plane plane;
  int node = -1;
};

/// @p tree with its leaf @p node cut by @p plane; @p tree itself when there is no such leaf or
/// the plane does not split it.
BspTree with_cut_of_node(const SearchContext& ctx, BspTree tree, const vdbops::Plane& plane,
                         int node);

/// @p tree with every leaf that @p planes cross (samples on both sides) cut by it, in order: the
/// user's fixed cuts (`--cut`), which the search then continues from.
BspTree with_fixed_cuts(const SearchContext& ctx, BspTree tree,
                        const std::vector<vdbops::Plane>& planes);

/// How a beam search runs: the independent search's first stage stops where its parts are
/// small enough to be searched apart, without grid partitions and without its own progress.
struct BeamOptions {
  double split_theta = 0;   ///< > 0: a part of at most this Θ counts as done (is not cut further)
  bool grids = true;        ///< the grid partitions compete (and bound the beam)
  bool guillotines = true;  ///< so do the guillotine partitions (with grids)
  bool progress = true;     ///< report through SearchParams::progress
  int beam_width = 0;       ///< 0: SearchParams::beam_width
  bool steps = true;        ///< false: the grid and guillotine partitions alone, no beam
};

/// The best grid partition and the best guillotine partition of @p r's final trees (each
/// that it has): its trees are ranked, so the first of each.
std::vector<const BspTree*> best_grid_trees(const SearchResult& r);

/// A tree of the one part @p part (ids from @p next_id on), with its terms.
BspTree single_part_tree(const SearchContext& ctx, std::shared_ptr<const Part> part, int next_id);

/// Beam search from @p start (the root tree, or one with fixed cuts); the final beam competes
/// with the grid and guillotine partitions of @p start (grid_partition.h,
/// guillotine_partition.h) for `best`. A tree that cannot end better than the best of those
/// (final_score_bound) is not extended (its slot goes to the
/// next extension), so the beam can end with no tree at goal when a grid partition wins. Trees with
/// more than SearchParams::max_parts leaves are dropped; if none reaches the goal, `best` is not at
/// goal.
SearchResult beam_search(const SearchContext& ctx, const BspTree& start,
                         const BeamOptions& options = {});
inline SearchResult beam_search(const SearchContext& ctx) {
  return beam_search(ctx, root_tree(ctx));
}

/// Trees first at goal, then by score (fewer cuts on a tie): the order every search ranks by.
bool better_tree(const BspTree& a, const BspTree& b);

}  // namespace chopper
