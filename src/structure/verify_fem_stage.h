/// @file verify_fem_stage.h
/// @brief Stage "verify fem" (--verify-fem, with --up): the voxel FEM checked against TetGen.
/// The model's closed surface, remeshed coarsely from its level set, is tetrahedralised; the
/// same self-weight problem (material, gravity, support rule) is solved on quadratic
/// tetrahedra, and on every cut the tension and shear are taken at the very points where the
/// voxel FEM's are (the search-grid samples on the cut), for a like-for-like comparison.
#pragma once

#include <string>
#include <vector>

#include "fem/tet_fem.h"
#include "src/search/bsp_tree.h"
#include "structure_analysis.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct VerifyFemParams {
  size_t target_tets = 1000;  ///< TetGen's volume bound: model volume / this (the mesh has ~6x)
  size_t max_surface_triangles = 4000;  ///< the surface is remeshed coarser until under this
};

struct CutCheck {
  CutStress voxel, tet;  ///< at the same points of the cut (those inside the tetrahedra)
  size_t points = 0;     ///< cut samples compared
};

struct FemVerification {
  bool ran = false;
  std::string error;         ///< why TetGen or the solve failed (then no cut is compared)
  double surface_voxel = 0;  ///< mm, the level set's remeshing voxel
  size_t surface_triangles = 0;
  fem::TetFemStats stats;
  double seconds = 0;          ///< meshing, TetGen, solve and comparison
  std::vector<CutCheck> cuts;  ///< one per cut of the tree
  std::vector<std::string> warnings;
};

/// @param on_cuts  per cut, the interior samples the voxel statistics were taken over
///                 (CutStresses::on_cut)
FemVerification verify_fem(const vdbops::SdfGrid& model, const vdbops::SolidSamples& samples,
                           const BspTree& tree, const std::vector<std::vector<uint32_t>>& on_cuts,
                           const StructureAnalysis& voxel, const fem::FemSettings& settings,
                           const MaterialPreset& material, const VerifyFemParams& params = {});

}  // namespace chopper
