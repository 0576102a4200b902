/// @file resolution.h
/// @brief The voxel size rule and the memory guard.
///
/// Rule: h = max(0.3 mm, min(longest model side / 400, smallest printer side / 150)): every
/// printer-sized part gets at least 150 voxels across, whatever the model's size (a 790 mm
/// shoe rack's 3 mm slats lost 0.7 % of their volume at the longest-side rule's 2 mm voxel);
/// then enlarged until the estimated level set
/// fits the memory budget. A user-given --voxel-size is kept as is, and refused when it would
/// not fit, with the size that would.
#pragma once

#include <cstddef>
#include <functional>

#include "vdb_ops/geometry.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct ResolutionParams {
  double requested_voxel = 0;   ///< mm; 0 = automatic
  double min_printer_side = 0;  ///< mm; 0 = no printer term in the rule
  double printer_diagonal = 0;  ///< mm: no part reaches farther (0 = unknown)
  double max_memory_bytes = 0;  ///< budget for the level set
  double exterior_band_voxels = 3;
  double interior_band_mm = 0;
};

struct Resolution {
  double voxel_size = 0;  ///< mm
  size_t estimated_voxels = 0;
  double estimated_bytes = 0;
};

/// The bytes the level sets of a run at output voxel h would take at once.
using MemoryEstimate = std::function<double(double h)>;

/// The estimate for one model-wide grid at h.
MemoryEstimate model_wide_estimate(double surface_area, const ResolutionParams& params);

/// The rule's voxel for a model of this box, before the memory guard (mm).
double automatic_voxel(const vdbops::Box3& box, const ResolutionParams& params);

/// @param surface_area  mm² of the input triangles (overestimates for overlapping shells)
/// @param estimate  what the run holds at a voxel (model_wide_estimate when empty)
/// @throws InputError when a requested voxel size does not fit the budget.
Resolution choose_resolution(const vdbops::Box3& box, double surface_area,
                             const ResolutionParams& params, const MemoryEstimate& estimate = {});

/// An upper bound on the area (mm²) of @p mesh within any box of side @p side: what one part's
/// own grid holds when no part is larger than that (the whole area for side 0).
double largest_area_within(const vdbops::TriangleMesh& mesh, double side);

/// Half the physical memory: the default --max-memory.
double default_memory_budget();

/// --max-memory, or the default when not given.
double memory_budget(const ResolutionParams& params);

}  // namespace chopper
