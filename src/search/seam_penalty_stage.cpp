#include "seam_penalty_stage.h"

namespace chopper {

SeamPenalty seam_penalty(const SearchGrid& grid, const SeamGuidance& guidance, bool cut,
                         double occlusion_reach) {
  SeamPenalty out;
  const vdbops::SurfaceSamples& surface = grid.samples.surface;
  out.penalty.assign(surface.points.size(), 1.0f);
  if (cut) {
    const std::vector<float> ao =
        vdbops::ambient_occlusion(grid.grid, surface, 16, occlusion_reach);
    for (size_t i = 0; i < ao.size(); ++i) out.penalty[i] = 1.0f - ao[i];
  }
  out.guidance = apply_guidance(guidance, surface, 1.5 * grid.voxel, out.penalty);
  if (!guidance.avoid.empty() && out.guidance.avoided == 0)
    out.warnings.push_back("--avoid regions touch no surface of the model");
  if (!guidance.prefer.empty() && out.guidance.preferred == 0)
    out.warnings.push_back("--prefer regions touch no surface of the model");
  return out;
}

}  // namespace chopper
