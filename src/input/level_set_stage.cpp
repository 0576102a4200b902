#include "level_set_stage.h"

#include "src/errors.h"
#include "vdb_ops/mesh_to_sdf.h"

namespace chopper {

ModelLevelSet build_level_set(const LoadedModel& model, const GridPlan& plan,
                              const std::function<void(double)>& progress) {
  vdbops::MeshToSdfParams mp;
  mp.voxel_size = plan.model_voxel;
  mp.exterior_band_voxels = plan.exterior_band_voxels;
  mp.interior_band_mm = plan.model_interior_band_mm;
  mp.winding_number_sign = !model.topology.closed();
  mp.progress = progress;
  vdbops::MeshToSdfStats stats;
  ModelLevelSet out;
  // An open input's parts are rebuilt from the surface its distances were taken to.
  vdbops::TriangleMesh surface;
  std::shared_ptr<const vdbops::WindingNumber> winding;
  const bool from_surface = plan.part_grids && mp.winding_number_sign;
  out.sdf = vdbops::mesh_to_sdf(model.mesh, mp, &stats, from_surface ? &surface : nullptr,
                                from_surface ? &winding : nullptr);
  out.method = stats.method;
  if (out.sdf.empty())
    throw InputError(model.path + ": the model encloses no volume at voxel size " +
                     std::to_string(plan.model_voxel) + " mm (too thin or flat)");
  if (from_surface)
    out.part_level_sets = vdbops::PartLevelSets::create_for_surface(std::move(surface), out.sdf,
                                                                    model.mesh, std::move(winding));
  else if (plan.part_grids)
    out.part_level_sets = vdbops::PartLevelSets::create(model.mesh, out.sdf);
  return out;
}

}  // namespace chopper
