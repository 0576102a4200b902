/// @file resolution.h
/// @brief The voxel size rule and the memory guard.
///
/// Rule: h = max(0.3 mm, longest model side / 400), then enlarged until the estimated level set
/// fits the memory budget. A user-given --voxel-size is kept as is, and refused when it would
/// not fit, with the size that would.
#pragma once

#include <cstddef>

#include "vdb_ops/geometry.h"

namespace chopper {

struct ResolutionParams {
  double requested_voxel = 0;     ///< mm; 0 = automatic
  double max_memory_bytes = 0;    ///< budget for the level set
  double exterior_band_voxels = 3;
  double interior_band_mm = 0;
};

struct Resolution {
  double voxel_size = 0;          ///< mm
  size_t estimated_voxels = 0;
  double estimated_bytes = 0;
};

/// @param surface_area  mm² of the input triangles (overestimates for overlapping shells)
/// @throws InputError when a requested voxel size does not fit the budget.
Resolution choose_resolution(const vdbops::Box3& box, double surface_area,
                             const ResolutionParams& params);

/// Half the physical memory: the default --max-memory.
double default_memory_budget();

}  // namespace chopper
