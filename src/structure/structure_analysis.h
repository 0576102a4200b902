/// @file structure_analysis.h
/// @brief The structural part of the search (Section 3.2.3): the search grid's interior voxels
/// become the FEM model (coarsened 2× while over a voxel budget), the stress under self-weight
/// is solved once, and every interior sample gets the stress of its voxel. Also the per-cut
/// statistics the report gives.
#pragma once

#include <vector>

#include "fem/voxel_fem.h"
#include "src/input/material.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct StructureAnalysis {
  fem::FemResult fem;
  double fem_voxel = 0;  ///< mm (the search voxel, or a multiple of it)
  size_t fem_voxels = 0;
  std::vector<fem::Stress> per_sample;  ///< per SolidSamples::interior
  double load_p95 = 0;                  ///< 95th percentile of fem::utilisation over the samples
};

/// @param max_voxels  above this many interior voxels the FEM grid is coarsened by 2 per axis
StructureAnalysis analyse_structure(const vdbops::SolidSamples& samples, double search_voxel,
                                    const fem::FemSettings& settings,
                                    const MaterialPreset& material, size_t max_voxels);

struct CutStress {
  double tension_mean = 0, tension_p95 = 0, shear_mean = 0, shear_p95 = 0;  ///< MPa
  double safety_factor = 0;  ///< strength / 95th-percentile load (the weaker of the two)
  size_t samples = 0;
};

/// Stress statistics over the interior samples @p on_cut of one cut plane.
CutStress cut_stress(const std::vector<fem::Stress>& per_sample,
                     const std::vector<uint32_t>& on_cut, const vdbops::Vec3& normal,
                     const MaterialPreset& material);
/// The same statistics over stresses @p at_points of the plane.
CutStress cut_stress(const std::vector<fem::Stress>& at_points, const vdbops::Vec3& normal,
                     const MaterialPreset& material);

}  // namespace chopper
