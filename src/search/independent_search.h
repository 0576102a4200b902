/// @file independent_search.h
/// @brief The search at scale: the objective is nearly separable — f_part, f_seam,
/// f_connector, f_fragility and f_structure are sums or maxima over parts and cuts — so once a
/// beam has cut a large model into parts of a few printer volumes each, every such part is
/// searched on its own, with its own beam and its own grid partitions, the parts in parallel.
/// A beam of b per part is far wider than a beam of b whole trees for the same work. The
/// sub-trees are replayed onto the split, so the combined tree is scored as a whole (f_util
/// and f_symmetry included); it competes with the whole-tree beam and the grid partitions.
/// Pieces of a model too far apart to share a part (islands) are searched apart first.
#pragma once

#include "beam_search.h"

namespace chopper {

/// Above split_theta × this, the first stage is the best grid or guillotine partition cut
/// back to about this many parts (each of Θ at most the model's / this), each searched by its
/// own beam. (Parts of Θ ≤ 128 instead, searched each part by part: the 2.4 m sculpture
/// 269 → 268 parts for 31 → 718 s of search.)
constexpr double kFirstStageParts = 64;
/// ... but none of Θ over this × split_theta, so that each is one beam's work (a 3.6 m
/// sculpture's parts of Θ ≤ 41, those over 32 searched part by part in turn: 744 parts for
/// 1,246 s of search; of Θ ≤ 32: 747 parts for 127 s).
constexpr double kCoarseChunkTheta = 4;

struct IndependentSearch {
  SearchResult result;  ///< best: the best combined tree (not at goal if none reached it)
  int subproblems = 0;  ///< parts searched on their own
  int splits = 0;       ///< first-stage trees combined
  int merged = 0;       ///< of them, combined again with unions of sibling parts searched whole
  int islands = 0;      ///< pieces too far apart to share a part, each searched as a model (≥ 2)
  double split_seconds = 0, sub_seconds = 0;
};

/// @param split_theta  the first stage cuts until every part has Θ at most this
/// @param whole_trees  the best grid and guillotine partitions of @p start (the whole search
///                     made them), whose cuts down to split_theta are splits too
/// @param progress  called with the fraction of sub-problems done and a note of the parts done
///                  and estimated (from one thread at a time)
IndependentSearch independent_search(
    const SearchContext& ctx, const BspTree& start, double split_theta,
    const std::vector<const BspTree*>& whole_trees = {},
    const std::function<void(double, const std::string&)>& progress = {});

}  // namespace chopper
