#include "connector_feasibility.h"

#include <algorithm>
#include <cmath>

#include "grid_components.h"

namespace chopper {

using vdbops::Vec3;

ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane) {
  ConnectorFeasibility out;
  const auto& s = ctx.samples.surface;
  const double h = ctx.grid.voxel_size();
  const Frame f = frame_on_normal(plane.normal);
  const Vec3 u = f.axis[1], v = f.axis[2];
  // Extent of the cross-section from the surface samples next to the plane.
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (uint32_t i : part.surface) {
    const Vec3 p = s.points[i].d();
    if (std::abs(plane.signed_distance(p)) > h) continue;
    u0 = std::min(u0, vdbops::dot(u, p));
    u1 = std::max(u1, vdbops::dot(u, p));
    v0 = std::min(v0, vdbops::dot(v, p));
    v1 = std::max(v1, vdbops::dot(v, p));
  }
  if (u0 > u1) return out;
  const int nu = int((u1 - u0) / h) + 3, nv = int((v1 - v0) / h) + 3;
  const Vec3 origin = plane.normal * plane.offset + u * (u0 - h) + v * (v0 - h);
  auto at = [&](int i, int j) { return origin + u * (i * h) + v * (j * h); };
  auto bound = [&](const Vec3& p) {
    double d = -1e300;
    for (const auto& hs : part.bounds) d = std::max(d, hs.distance(p));
    return d;
  };
  const double r = ctx.params.connector_radius, depth = ctx.params.connector_depth;
  std::vector<char> inside(size_t(nu) * nv, 0), feasible(size_t(nu) * nv, 0);
  // Distances sampled in two batches: the section, then the axis points of the deep pixels.
  std::vector<Vec3> pts(inside.size());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) pts[size_t(j) * nu + i] = at(i, j);
  const std::vector<double> phi = ctx.grid.sample(pts);
  std::vector<size_t> deep;
  std::vector<Vec3> axis;
  const double offsets[4] = {0.5 * depth, depth, -0.5 * depth, -depth};
  for (size_t c = 0; c < pts.size(); ++c) {
    const double b = bound(pts[c]);
    if (phi[c] >= 0 || b >= 0) continue;
    inside[c] = 1;
    if (phi[c] > -r || b > -r) continue;
    // Distances are 1-Lipschitz: this deep, every axis point within the depth is deep enough.
    if (phi[c] < -(r + depth) && b < -(r + depth)) {
      feasible[c] = 1;
      continue;
    }
    deep.push_back(c);
    for (double k : offsets) axis.push_back(pts[c] + plane.normal * k);
  }
  const std::vector<double> phi_axis = ctx.grid.sample(axis);
  for (size_t d = 0; d < deep.size(); ++d) {
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k)
      ok = phi_axis[4 * d + k] <= -r && bound(axis[4 * d + k]) <= -r;
    feasible[deep[d]] = ok;
  }
  // 4-connected components, each with its feasible sites (grid mm, for the hull). The hull of
  // a raster's points is the hull of each row's two extremes: at most 2 points a row.
  std::vector<int> cls(inside.size());
  for (size_t c = 0; c < inside.size(); ++c) cls[c] = inside[c] ? 0 : -1;
  std::vector<std::vector<std::array<double, 2>>> comp_sites;
  std::vector<int> row_lo(nv, nu), row_hi(nv, -1);
  for (const std::vector<int>& comp : grid_components(nu, nv, cls)) {
    ++out.components;
    comp_sites.emplace_back();
    std::vector<int> rows;
    for (int c : comp) {
      if (!feasible[c]) continue;
      const int i = c % nu, j = c / nu;
      if (row_hi[j] < 0) rows.push_back(j);
      row_lo[j] = std::min(row_lo[j], i);
      row_hi[j] = std::max(row_hi[j], i);
    }
    for (int j : rows) {
      comp_sites.back().push_back({row_lo[j] * h, j * h});
      if (row_hi[j] != row_lo[j]) comp_sites.back().push_back({row_hi[j] * h, j * h});
      row_lo[j] = nu;
      row_hi[j] = -1;
    }
    out.component_areas.push_back(double(comp.size()) * h * h);
  }
  // Centroid and spread of the cross-section, for the symmetry term.
  {
    double su = 0, sv = 0, suu = 0, svv = 0, n = 0;
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i)
        if (inside[size_t(j) * nu + i]) {
          su += i;
          sv += j;
          suu += double(i) * i;
          svv += double(j) * j;
          n += 1;
        }
    if (n > 0) {
      const double mu = su / n, mv = sv / n;
      const double du = std::sqrt(std::max(0.0, suu / n - mu * mu)),
                   dv = std::sqrt(std::max(0.0, svv / n - mv * mv));
      const Vec3 c = at(0, 0) + u * (mu * h) + v * (mv * h);
      out.spread = {c, c + u * (du * h), c - u * (du * h), c + v * (dv * h), c - v * (dv * h)};
    }
  }
  out.area = 0;
  double worst = 0;
  bool all_feasible = out.components > 0;
  for (int g = 0; g < out.components; ++g) {
    out.area += out.component_areas[g];
    if (comp_sites[g].empty()) {
      all_feasible = false;
      continue;
    }
    double hull_area = 0, perimeter = 0;
    convex_hull_2d(comp_sites[g], hull_area, perimeter);
    const double a = hull_area + perimeter * r + M_PI * r * r;
    worst = std::max(worst, out.component_areas[g] / a);
  }
  out.value = all_feasible ? std::max(worst - ctx.params.connector_tc, 0.0) : kInfeasible;
  return out;
}

}  // namespace chopper
