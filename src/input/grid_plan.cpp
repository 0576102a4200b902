#include "grid_plan.h"

#include <algorithm>
#include <cstdio>

#include "src/errors.h"
#include "vdb_ops/part_level_set.h"

namespace chopper {

GridPlan plan_grids(const LoadedModel& model, const ResolutionParams& params,
                    double interior_band_mm, double hollow_wall) {
  GridPlan g;
  g.resolution = choose_resolution(model.box, vdbops::surface_area(model.mesh), params);
  const double h = g.resolution.voxel_size;
  // Two resolutions for models far larger than the printer whose parts can be rebuilt from the
  // triangles (closed, oriented input): the model-wide grid serves the search and needs no more
  // than 400 voxels along the model; each part is rebuilt at its own voxel. Everything else is
  // clipped from one grid at the output voxel (where that grid is no finer than the search
  // needs, it is the cheaper path: no second pass over the triangles per part).
  const double coarse_voxel = std::max(h, model.box.max_side() / 400.0);
  g.part_grids = vdbops::PartLevelSets::signable(model.topology) && coarse_voxel > h;
  g.model_voxel = g.part_grids ? coarse_voxel : h;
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
