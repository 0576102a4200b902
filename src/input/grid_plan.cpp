#include "grid_plan.h"

#include <algorithm>
#include <cstdio>

#include <tbb/task_arena.h>

#include "src/errors.h"
#include "vdb_ops/part_level_set.h"

namespace chopper {

GridPlan plan_grids(const LoadedModel& model, const ResolutionParams& params,
                    double interior_band_mm, double hollow_wall) {
  GridPlan g;
  // Two resolutions for models far larger than the printer whose parts can be rebuilt from the
  // triangles (closed, oriented input): the model-wide grid serves the search and needs no more
  // than 400 voxels along the model; each part is rebuilt at its own voxel. Everything else is
  // clipped from one grid at the output voxel (where that grid is no finer than the search
  // needs, it is the cheaper path: no second pass over the triangles per part).
  // An open input's parts are rebuilt from the surface its winding-number level set was
  // redistanced to (a closed one that is not oriented has none), signed by the input's winding
  // number beside rims and overlapping sheets, for a --voxel-size finer than the automatic one
  // or than one model-wide grid could hold. They lose what that surface leaves out: features
  // thinner than two of the model grid's voxels. That grid is made at the automatic voxel
  // (coarser where the budget needs it beside the parts): at 0.4 mm with a 0.94 mm model grid,
  // against one 0.4 mm grid, the same input → parts p95 on a face and a tower scan, 0.019
  // against 0.020 mm on a range scan, 10-35 % less memory, equal time or less. An automatic
  // voxel is enlarged instead, as before.
  const double coarsest = model.box.max_side() / 400.0;
  const double automatic = automatic_voxel(model.box, params);
  const bool signable = vdbops::PartLevelSets::signable(model.topology);
  const bool open = !model.topology.closed();
  const double area = vdbops::surface_area(model.mesh);
  const MemoryEstimate model_wide = model_wide_estimate(area, params);
  const double budget = memory_budget(params);
  auto part_grids_at = [&](double h) {
    if (!(std::max(h, coarsest) > h)) return false;
    return signable ||
           (open && params.requested_voxel > 0 && (h < automatic || model_wide(h) > budget));
  };
  // The memory guard covers what is held at once: one grid for the model, or the coarse one
  // and a grid per part being built (no part holds more surface than a box of the printer's
  // diagonal does); for an open input also the winding number its parts are signed by (corners
  // and a tree of moments: about 125 bytes a triangle).
  const double part_area = std::min(area, largest_area_within(model.mesh, params.printer_diagonal));
  const double workers = tbb::this_task_arena::max_concurrency();
  const double winding_bytes = signable ? 0 : 125.0 * double(model.mesh.triangles.size());
  auto parts_at_once = [&](double h) {
    return workers * model_wide_estimate(part_area, params)(h) + winding_bytes;
  };
  // The model-wide grid of part grids: a closed input's serves the search only; an open input's
  // parts are rebuilt from the surface along its crossing, so it is the automatic voxel, or the
  // finest the budget leaves room for beside the parts when that is coarser (and no coarser
  // than the closed input's).
  auto model_voxel_at = [&](double h) {
    const double coarse = std::max(h, coarsest);
    if (signable) return coarse;
    const double room = budget - parts_at_once(h);
    double c = 1.1 * h;
    while (c < coarse && model_wide(c) > room) c *= 1.1;
    return std::min(std::max(c, automatic), coarse);
  };
  // (A closed input's part grids are never held to more than one grid at h: with many workers
  // the bound, which overestimates a part several times, could refuse what always ran.)
  const MemoryEstimate at_once = [&](double h) {
    if (!part_grids_at(h)) return model_wide(h);
    const double parts = model_wide(model_voxel_at(h)) + parts_at_once(h);
    return signable ? std::min(parts, model_wide(h)) : parts;
  };
  g.resolution = choose_resolution(model.box, area, params, at_once);
  const double h = g.resolution.voxel_size;
  g.part_grids = part_grids_at(h);
  g.model_voxel = g.part_grids ? model_voxel_at(h) : h;
  if (g.part_grids && !signable) {
    char over[160] = "";
    if (model_wide(h) > budget)
      std::snprintf(over, sizeof over,
                    " (one level set of it would need %.2g GB, over the --max-memory budget)",
                    model_wide(h) / 1e9);
    char text[400];
    std::snprintf(text, sizeof text,
                  "--voxel-size %g: the parts of this open input are rebuilt one at a time%s "
                  "from the surface of a %.3g mm model-wide grid; features of it thinner than "
                  "%.2g mm are lost",
                  h, over, g.model_voxel, 2 * g.model_voxel);
    g.warning = text;
  }
  g.exterior_band_voxels = params.exterior_band_voxels;
  if (hollow_wall > 0 && hollow_wall < h) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "--hollow %g mm is thinner than the voxel (%.3g mm); give a thicker wall or a "
                  "smaller --voxel-size",
                  hollow_wall, h);
    throw InputError(text);
  }
  g.part_interior_band_mm = std::max(interior_band_mm, hollow_wall > 0 ? hollow_wall + 3 * h : 0);
  g.model_interior_band_mm = g.part_grids ? 0 : g.part_interior_band_mm;
  return g;
}

}  // namespace chopper
