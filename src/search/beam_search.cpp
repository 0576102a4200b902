#include "beam_search.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <set>

#include <tbb/parallel_for.h>

#include "cut_evaluation.h"
#include "grid_partition.h"
#include "guillotine_partition.h"
#include "src/stop_request.h"

namespace chopper {

BspTree single_part_tree(const SearchContext& ctx, std::shared_ptr<const Part> part, int next_id) {
  BspTree t;
  std::vector<PartSummary> parts{{part->theta, part->volume, part->last_seam}};
  t.leaves.push_back(std::move(part));
  t.next_id = next_id;
  t.terms.part = objective_part(parts, ctx.theta0);
  t.terms.util = objective_util(
      parts, ctx.params.printer.size.x * ctx.params.printer.size.y * ctx.params.printer.size.z);
  t.score = t.terms.total(ctx.params.weights);
  return t;
}

BspTree root_tree(const SearchContext& ctx) {
  std::vector<uint32_t> interior(ctx.samples.interior.size()),
      surface(ctx.samples.surface.points.size());
  std::iota(interior.begin(), interior.end(), 0u);
  std::iota(surface.begin(), surface.end(), 0u);
  std::shared_ptr<Part> whole = make_part(ctx, 0, {}, std::move(interior), std::move(surface), {});
  if (ctx.params.whole_fits) {
    whole->fits = true;
    whole->theta = 1;
  }
  return single_part_tree(ctx, std::move(whole), 1);
}

bool better_tree(const BspTree& a, const BspTree& b) {
  if (a.at_goal() != b.at_goal()) return a.at_goal();
  if (a.score != b.score) return a.score < b.score;
  return a.cuts.size() < b.cuts.size();
}

namespace {

bool by_score(const BspTree& a, const BspTree& b) {
  if (a.score != b.score) return a.score < b.score;
  return a.cuts.size() < b.cuts.size();
}

/// The part a step cuts: the largest not done (not fitting, and above @p split_theta).
const std::shared_ptr<const Part>& largest_part(const BspTree& t, double split_theta) {
  const std::shared_ptr<const Part>* best = nullptr;
  for (const auto& p : t.leaves) {
    if (p->fits || p->theta <= split_theta) continue;
    if (!best || p->theta > (*best)->theta ||
        (p->theta == (*best)->theta && p->volume > (*best)->volume))
      best = &p;
  }
  return *best;
}

/// The candidates of parts, and their connector feasibilities, for as long as a tree of the
/// beam holds the part: the trees share most of their parts, a part can wait several steps
/// before it is the largest, and all of this depends on the part alone.
class CandidateCache {
 public:
  struct Entry {
    std::shared_ptr<const Part> part;  // keeps the key's address from being reused
    std::vector<CutCandidate> candidates;
    FeasibilityMemo feasibility;
  };
  Entry& of(const SearchContext& ctx, const std::shared_ptr<const Part>& part, int& misses) {
    auto it = entries_.find(part.get());
    if (it == entries_.end()) {
      ++misses;
      Entry e{part, part_cuts(ctx, *part), {}};
      e.feasibility.resize(e.candidates.size());
      it = entries_.emplace(part.get(), std::move(e)).first;
    }
    return it->second;
  }
  /// Drops the parts no tree of @p beam holds any more.
  void keep_only(const std::vector<BspTree>& beam) {
    std::set<const Part*> held;
    for (const BspTree& t : beam)
      for (const auto& p : t.leaves) held.insert(p.get());
    for (auto it = entries_.begin(); it != entries_.end();)
      it = held.count(it->first) ? std::next(it) : entries_.erase(it);
  }

