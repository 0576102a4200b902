/// @file level_set_stage.h
/// @brief Stage "level set": the model-wide signed level set (vdb_ops/mesh_to_sdf: meshToVolume
/// for closed meshes, winding numbers for everything else) and, with part grids, the source of
/// every part's own fine grid.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "grid_plan.h"
#include "model_input.h"
#include "vdb_ops/part_level_set.h"
#include "vdb_ops/sdf_grid.h"

namespace chopper {

struct ModelLevelSet {
  vdbops::SdfGrid sdf;                                           ///< at GridPlan::model_voxel
  std::shared_ptr<const vdbops::PartLevelSets> part_level_sets;  ///< null without part grids
  std::string method;                                            ///< MeshToSdfStats::method
};

/// @throws InputError when the model encloses no volume at the voxel.
ModelLevelSet build_level_set(const LoadedModel& model, const GridPlan& plan,
                              const std::function<void(double)>& progress);

}  // namespace chopper
