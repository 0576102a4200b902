#include "independent_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include <tbb/parallel_for.h>

namespace chopper {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// @p tree with @p sub's cuts made again on it, sub's root being @p tree's leaf of the same id;
/// a cut of a part of Θ at most @p keep_theta is left out, and so is all below it.
BspTree replay(const SearchContext& ctx, BspTree tree, const BspTree& sub, int root_id,
               double keep_theta = 0) {
  std::map<int, int> id{{root_id, root_id}};  // sub's node id → tree's
  for (const Cut& c : sub.cuts) {
    auto it = id.find(c.parent);
    if (it == id.end()) continue;  // its parent was not made: the plane missed it
    if (keep_theta > 0) {
      const auto leaf = std::find_if(tree.leaves.begin(), tree.leaves.end(),
                                     [&](const auto& p) { return p->id == it->second; });
      if (leaf == tree.leaves.end() || (*leaf)->theta <= keep_theta) continue;
    }
    const size_t before = tree.cuts.size();
    tree = with_cut_of_node(ctx, std::move(tree), c.plane, it->second);
    if (tree.cuts.size() == before) continue;
    id[c.negative_child] = tree.cuts.back().negative_child;
    id[c.positive_child] = tree.cuts.back().positive_child;
  }
  return tree;
}

}  // namespace

IndependentSearch independent_search(
    const SearchContext& ctx, const BspTree& start, double split_theta, const BspTree* grid,
    const std::function<void(double, const std::string&)>& progress) {
  IndependentSearch out;
  auto t0 = std::chrono::steady_clock::now();
  BeamOptions split;
  split.split_theta = split_theta;
  split.grids = false;
  split.progress = false;
  const SearchResult first = beam_search(ctx, start, split);
  out.result.stats = first.stats;
  out.split_seconds = seconds_since(t0);
  // The best two splits (their parts are mostly shared: each part is searched once), and the
  // best grid partition's slabs and columns down to the same Θ: a split on the printer's pitch.
  std::vector<const BspTree*> splits;
  for (const BspTree& t : first.beam)
    if (splits.size() < 2) splits.push_back(&t);
  BspTree grid_split;
  if (grid && start.leaves.size() == 1) {
    grid_split = replay(ctx, start, *grid, start.leaves[0]->id, split_theta);
    splits.push_back(&grid_split);
  }
  std::vector<std::shared_ptr<const Part>> open;
  for (const BspTree* t : splits)
    for (const auto& p : t->leaves)
      if (!p->fits && std::find(open.begin(), open.end(), p) == open.end()) open.push_back(p);
  out.splits = int(splits.size());
  // Sub-trees number their nodes past every id of the splits: a sub-tree's root keeps its id.
  int next_id = 1;
  for (const BspTree* t : splits) next_id = std::max(next_id, t->next_id);
  out.subproblems = int(open.size());

  t0 = std::chrono::steady_clock::now();
  // Each part is ranked by the separable terms alone: f_util is a mean over all the parts and
  // f_symmetry a property of the whole, neither a sum over parts (inside a sub-problem the mean
  // of its few pieces would weigh far more than in the whole tree). The replay below scores
  // the whole, both included.
  SearchContext separable = ctx;
  separable.params.weights.util = 0;
  separable.params.weights.symmetry = 0;
  BeamOptions whole;
  whole.progress = false;
  std::vector<SearchResult> solved(open.size());
  std::vector<char> finished(open.size(), 0);
  std::mutex done_mutex;
  size_t done = 0;
  // Parts of the best split so far: its parts that fit, the parts its solved sub-problems came
  // to, and each open one's Θ (a lower bound: the printer volumes its box takes) for the rest.
  auto parts_note = [&] {
    size_t parts = 0;
    double estimate = 0;
    for (const auto& p : splits.front()->leaves) {
      const size_t k = size_t(std::find(open.begin(), open.end(), p) - open.begin());
      if (k == open.size()) {
        ++parts, ++estimate;
      } else if (finished[k]) {
        parts += solved[k].best.leaves.size();
        estimate += double(solved[k].best.leaves.size());
      } else {
        estimate += std::ceil(p->theta);
      }
    }
    return "parts " + std::to_string(parts) + " done of ~" + std::to_string(long(estimate));
  };
  tbb::parallel_for(size_t(0), open.size(), [&](size_t k) {
    SearchResult r = beam_search(separable, single_part_tree(separable, open[k], next_id), whole);
    std::lock_guard<std::mutex> lock(done_mutex);
    solved[k] = std::move(r);
    finished[k] = 1;
    ++done;
    if (progress) progress(double(done) / double(open.size()), parts_note());
  });
  out.sub_seconds = seconds_since(t0);
  for (const SearchResult& s : solved) {
    out.result.stats.steps += s.stats.steps;
    out.result.stats.parts_enumerated += s.stats.parts_enumerated;
    out.result.stats.candidates += s.stats.candidates;
    out.result.stats.connector_evaluations += s.stats.connector_evaluations;
    out.result.stats.trees_bounded += s.stats.trees_bounded;
    out.result.stats.candidate_seconds += s.stats.candidate_seconds;
    out.result.stats.selection_seconds += s.stats.selection_seconds;
    out.result.stats.extension_seconds += s.stats.extension_seconds;
    out.result.stats.grid_seconds += s.stats.grid_seconds;
    out.result.timed_out |= s.timed_out;
  }
  out.result.timed_out |= first.timed_out;

  for (const BspTree* t : splits) {
    BspTree combined = *t;
    for (size_t k = 0; k < open.size(); ++k)
      for (const auto& p : t->leaves)
        if (p == open[k]) combined = replay(ctx, std::move(combined), solved[k].best, p->id);
    out.result.beam.push_back(std::move(combined));
  }
  std::stable_sort(out.result.beam.begin(), out.result.beam.end(), better_tree);
  if (!out.result.beam.empty()) out.result.best = out.result.beam.front();
  if (out.result.best.at_goal()) out.result.beam_parts = int(out.result.best.leaves.size());
  return out;
}

}  // namespace chopper
