/// @file structure_stage.h
/// @brief Stage "structure" (with --up): the FEM under self-weight on the search grid, handed
/// to the search as eq. 5's stress and weights; after the search, the stress on each final
/// cut.
#pragma once

#include <string>
#include <vector>

#include "src/search/bsp_tree.h"
#include "src/search/search_context.h"
#include "structure_analysis.h"

namespace chopper {

struct StructureStage {
  StructureAnalysis analysis;
  std::vector<std::string> warnings;
};

StructureStage run_structure(const vdbops::SolidSamples& samples, double voxel,
                             const fem::FemSettings& settings, const MaterialPreset& material,
                             size_t max_voxels);

/// Gives @p ctx the stress per sample and eq. 5's weights (nothing when the load is zero).
void attach_stress(SearchContext& ctx, const StructureAnalysis& analysis,
                   const MaterialPreset& material);

struct CutStresses {
  std::vector<CutStress> per_cut;  ///< one per cut of the tree
  /// Per cut, the interior samples the statistics were taken over (--verify-fem reads the
  /// tetrahedral stress at the same points).
  std::vector<std::vector<uint32_t>> on_cut;
  std::vector<char> on_seam;  ///< per interior sample: within a voxel of a final cut
};

/// The stress statistics on every cut of @p tree: the interior samples within @p voxel of the
/// cut's plane, in the parts that cut separated.
CutStresses stress_on_cuts(const BspTree& tree, const vdbops::SolidSamples& samples,
                           const StructureAnalysis& analysis, double voxel,
                           const MaterialPreset& material);

}  // namespace chopper
