#include "search_stage.h"

#include <cmath>
#include <cstdio>

#include "cut_evaluation.h"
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
  out.found = beam_search(ctx, start);
  const SearchResult& found = out.found;
  char text[200];
  if (found.timed_out) {
    if (!found.best.at_goal()) {
      std::snprintf(text, sizeof text,
                    "time limit of %g s reached in the search (step %d) before any partition "
                    "fit the printer; nothing written",
                    r.time_limit_s, found.stats.steps);
      throw TimeLimitReached(text);
    }
    std::snprintf(text, sizeof text,
                  "time limit of %g s: the search stopped at step %d; writing the best finished "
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
