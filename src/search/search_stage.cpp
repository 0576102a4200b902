#include "search_stage.h"

#include <cmath>
#include <cstdio>

#include "cut_evaluation.h"
#include "independent_search.h"
#include "src/errors.h"
#include "src/stop_request.h"

namespace chopper {

void normalise_by_root(SearchContext& ctx, const BspTree& root, double model_diagonal) {
  const Part& whole = *root.leaves[0];
  ctx.theta0 = whole.theta;
  ctx.d0 = whole.obb.size().x == 0 ? model_diagonal : vdbops::norm(whole.obb.size());
}

SearchOutcome run_search(SearchContext& ctx, const BspTree& root, const SearchRequest& r) {
  const PrinterBox& printer = ctx.params.printer;
  const int max_parts = ctx.params.max_parts;
  if (max_parts > 0) {
    const double bound =
        std::ceil(r.model_volume_mm3 / (printer.size.x * printer.size.y * printer.size.z));
    if (bound > max_parts)
      throw InputError(r.input + ": no partition into at most " + std::to_string(max_parts) +
                       " parts exists: the model's volume alone fills " +
                       std::to_string(int64_t(bound)) + " printer volumes");
  }
  // The user's fixed cuts, in INPUT's units: n·x = D scales to n·x = D × mm_per_unit.
  BspTree start = root;
  for (const FixedCut& cut : r.fixed_cuts) {
    const vdbops::Plane& p = cut.plane;
    const vdbops::Plane mm{p.normal, p.offset * r.mm_per_unit};
    const size_t before = start.cuts.size();
    start = cut.node < 0 ? with_fixed_cuts(ctx, std::move(start), {mm})
                         : with_cut_of_node(ctx, std::move(start), mm, cut.node);
    if (start.cuts.size() == before) {
      char text[200];
      if (cut.node < 0)
        std::snprintf(text, sizeof text, "--cut %g,%g,%g,%g: the plane does not cross ", p.normal.x,
                      p.normal.y, p.normal.z, p.offset);
      else
        std::snprintf(text, sizeof text,
                      "--cut %g,%g,%g,%g@%d: no part %d that the plane splits in ", p.normal.x,
                      p.normal.y, p.normal.z, p.offset, cut.node, cut.node);
      throw InputError(text + r.input);
    }
  }
  SearchOutcome out;
  out.fixed_cuts = start.cuts.size();
  // From here the run finishes what it found: the search itself stops at the deadline.
  suspend_deadline();
  if (r.cut) ctx.fragility_rays = cast_fragility_rays(ctx);
  double theta = 0;
  for (const auto& p : start.leaves) theta = std::max(theta, p->fits ? 0.0 : p->theta);
  const bool independent = r.independent == IndependentMode::always  ? theta > kSplitTheta
                           : r.independent == IndependentMode::never ? false
                                                                     : theta > kIndependentTheta;
  const std::function<void(double)> progress = ctx.params.progress;
  // Above kIndependentTheta printer volumes the whole-tree beam never won against the search
  // part by part (sculptures of 0.9-1.8 m, a 1 m bust: its trees had 5-30 % more parts or did
  // not reach the goal), and its cost per step grows with the tree (a 3.6 m sculpture: minutes
  // for a tree that cannot reach ~1,000 parts in max_steps): only its grid and guillotine
  // partitions are made there, which compete and give the part-by-part search its pitch splits.
  BeamOptions whole;
  whole.steps = !independent || theta <= kIndependentTheta;
  // With both searches the bar's first half is the whole-tree beam's, the rest the parts'.
  const double first_half = whole.steps ? 0.5 : 0.05;
  if (independent && progress) ctx.params.progress = [&](double f) { progress(first_half * f); };
  out.found = beam_search(ctx, start, whole);
  ctx.params.progress = progress;
  if (independent) {
    const IndependentSearch ind =
        independent_search(ctx, start, kSplitTheta, best_grid_trees(out.found),
                           [&](double f, const std::string& note) {
                             if (ctx.params.progress_note) ctx.params.progress_note(note);
                             if (progress) progress(first_half + (0.99 - first_half) * f);
                           });
    IndependentSummary& s = out.independent;
    s.ran = true;
    s.parts = ind.result.beam_parts;
    s.subproblems = ind.subproblems;
    s.splits = ind.splits;
    s.merged = ind.merged;
    s.islands = ind.islands;
    s.score = ind.result.best.score;
    s.split_seconds = ind.split_seconds;
    s.sub_seconds = ind.sub_seconds;
    s.chosen = !ind.result.beam.empty() && better_tree(ind.result.best, out.found.best);
    SearchResult& found = out.found;
    found.timed_out |= ind.result.timed_out;
    found.stats += ind.result.stats;  // the report's counts cover both searches
    // It joins the final trees: first when it wins, else right after the winner.
    found.beam.insert(found.beam.begin() + (s.chosen ? 0 : std::min<size_t>(1, found.beam.size())),
                      ind.result.best);
    if (s.chosen) found.best = ind.result.best;
  }
  const SearchResult& found = out.found;
  char text[200];
  if (found.timed_out) {
    if (!found.best.at_goal()) {
      std::snprintf(
          text, sizeof text,
          "time limit of %g s reached in the search (after %d steps) before any partition "
          "fit the printer; nothing written",
          r.time_limit_s, found.stats.steps);
      throw TimeLimitReached(text);
    }
    std::snprintf(
        text, sizeof text,
        "time limit of %g s: the search stopped after %d steps; writing the best finished "
        "partition so far",
        r.time_limit_s, found.stats.steps);
    out.warnings.push_back(text);
  }
  if (!found.best.at_goal()) {
    if (max_parts > 0)
      throw InputError(r.input + ": no partition into at most " + std::to_string(max_parts) +
                       (max_parts == 1 ? " part" : " parts") + " found (raise --max-parts)");
    out.warnings.push_back("the search stopped before every part fit the printer");
  }
  return out;
}

}  // namespace chopper
