#include "search_grid_stage.h"

#include <algorithm>
#include <cmath>

#include "src/errors.h"

namespace chopper {

double search_voxel_size(const vdbops::Box3& model_box, double fine_voxel,
                         const PrinterBox& printer, double search_voxels) {
  const double min_printer = std::min({printer.size.x, printer.size.y, printer.size.z});
  return std::max(fine_voxel, std::min(model_box.max_side() / search_voxels, min_printer / 16));
}

SearchGrid build_search_grid(const vdbops::SdfGrid& model, double voxel, double fine_voxel,
                             bool shallow, const std::string& input) {
  SearchGrid s;
  auto resample = [&] {
    s.voxel = voxel;
    s.grid = vdbops::resample_filled(model, voxel, shallow ? 3 * voxel : HUGE_VAL);
    s.samples = vdbops::sample_solid(s.grid);
  };
  resample();
  if (s.samples.interior.empty() && voxel > fine_voxel) {
    // Thinner than the search voxel everywhere: search on the fine voxel instead.
    voxel = fine_voxel;
    resample();
  }
  if (s.samples.interior.empty())
    throw InputError(input + ": the model is thinner than the search voxel " +
                     std::to_string(voxel) + " mm; nothing to cut");
  // The search samples this grid millions of times: a flat copy (≤ 64 MB) samples faster.
  s.grid = vdbops::with_dense_copy(s.grid, size_t(16) << 20);
  return s;
}

}  // namespace chopper
