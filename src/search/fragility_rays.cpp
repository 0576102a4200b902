#include "fragility_rays.h"

#include <tbb/parallel_for.h>

namespace chopper {

double fragility_run(const vdbops::SdfGrid& grid, const vdbops::Vec3& p, const vdbops::Vec3& dir,
                     double tau) {
  const double h = grid.voxel_size();
  return 0.5 * h + vdbops::inside_run(grid, p + dir * (0.5 * h), dir, tau);
}

FragilityRays::FragilityRays(const vdbops::SdfGrid& grid, const vdbops::SurfaceSamples& surface,
                             const std::vector<vdbops::Vec3>& normals, double tn, double tau) {
  const size_t m = surface.points.size();
  std::vector<std::vector<std::pair<int, double>>> per(m);
  tbb::parallel_for(size_t(0), m, [&](size_t i) {
    const vdbops::Vec3 p = surface.points[i].d(), ns = surface.normals[i].d();
    for (size_t k = 0; k < normals.size(); ++k) {
      const double c = vdbops::dot(ns, normals[k]);
      if (std::abs(c) > tn)
        per[i].emplace_back(int(k), fragility_run(grid, p, normals[k] * (c > 0 ? -1.0 : 1.0), tau));
    }
  });
  first_.reserve(m + 1);
  first_.push_back(0);
  for (const auto& v : per) {
    for (const auto& [k, r] : v) {
      normal_.push_back(k);
      run_.push_back(r);
    }
    first_.push_back(uint32_t(normal_.size()));
  }
}

}  // namespace chopper
