#include "resolution.h"

#include <unistd.h>
#include <cmath>
#include <sstream>

#include "src/errors.h"
#include "vdb_ops/sdf_grid.h"

namespace chopper {
namespace {

double band_voxels(const ResolutionParams& p, double h) {
  return p.exterior_band_voxels + std::max(3.0, p.interior_band_mm / h);
}

double estimate_bytes(double area, const ResolutionParams& p, double h) {
  return double(vdbops::estimate_active_voxels(area, h, band_voxels(p, h))) *
         vdbops::kBytesPerActiveVoxel;
}

}  // namespace

double default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.5 * double(pages) * double(page) : 4e9;
}

Resolution choose_resolution(const vdbops::Box3& box, double surface_area,
                             const ResolutionParams& params) {
  Resolution r;
  const double budget =
      params.max_memory_bytes > 0 ? params.max_memory_bytes : default_memory_budget();
  if (params.requested_voxel > 0) {
    r.voxel_size = params.requested_voxel;
    r.estimated_bytes = estimate_bytes(surface_area, params, r.voxel_size);
    if (r.estimated_bytes > budget) {
      double h = r.voxel_size;
      while (estimate_bytes(surface_area, params, h) > budget) h *= 1.1;
      std::ostringstream msg;
      msg.precision(3);
      msg << "--voxel-size " << params.requested_voxel << " mm needs about "
          << r.estimated_bytes / 1e9 << " GB, over the --max-memory budget of " << budget / 1e9
          << " GB; --voxel-size " << h << " would fit";
      throw InputError(msg.str());
    }
  } else {
    double h = box.max_side() / 400.0;
    if (params.min_printer_side > 0) h = std::min(h, params.min_printer_side / 150.0);
    h = std::max(0.3, h);
    while (estimate_bytes(surface_area, params, h) > budget) h *= 1.1;
    r.voxel_size = h;
    r.estimated_bytes = estimate_bytes(surface_area, params, h);
  }
  r.estimated_voxels =
      vdbops::estimate_active_voxels(surface_area, r.voxel_size, band_voxels(params, r.voxel_size));
  return r;
}

}  // namespace chopper
