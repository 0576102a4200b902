/// @file search_grid_stage.h
/// @brief Stage "search grid": the model resampled at the search voxel with its interior
/// filled, and its samples (surface and interior), which every objective reads.
#pragma once

#include <string>

#include "src/input/printer.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct SearchGrid {
  vdbops::SdfGrid grid;  ///< interior filled, with a flat copy for fast sampling
  vdbops::SolidSamples samples;
  double voxel = 0;  ///< mm
};

/// About @p search_voxels voxels along the model's longest side, at least 16 across the
/// printer's smallest side, never finer than the output voxel @p fine_voxel.
double search_voxel_size(const vdbops::Box3& model_box, double fine_voxel,
                         const PrinterBox& printer, double search_voxels);

/// @param shallow  keep distances only 3 voxels deep (a model that is not cut needs no more)
/// @throws InputError naming @p input when the model is thinner than the output voxel.
SearchGrid build_search_grid(const vdbops::SdfGrid& model, double voxel, double fine_voxel,
                             bool shallow, const std::string& input);

}  // namespace chopper
