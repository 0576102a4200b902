#include "structure_stage.h"

#include <cmath>

namespace chopper {

StructureStage run_structure(const vdbops::SolidSamples& samples, double voxel,
                             const fem::FemSettings& settings, const MaterialPreset& material,
                             size_t max_voxels) {
  StructureStage out;
  out.analysis = analyse_structure(samples, voxel, settings, material, max_voxels);
  const fem::FemResult& fem = out.analysis.fem;
  if (!fem.converged)
    out.warnings.push_back(
        "FEM did not converge (relative residual " + std::to_string(fem.residual) + " after " +
        std::to_string(fem.iterations) + " iterations); stresses are approximate");
  if (fem.unsupported_pieces > 0)
    out.warnings.push_back(
        std::to_string(fem.unsupported_pieces) +
        " piece(s) of the model touch no support; each is held at its own lowest points");
  return out;
}

void attach_stress(SearchContext& ctx, const StructureAnalysis& a, const MaterialPreset& material) {
  if (!(a.load_p95 > 0)) return;
  ctx.stress = a.per_sample;
  ctx.alpha_tension = 1.0 / (material.tensile_mpa * a.load_p95);
  ctx.alpha_shear = 1.0 / (material.shear_mpa * a.load_p95);
}

namespace {

/// Per cut of @p tree, the interior samples within @p voxel of its plane in the parts that cut
/// separated.
std::vector<std::vector<uint32_t>> samples_on_cuts(const BspTree& tree,
                                                   const vdbops::SolidSamples& samples,
                                                   double voxel) {
  std::vector<std::vector<uint32_t>> out(tree.cuts.size());
  for (size_t k = 0; k < tree.cuts.size(); ++k) {
    const Cut& c = tree.cuts[k];
    for (const auto& leaf : tree.leaves) {
      if (tree.cut_above(leaf->id, c.plane) != int(k)) continue;
      for (uint32_t i : leaf->interior)
        if (std::abs(c.plane.signed_distance(samples.interior[i].d())) < voxel) out[k].push_back(i);
    }
  }
  return out;
}

}  // namespace

CutStresses stress_on_cuts(const BspTree& tree, const vdbops::SolidSamples& samples,
                           const StructureAnalysis& analysis, double voxel,
                           const MaterialPreset& material) {
  CutStresses out;
  out.on_seam.assign(samples.interior.size(), 0);
  out.on_cut = samples_on_cuts(tree, samples, voxel);
  for (size_t k = 0; k < tree.cuts.size(); ++k) {
    for (uint32_t i : out.on_cut[k]) out.on_seam[i] = 1;
    out.per_cut.push_back(
        cut_stress(analysis.per_sample, out.on_cut[k], tree.cuts[k].plane.normal, material));
  }
  return out;
}

}  // namespace chopper
