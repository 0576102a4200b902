#include "independent_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include <tbb/parallel_for.h>

namespace chopper {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// How one tree's cuts are made again on another.
struct Replay {
  int sub_root = 0;       ///< the node of the replayed tree its cuts start from
  int tree_node = 0;      ///< the leaf of the receiving tree that node is
  double keep_theta = 0;  ///< > 0: a cut of a part of Θ at most this is left out, and all below
  const std::set<size_t>* skip = nullptr;  ///< cuts (indices) left out, and all below them
  std::map<int, int>* ids = nullptr;       ///< out: replayed tree's node ids → receiving tree's
};

/// @p tree with @p sub's cuts made again on it, from r.sub_root at @p tree's leaf r.tree_node.
BspTree replay(const SearchContext& ctx, BspTree tree, const BspTree& sub, const Replay& r) {
  std::map<int, int> local, &id = r.ids ? *r.ids : local;  // sub's node id → tree's
  id[r.sub_root] = r.tree_node;
  const double keep_theta = r.keep_theta;
  for (size_t k = 0; k < sub.cuts.size(); ++k) {
    const Cut& c = sub.cuts[k];
    if (r.skip && r.skip->count(k)) continue;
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

/// @p tree with its leaf @p node cut, again and again, wherever its samples leave a gap along a
/// world axis wider than any part can span (the printer's diagonal, with a search voxel either
/// side for the samples' spacing): no part of any partition holds material from both sides, so
/// these cuts cost nothing and lose nothing.
BspTree island_cuts(const SearchContext& ctx, BspTree tree, int node) {
  const Part* part = nullptr;
  for (const auto& p : tree.leaves)
    if (p->id == node) part = p.get();
  if (!part || part->fits) return tree;
  const double h = ctx.grid.voxel_size();
  const double span = ctx.params.printer.diagonal() + 2 * h;
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = part->world_box.lo[axis];
    const size_t n = size_t(std::max(1.0, std::ceil((part->world_box.hi[axis] - lo) / h))) + 1;
    if (double(n) * h < span) continue;
    std::vector<char> occupied(n, 0);
    auto mark = [&](const vdbops::Vec3f& q) {
      occupied[std::min(n - 1, size_t(std::max(0.0, (q.d()[axis] - lo) / h)))] = 1;
    };
    for (uint32_t i : part->interior) mark(ctx.samples.interior[i]);
    for (uint32_t i : part->surface) mark(ctx.samples.surface.points[i]);
    // The widest empty run of cells, between occupied ones.
    size_t best_from = 0, best_len = 0, last = SIZE_MAX;
    for (size_t k = 0; k < n; ++k) {
      if (!occupied[k]) continue;
      if (last != SIZE_MAX && k - last - 1 > best_len)
        best_len = k - last - 1, best_from = last + 1;
      last = k;
    }
    if (double(best_len) * h < span) continue;
    vdbops::Vec3 normal(0, 0, 0);
    normal[axis] = 1;
    const vdbops::Plane plane{normal, lo + (double(best_from) + 0.5 * double(best_len)) * h};
    const size_t before = tree.cuts.size();
    tree = with_cut_of_node(ctx, std::move(tree), plane, node);
    if (tree.cuts.size() == before) continue;
    const Cut made = tree.cuts.back();
    tree = island_cuts(ctx, std::move(tree), made.negative_child);
    return island_cuts(ctx, std::move(tree), made.positive_child);
  }
  return tree;
}

/// The part-by-part search of @p islands (island_cuts of a one-part start): each open island
/// searched as a model of its own would be (its own grid and guillotine partitions, then its
/// own part-by-part search), the islands in parallel, their best trees made again on
/// @p islands.
IndependentSearch search_islands(const SearchContext& ctx, const BspTree& islands,
                                 double split_theta,
                                 const std::function<void(double, const std::string&)>& progress) {
  IndependentSearch out;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::shared_ptr<const Part>> open;
  double total_theta = 0;
  for (const auto& p : islands.leaves)
    if (!p->fits) open.push_back(p), total_theta += p->theta;
  std::vector<BspTree> best(open.size());
  std::vector<double> fraction(open.size(), 0);
  std::mutex progress_mutex;
  size_t done = 0;
  auto report = [&](size_t k, double f) {  // the islands' fractions weighed by their Θ
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    fraction[k] = f;
    double sum = 0;
    for (size_t i = 0; i < open.size(); ++i) sum += fraction[i] * open[i]->theta;
    progress(sum / total_theta,
             "islands " + std::to_string(done) + " done of " + std::to_string(open.size()));
  };
  tbb::parallel_for(size_t(0), open.size(), [&](size_t k) {
    const BspTree alone = single_part_tree(ctx, open[k], islands.next_id);
    BeamOptions grids_only;
    grids_only.steps = false;
    grids_only.progress = false;
    const SearchResult grids = beam_search(ctx, alone, grids_only);
    IndependentSearch inner =
        independent_search(ctx, alone, split_theta, best_grid_trees(grids),
                           [&](double f, const std::string&) { report(k, f); });
    best[k] = better_tree(grids.best, inner.result.best) ? grids.best : inner.result.best;
    {
      std::lock_guard<std::mutex> lock(progress_mutex);
      out.result.stats += grids.stats;
      out.result.stats += inner.result.stats;
      out.result.timed_out |= grids.timed_out || inner.result.timed_out;
      out.subproblems += inner.subproblems;
      out.splits += inner.splits;
      out.merged += inner.merged;
      ++done;
    }
    report(k, 1.0);
  });
  out.islands = int(islands.leaves.size());
  BspTree combined = islands;
  for (size_t k = 0; k < open.size(); ++k)
    combined = replay(ctx, std::move(combined), best[k], {open[k]->id, open[k]->id});
  out.result.beam.push_back(combined);
  out.result.best = std::move(combined);
  if (out.result.best.at_goal()) out.result.beam_parts = int(out.result.best.leaves.size());
  out.sub_seconds = seconds_since(t0);
  return out;
}

}  // namespace

IndependentSearch independent_search(
    const SearchContext& ctx, const BspTree& start, double split_theta,
    const std::vector<const BspTree*>& whole_trees,
    const std::function<void(double, const std::string&)>& progress) {
  if (start.leaves.size() == 1) {
    const BspTree islands = island_cuts(ctx, start, start.leaves[0]->id);
    if (islands.leaves.size() > 1) return search_islands(ctx, islands, split_theta, progress);
  }
  IndependentSearch out;
  auto t0 = std::chrono::steady_clock::now();
  // A model of ~1,000 parts: a first-stage beam to Θ ≤ split_theta takes hundreds of steps,
  // each dearer as the trees grow, and stalls (the 2.4 m sculpture: 329 parts after 328 steps,
  // one still of Θ 70). Above split_theta × kFirstStageParts the best grid or guillotine
  // partition's slabs and rows down to about kFirstStageParts parts, none of Θ over
  // kCoarseChunkTheta, are the one split, each of its parts searched by its own beam.
  double total_theta = 0;
  for (const auto& p : start.leaves) total_theta += p->fits ? 0.0 : p->theta;
  const double stage_theta = std::max(
      split_theta, std::min(total_theta / kFirstStageParts, kCoarseChunkTheta * split_theta));
  const BspTree* pitch = nullptr;
  for (const BspTree* t : whole_trees)
    if (t->at_goal() && (!pitch || better_tree(*t, *pitch))) pitch = t;
  const bool coarse = stage_theta > split_theta && pitch && start.leaves.size() == 1;
  SearchResult first;
  if (!coarse) {
    BeamOptions split;
    split.split_theta = split_theta;
    split.grids = false;
    split.progress = false;
    first = beam_search(ctx, start, split);
  }
  out.result.stats = first.stats;
  out.split_seconds = seconds_since(t0);
  // The best two splits (their parts are mostly shared: each part is searched once), and the
  // grid and guillotine partitions' slabs and rows down to the same Θ: splits on the
  // printer's pitch.
  std::vector<const BspTree*> splits;
  for (const BspTree& t : first.beam)
    if (splits.size() < 2) splits.push_back(&t);
  std::vector<BspTree> pitch_splits;
  pitch_splits.reserve(whole_trees.size());
  if (start.leaves.size() == 1) {
    const int root = start.leaves[0]->id;
    for (const BspTree* t : whole_trees)
      if (!coarse || t == pitch) {
        pitch_splits.push_back(replay(ctx, start, *t, {root, root, stage_theta}));
        splits.push_back(&pitch_splits.back());
      }
  }
  std::vector<std::shared_ptr<const Part>> open;
  for (const BspTree* t : splits)
    for (const auto& p : t->leaves)
      if (!p->fits && std::find(open.begin(), open.end(), p) == open.end()) open.push_back(p);
  out.splits = int(splits.size());
  // Sub-trees number their nodes past every id of the splits: a sub-tree's root keeps its id.
  int next_id = 1;
  for (const BspTree* t : splits) next_id = std::max(next_id, t->next_id);
  const size_t n_open = open.size();
  // A split can cut between two parts that would do better as one (a block two printer sides
  // and a bit wide beside another): the split's last cut between two open leaves is left out
  // and their union, a part of the split without that cut, is searched as one too.
  struct Merge {
    size_t split = 0, cut = 0;       ///< the split and its cut left out
    size_t a = 0, b = 0, whole = 0;  ///< the two leaves' sub-problems and the union's
  };
  std::vector<Merge> merges;
  if (start.leaves.size() == 1 && !coarse) {
    const int root = start.leaves[0]->id;
    for (size_t t = 0; t < splits.size(); ++t) {
      std::map<int, size_t> open_of;  // leaf id → sub-problem
      for (const auto& p : splits[t]->leaves) {
        const size_t k = size_t(std::find(open.begin(), open.end(), p) - open.begin());
        if (k < n_open) open_of[p->id] = k;
      }
      std::set<size_t> skip;
      std::vector<Merge> mine;
      for (size_t c = 0; c < splits[t]->cuts.size(); ++c) {
        const Cut& cut = splits[t]->cuts[c];
        const auto a = open_of.find(cut.negative_child), b = open_of.find(cut.positive_child);
        if (a == open_of.end() || b == open_of.end()) continue;
        skip.insert(c);
        mine.push_back({t, c, a->second, b->second, 0});
      }
      if (mine.empty()) continue;
      std::map<int, int> ids;
      const BspTree united = replay(ctx, start, *splits[t], {root, root, 0, &skip, &ids});
      for (Merge& m : mine) {
        const int id = ids.at(splits[t]->cuts[m.cut].parent);
        for (const auto& p : united.leaves)
          if (p->id == id && p->theta <= 2 * split_theta + 1) {
            m.whole = open.size();
            open.push_back(p);
            merges.push_back(m);
          }
      }
    }
  }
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
  // A sub-problem's guillotine partitions cost a second or two each (their lattice is as fine
  // as the whole model's) and came to the whole model's part count on igea: left out.
  whole.guillotines = false;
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
      const size_t k = size_t(std::find(open.begin(), open.begin() + n_open, p) - open.begin());
      if (k == n_open) {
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
    out.result.stats += s.stats;
    out.result.timed_out |= s.timed_out;
  }
  out.result.timed_out |= first.timed_out;

  for (const BspTree* t : splits) {
    BspTree combined = *t;
    for (size_t k = 0; k < n_open; ++k)
      for (const auto& p : t->leaves)
        if (p == open[k])
          combined = replay(ctx, std::move(combined), solved[k].best, {p->id, p->id});
    out.result.beam.push_back(std::move(combined));
  }
  // Each split again with the unions that took fewer parts than their two halves.
  auto parts = [&](size_t k) {
    return solved[k].best.at_goal() ? solved[k].best.leaves.size() : size_t(1) << 30;
  };
  for (size_t t = 0; t < splits.size(); ++t) {
    std::set<size_t> skip;
    std::vector<const Merge*> won;
    for (const Merge& m : merges)
      if (m.split == t && parts(m.whole) < parts(m.a) + parts(m.b)) {
        skip.insert(m.cut);
        won.push_back(&m);
      }
    if (won.empty()) continue;
    const int root = start.leaves[0]->id;
    std::map<int, int> ids;
    BspTree combined = replay(ctx, start, *splits[t], {root, root, 0, &skip, &ids});
    for (size_t k = 0; k < n_open; ++k)
      for (const auto& p : splits[t]->leaves)
        if (p == open[k] && ids.count(p->id))
          combined = replay(ctx, std::move(combined), solved[k].best, {p->id, ids.at(p->id)});
    for (const Merge* m : won) {
      const int id = ids.at(splits[t]->cuts[m->cut].parent);
      combined = replay(ctx, std::move(combined), solved[m->whole].best, {open[m->whole]->id, id});
    }
    ++out.merged;
    out.result.beam.push_back(std::move(combined));
  }
  std::stable_sort(out.result.beam.begin(), out.result.beam.end(), better_tree);
  if (!out.result.beam.empty()) out.result.best = out.result.beam.front();
  if (out.result.best.at_goal()) out.result.beam_parts = int(out.result.best.leaves.size());
  return out;
}

}  // namespace chopper
