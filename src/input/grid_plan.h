/// @file grid_plan.h
/// @brief Which level sets the run builds, at which voxels (the rules of resolution.h applied
/// to the loaded model): one model-wide grid at the output voxel, or — for models far larger
/// than the printer whose parts can be rebuilt from the triangles — a coarse model-wide grid
/// for the search and a grid per part.
#pragma once

#include <string>

#include "model_input.h"
#include "resolution.h"

namespace chopper {

struct GridPlan {
  Resolution resolution;    ///< the output voxel
  double model_voxel = 0;   ///< the model-wide level set's voxel (coarser with part grids)
  bool part_grids = false;  ///< parts rebuilt from the triangles at their own voxel
  double model_interior_band_mm = 0;  ///< of the model-wide grid
  double part_interior_band_mm = 0;   ///< of each part's grid (and the model-wide one without
                                      ///< part grids): 3 voxels beyond a hollow part's wall
  double exterior_band_voxels = 3;
  std::string warning;  ///< what an open input's part grids cost in surface (empty: none)
};

/// @param interior_band_mm  --interior-band; @param hollow_wall  --hollow (0 = solid)
/// @throws InputError when the level set would not fit the memory budget, or a hollow wall is
/// thinner than the voxel.
GridPlan plan_grids(const LoadedModel& model, const ResolutionParams& params,
                    double interior_band_mm, double hollow_wall);

}  // namespace chopper
