#include "connector_feasibility.h"

#include <algorithm>
#include <cmath>

#include "grid_components.h"

namespace chopper {

using vdbops::Vec3;

SectionExtent section_extent(const SearchContext& ctx, const Part& part,
                             const vdbops::Plane& plane) {
  const auto& s = ctx.samples.surface;
  const double h = ctx.grid.voxel_size();
  const Frame f = frame_on_normal(plane.normal);
  SectionExtent e;
  for (uint32_t i : part.surface) {
    const Vec3 p = s.points[i].d();
    if (std::abs(plane.signed_distance(p)) <= h)
      e.add(vdbops::dot(f.axis[1], p), vdbops::dot(f.axis[2], p));
  }
  add_cut_faces(e, part, plane, f.axis[1], f.axis[2]);
  return e;
}

void add_cut_faces(SectionExtent& e, const Part& part, const vdbops::Plane& plane, const Vec3& u,
                   const Vec3& v) {
  const Vec3 n = plane.normal;
  for (const auto& face : part.bounds) {
    const Vec3 m = face.plane.normal;
    const Vec3 dir = vdbops::cross(n, m);
    const double len2 = vdbops::dot(dir, dir);
    if (len2 < 1e-12) continue;  // parallel: the face does not meet the plane
    // The point of both planes nearest the origin, then the line through it along dir.
    const Vec3 p0 =
        (vdbops::cross(m, dir) * plane.offset + vdbops::cross(dir, n) * face.plane.offset) *
        (1.0 / len2);
    double t0 = -1e300, t1 = 1e300;
    auto clip = [&](double a, double b) {  // keep t with a + b t ≤ 0
      if (std::abs(b) < 1e-15) {
        if (a > 0) t1 = -1e300;
      } else if (b > 0) {
        t1 = std::min(t1, -a / b);
      } else {
        t0 = std::max(t0, -a / b);
      }
    };
    for (int a = 0; a < 3; ++a) {
      clip(part.world_box.lo[a] - p0[a], -dir[a]);
      clip(p0[a] - part.world_box.hi[a], dir[a]);
    }
    for (const auto& other : part.bounds)
      if (&other != &face)
        clip(other.distance(p0), other.side * vdbops::dot(other.plane.normal, dir));
    if (t0 > t1) continue;
    for (const double t : {t0, t1}) {
      const Vec3 q = p0 + dir * t;
      e.add(vdbops::dot(u, q), vdbops::dot(v, q));
    }
  }
}

ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane) {
  return connector_feasibility(ctx, part, plane, section_extent(ctx, part, plane));
}

ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane,
                                           const SectionExtent& extent) {
  ConnectorFeasibility out;
  const double h = ctx.grid.voxel_size();
  const Frame f = frame_on_normal(plane.normal);
  const Vec3 u = f.axis[1], v = f.axis[2];
  // No section: the plane runs between pieces the part holds apart, and joins nothing.
  out.value = 0;
  if (extent.empty()) return out;
  const double u0 = extent.u0, u1 = extent.u1, v0 = extent.v0, v1 = extent.v1;
  const int nu = int((u1 - u0) / h) + 3, nv = int((v1 - v0) / h) + 3;
  const Vec3 origin = plane.normal * plane.offset + u * (u0 - h) + v * (v0 - h);
  auto at = [&](int i, int j) { return origin + u * (i * h) + v * (j * h); };
  auto bound = [&](const Vec3& p) {
    double d = -1e300;
    for (const auto& hs : part.bounds) d = std::max(d, hs.distance(p));
    return d;
  };
  std::vector<char> inside(size_t(nu) * nv, 0);
  std::vector<Vec3> pts(inside.size());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) pts[size_t(j) * nu + i] = at(i, j);
  const std::vector<double> phi = ctx.grid.sample(pts);
  std::vector<double> bounds(pts.size());
  for (size_t c = 0; c < pts.size(); ++c) {
    bounds[c] = bound(pts[c]);
    inside[c] = phi[c] < 0 && bounds[c] < 0;
  }
  std::vector<int> cls(inside.size());
  for (size_t c = 0; c < inside.size(); ++c) cls[c] = inside[c] ? 0 : -1;
  const std::vector<std::vector<int>> comps = grid_components(nu, nv, cls);
  out.components = int(comps.size());
  // Each component gets the largest connector with room somewhere, as the placement does:
  // a thin board still takes a small peg, so only a section too thin for the smallest one
  // is infeasible.
  std::vector<char> feasible(inside.size(), 0);
  std::vector<int> size_of(comps.size(), -1);  // index into the sizes, −1: no site yet
  const auto& sizes = ctx.params.connector_sizes;
  for (int k = 0; k < int(sizes.size()); ++k) {
    const double r = sizes[k].footprint, depth = sizes[k].reach;
    const double offsets[4] = {0.5 * depth, depth, -0.5 * depth, -depth};
    // Distances sampled in one batch: the axis points of the pixels not deep enough to be sure.
    std::vector<size_t> deep;
    std::vector<Vec3> axis;
    for (size_t g = 0; g < comps.size(); ++g) {
      if (size_of[g] >= 0) continue;
      for (int c : comps[g]) {
        if (phi[c] > -r || bounds[c] > -r) continue;
        // Distances are 1-Lipschitz: this deep, every axis point within the depth is deep enough.
        if (phi[c] < -(r + depth) && bounds[c] < -(r + depth)) {
          feasible[c] = 1;
          continue;
        }
        deep.push_back(size_t(c));
        for (double o : offsets) axis.push_back(pts[c] + plane.normal * o);
      }
    }
    const std::vector<double> phi_axis = ctx.grid.sample(axis);
    for (size_t d = 0; d < deep.size(); ++d) {
      bool ok = true;
      for (int o = 0; o < 4 && ok; ++o)
        ok = phi_axis[4 * d + o] <= -r && bound(axis[4 * d + o]) <= -r;
      feasible[deep[d]] = ok;
    }
    for (size_t g = 0; g < comps.size(); ++g)
      if (size_of[g] < 0 &&
          std::any_of(comps[g].begin(), comps[g].end(), [&](int c) { return feasible[c]; }))
        size_of[g] = k;
  }
  // Each component's feasible sites (grid mm, for the hull). The hull of a raster's points is
  // the hull of each row's two extremes: at most 2 points a row.
  std::vector<std::vector<std::array<double, 2>>> comp_sites;
  std::vector<int> row_lo(nv, nu), row_hi(nv, -1);
  for (const std::vector<int>& comp : comps) {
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
  bool all_feasible = true, glued = false;
  for (int g = 0; g < out.components; ++g) {
    out.area += out.component_areas[g];
    if (comp_sites[g].empty()) {
      if (out.component_areas[g] <= ctx.params.glue_area)
        glued = true;  // a sliver: glued, at a price
      else
        all_feasible = false;
      continue;
    }
    double hull_area = 0, perimeter = 0;
    convex_hull_2d(comp_sites[g], hull_area, perimeter);
    const double r = sizes[size_of[g]].footprint;
    const double a = hull_area + perimeter * r + M_PI * r * r;
    worst = std::max(worst, out.component_areas[g] / a);
  }
  out.value = !all_feasible ? kInfeasible
                            : std::max(std::max(worst - ctx.params.connector_tc, 0.0),
                                       glued ? ctx.params.glued_penalty : 0.0);
  return out;
}

}  // namespace chopper