 private:
  std::map<const Part*, Entry> entries_;
};

/// Adds the seconds since its construction to @p total when it goes out of scope.
class PhaseTimer {
 public:
  explicit PhaseTimer(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  double& total_;
  std::chrono::steady_clock::time_point t0_;
};

/// A lower bound on the score of every tree at goal that @p t can grow into, for weights that
/// are all non-negative (−∞ otherwise: nothing is bounded). It never falls as a tree grows. Cutting
/// never removes a cut's terms and each leaf at goal has Θ = 1: f_part ≥ (leaves + 1) / Θ0 for a
/// tree not at goal; f_connector and f_fragility are maxima and f_structure a sum over its cuts;
/// f_seam is at least its cuts' sum over Θ0; f_util and f_symmetry are ≥ 0.
double final_score_bound(const SearchContext& ctx, const BspTree& t) {
  const Weights& w = ctx.params.weights;
  if (std::min({w.part, w.util, w.connector, w.fragility, w.seam, w.symmetry, w.structure}) < 0)
    return -1e300;
  double seams = 0;
  for (const Cut& c : t.cuts) seams += c.seam;
  const double theta0 = std::max(1.0, ctx.theta0);
  return w.part * double(t.leaves.size() + (t.at_goal() ? 0 : 1)) / theta0 +
         w.connector * t.terms.connector + w.fragility * t.terms.fragility +
         w.seam * seams / theta0 + w.structure * t.terms.structure;
}

}  // namespace

BspTree with_fixed_cuts(const SearchContext& ctx, BspTree tree,
                        const std::vector<vdbops::Plane>& planes) {
  for (const vdbops::Plane& plane : planes) {
    const std::vector<std::shared_ptr<const Part>> leaves = tree.leaves;
    for (const auto& leaf : leaves) {
      if (!plane_splits(ctx, *leaf, plane)) continue;
      tree = apply_cut(ctx, tree, *leaf, plane_candidate(ctx, *leaf, plane));
    }
  }
  return tree;
}

BspTree with_cut_of_node(const SearchContext& ctx, BspTree tree, const vdbops::Plane& plane,
                         int node) {
  for (const auto& leaf : tree.leaves)
    if (leaf->id == node && plane_splits(ctx, *leaf, plane)) {
      const std::shared_ptr<const Part> part = leaf;  // apply_cut replaces the leaf
      return apply_cut(ctx, tree, *part, plane_candidate(ctx, *part, plane));
    }
  return tree;
}

SearchStats& SearchStats::operator+=(const SearchStats& o) {
  steps += o.steps;
  parts_enumerated += o.parts_enumerated;
  candidates += o.candidates;
  connector_evaluations += o.connector_evaluations;
  trees_bounded += o.trees_bounded;
  candidate_seconds += o.candidate_seconds;
  selection_seconds += o.selection_seconds;
  extension_seconds += o.extension_seconds;
  grid_seconds += o.grid_seconds;
  guillotine_seconds += o.guillotine_seconds;
  return *this;
}

std::vector<const BspTree*> best_grid_trees(const SearchResult& r) {
  std::vector<const BspTree*> out;
  for (bool guillotine : {false, true})
    for (const BspTree& t : r.beam)
      if (guillotine ? t.guillotine : t.grid) {
        out.push_back(&t);
        break;
      }
  return out;
}

SearchResult beam_search(const SearchContext& ctx, const BspTree& start,
                         const BeamOptions& options) {
  SearchResult result;
  std::vector<BspTree> current{start};
  const size_t max_parts = ctx.params.max_parts > 0 ? size_t(ctx.params.max_parts) : SIZE_MAX;
  const size_t b =
      size_t(std::max(1, options.beam_width > 0 ? options.beam_width : ctx.params.beam_width));
  const double theta0 = std::max(1.0, ctx.theta0);
  // The grid partitions first: a tree of the beam that cannot end better than the best of them
  // is not grown further (neither it nor any tree it grows into could be chosen), and its slot
  // in the beam goes to the next extension. On models where the grid wins (a shoe rack of
  // boards, a big bust) that spares the beam's most expensive steps.
  std::vector<BspTree> grids, guillotines;
  if (options.grids) {
    {
      PhaseTimer timer(result.stats.grid_seconds);
      grids = grid_partitions(ctx, start);
    }
    PhaseTimer timer(result.stats.guillotine_seconds);
    double theta = 0;
    for (const auto& p : start.leaves) theta = std::max(theta, p->fits ? 0.0 : p->theta);
    if (options.guillotines && theta > ctx.params.guillotine_theta) {
      // Seconds on a large model, before the beam's first step: the bar's clock runs.
      const bool shown = options.progress && ctx.params.progress;
      if (shown && ctx.params.progress_note) ctx.params.progress_note("guillotine partitions");
      guillotines = guillotine_partitions(
          ctx, start, shown ? std::function<void()>([&] { ctx.params.progress(0); }) : nullptr);
      if (shown && ctx.params.progress_note) ctx.params.progress_note("");
    }
  }
  auto too_many = [&](const BspTree& g) { return g.leaves.size() > max_parts; };
  grids.erase(std::remove_if(grids.begin(), grids.end(), too_many), grids.end());
  guillotines.erase(std::remove_if(guillotines.begin(), guillotines.end(), too_many),
                    guillotines.end());
  double grid_best = 1e300;
  for (const auto* set : {&grids, &guillotines})
    for (const BspTree& g : *set)
      if (g.at_goal()) grid_best = std::min(grid_best, g.score);
  auto hopeless = [&](const BspTree& t) {
    return ctx.params.bound_by_grid && !t.at_goal() && final_score_bound(ctx, t) > grid_best;
  };
  auto done = [&](const BspTree& t) {
    for (const auto& p : t.leaves)
      if (!p->fits && p->theta > options.split_theta) return false;
    return true;
  };
  CandidateCache cache;
  while (options.steps && result.stats.steps < ctx.params.max_steps) {
    bool all_goal = true;
    for (const auto& t : current) all_goal &= done(t);
    if (all_goal) break;
    if (ctx.params.stop_at_deadline && past_deadline()) {
      result.timed_out = true;
      break;
    }
    ++result.stats.steps;
    std::vector<BspTree> next;
    const int bounded_before = result.stats.trees_bounded;
    // One job per chosen cut; the trees are extended after every tree's selection, all at once.
    struct Extension {
      const BspTree* tree;
      std::shared_ptr<const Part> part;
      CutCandidate cut;
    };
    std::vector<Extension> jobs;
    for (const BspTree& t : current) {
      if (done(t)) {
        next.push_back(t);
        continue;
      }
      const std::shared_ptr<const Part> largest = largest_part(t, options.split_theta);
      const Part& part = *largest;
      std::vector<CutCandidate> cands;
      CandidateCache::Entry* entry;
      {
        PhaseTimer timer(result.stats.candidate_seconds);
        entry = &cache.of(ctx, largest, result.stats.parts_enumerated);
        cands = with_tree_terms(ctx, t, part, entry->candidates);
      }
      result.stats.candidates += cands.size();
      std::vector<CutCandidate> chosen;
      {
        PhaseTimer timer(result.stats.selection_seconds);
        chosen = select_cuts(ctx, t, part, std::move(cands), &result.stats.connector_evaluations,
                             &entry->feasibility);
      }
      for (CutCandidate& c : chosen) jobs.push_back({&t, largest, std::move(c)});
    }
    std::vector<BspTree> extensions(jobs.size());
    {
      PhaseTimer timer(result.stats.extension_seconds);
      tbb::parallel_for(size_t(0), jobs.size(), [&](size_t k) {
        extensions[k] = apply_cut(ctx, *jobs[k].tree, *jobs[k].part, jobs[k].cut);
      });
    }
    std::stable_sort(extensions.begin(), extensions.end(), by_score);
    for (auto& e : extensions) {
      if (next.size() >= b) break;
      if (e.leaves.size() > max_parts) continue;
      if (hopeless(e)) {
        ++result.stats.trees_bounded;
        continue;
      }
      next.push_back(std::move(e));
    }
    if (next.empty()) {
      // No part could be cut at all, or every extension was bounded: then a grid partition
      // beats whatever the beam holds, and the beam ends empty.
      if (bounded_before < result.stats.trees_bounded) current.clear();
      break;
    }
    std::stable_sort(next.begin(), next.end(), by_score);
    current = std::move(next);
    cache.keep_only(current);
    if (ctx.params.progress && options.progress) {
      // Progress: the best tree's remaining Θ against the start.
      double remaining = 0;
      for (const auto& p : current.front().leaves) remaining += p->fits ? 0 : p->theta;
      ctx.params.progress(std::clamp(1.0 - remaining / (2 * theta0), 0.0, 0.99));
    }
  }
  auto best_at_goal = [](const std::vector<BspTree>& trees) {
    const BspTree* best = nullptr;
    for (const BspTree& t : trees)
      if (t.at_goal() && (!best || by_score(t, *best))) best = &t;
    return best ? int(best->leaves.size()) : 0;
  };
  if (!options.steps) current.clear();  // (the start tree: not a partition)
  result.beam_parts = best_at_goal(current);
  result.grid_parts = best_at_goal(grids);
  result.guillotine_parts = best_at_goal(guillotines);
  current.insert(current.end(), grids.begin(), grids.end());
  current.insert(current.end(), guillotines.begin(), guillotines.end());
  if (current.empty()) current.push_back(start);
  std::stable_sort(current.begin(), current.end(), better_tree);
  result.best = current.front();
  result.beam = current;
  return result;
}

}  // namespace chopper
