#include "resolution.h"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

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

double memory_budget(const ResolutionParams& params) {
  return params.max_memory_bytes > 0 ? params.max_memory_bytes : default_memory_budget();
}

MemoryEstimate model_wide_estimate(double surface_area, const ResolutionParams& params) {
  return [surface_area, params](double h) { return estimate_bytes(surface_area, params, h); };
}

double automatic_voxel(const vdbops::Box3& box, const ResolutionParams& params) {
  double h = box.max_side() / 400.0;
  if (params.min_printer_side > 0) h = std::min(h, params.min_printer_side / 150.0);
  return std::max(0.3, h);
}

Resolution choose_resolution(const vdbops::Box3& box, double surface_area,
                             const ResolutionParams& params, const MemoryEstimate& estimate) {
  const MemoryEstimate bytes = estimate ? estimate : model_wide_estimate(surface_area, params);
  Resolution r;
  const double budget = memory_budget(params);
  if (params.requested_voxel > 0) {
    r.voxel_size = params.requested_voxel;
    r.estimated_bytes = bytes(r.voxel_size);
    if (r.estimated_bytes > budget) {
      double h = r.voxel_size;
      while (bytes(h) > budget) h *= 1.1;
      std::ostringstream msg;
      msg.precision(3);
      msg << "--voxel-size " << params.requested_voxel << " mm needs about "
          << r.estimated_bytes / 1e9 << " GB, over the --max-memory budget of " << budget / 1e9
          << " GB; --voxel-size " << h << " would fit";
      throw InputError(msg.str());
    }
  } else {
    double h = automatic_voxel(box, params);
    while (bytes(h) > budget) h *= 1.1;
    r.voxel_size = h;
    r.estimated_bytes = bytes(h);
  }
  r.estimated_voxels =
      vdbops::estimate_active_voxels(surface_area, r.voxel_size, band_voxels(params, r.voxel_size));
  return r;
}

double largest_area_within(const vdbops::TriangleMesh& mesh, double side) {
  // Any box of that side lies within 5 × 5 × 5 cells of a lattice of a quarter of it: the most
  // area (by triangle centroid) in such a block bounds it.
  if (!(side > 0)) return vdbops::surface_area(mesh);
  const vdbops::Box3 box = vdbops::bounds(mesh);
  if (box.empty()) return 0;
  constexpr int kSpan = 5;
  const double cell_side = side / (kSpan - 1);
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, int(std::ceil((box.hi[a] - box.lo[a]) / cell_side)));
  if (double(n[0]) * n[1] * n[2] > 1e7) return vdbops::surface_area(mesh);
  std::vector<double> cell(size_t(n[0]) * n[1] * n[2], 0.0);
  auto at = [&](int i, int j, int k) { return (size_t(i) * n[1] + j) * n[2] + k; };
  for (const auto& t : mesh.triangles) {
    const vdbops::Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const vdbops::Vec3 m = (a + b + c) / 3.0;
    int ijk[3];
    for (int ax = 0; ax < 3; ++ax)
      ijk[ax] = std::clamp(int((m[ax] - box.lo[ax]) / cell_side), 0, n[ax] - 1);
    cell[at(ijk[0], ijk[1], ijk[2])] += 0.5 * vdbops::norm(vdbops::cross(b - a, c - a));
  }
  // Sums over kSpan consecutive cells along each axis in turn: then each cell holds its block's.
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> out(cell.size(), 0.0);
    for (int i = 0; i < n[0]; ++i)
      for (int j = 0; j < n[1]; ++j)
        for (int k = 0; k < n[2]; ++k) {
          double sum = 0;
          for (int d = 0; d < kSpan; ++d) {
            int x = i, y = j, z = k;
            (axis == 0 ? x : axis == 1 ? y : z) += d;
            if (x < n[0] && y < n[1] && z < n[2]) sum += cell[at(x, y, z)];
          }
          out[at(i, j, k)] = sum;
        }
    cell = std::move(out);
  }
  return *std::max_element(cell.begin(), cell.end());
}

}  // namespace chopper
