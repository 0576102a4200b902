#include "closest_point.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

namespace vdbops {
namespace {

/// The convex polygon @p poly clipped to lo ≤ coordinate @p a ≤ hi (empty if it misses).
std::vector<Vec3> clip_to_band(const std::vector<Vec3>& poly, int a, double lo, double hi) {
  std::vector<Vec3> in = poly, out;
  for (int side = 0; side < 2 && !in.empty(); ++side) {
    auto inside = [&](const Vec3& p) { return side == 0 ? p[a] >= lo : p[a] <= hi; };
    const double bound = side == 0 ? lo : hi;
    out.clear();
    for (size_t i = 0, n = in.size(); i < n; ++i) {
      const Vec3& p = in[i];
      const Vec3& q = in[(i + 1) % n];
      if (inside(p)) out.push_back(p);
      if (inside(p) != inside(q)) out.push_back(p + (q - p) * ((bound - p[a]) / (q[a] - p[a])));
    }
    in.swap(out);
  }
  return in;
}

}  // namespace

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return feature = 1, a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return feature = 2, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return feature = 4, a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return feature = 3, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return feature = 6, a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return feature = 5, b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double s = 1.0 / (va + vb + vc);
  return feature = 0, a + ab * (vb * s) + ac * (vc * s);
}

TriangleIndex::TriangleIndex(TriangleMesh mesh, double cell_hint) : mesh_(std::move(mesh)) {
  const size_t nt = mesh_.triangles.size();
  normals_.resize(nt);
  centres_.resize(nt);
  radii_.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh_.triangles[t];
    const Vec3 &a = mesh_.vertices[tri[0]], &b = mesh_.vertices[tri[1]],
               &c = mesh_.vertices[tri[2]];
    normals_[t] = normalized(cross(b - a, c - a));
    Box3 tb;
    for (const Vec3* v : {&a, &b, &c}) tb.add(*v);
    centres_[t] = (tb.lo + tb.hi) * 0.5;
    radii_[t] = std::max({norm(a - centres_[t]), norm(b - centres_[t]), norm(c - centres_[t])});
  }
  const Box3 b = bounds(mesh_);
  if (b.empty()) return;
  lo_ = b.lo;
  const Vec3 size = b.hi - b.lo;
  const double side = std::max({size.x, size.y, size.z, 1e-9});
  if (cell_hint > 0) {
    cell_ = std::max(cell_hint, side / 1024);
  } else {
    // About two mean triangle edges (a triangle in few cells, few triangles in a cell).
    cell_ = std::max(2 * std::sqrt(2 * surface_area(mesh_) / double(std::max<size_t>(1, nt))),
                     side / 512);
  }
  for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil(size[a] / cell_)));
  // Two passes (count, fill): one flat array instead of a vector per cell.
  const size_t cells = size_t(n_[0]) * n_[1] * n_[2];
  start_.assign(cells + 1, 0);
  auto for_cells = [&](size_t t, auto&& f) {
    Box3 tb;
    for (uint32_t v : mesh_.triangles[t]) tb.add(mesh_.vertices[v]);
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = clamp_cell(int((tb.lo[a] - lo_[a]) / cell_), a);
      c1[a] = clamp_cell(int((tb.hi[a] - lo_[a]) / cell_), a);
    }
    const size_t span = size_t(c1[0] - c0[0] + 1) * (c1[1] - c0[1] + 1) * (c1[2] - c0[2] + 1);
    if (span <= 64) {
      for (int k = c0[2]; k <= c1[2]; ++k)
        for (int j = c0[1]; j <= c1[1]; ++j)
          for (int i = c0[0]; i <= c1[0]; ++i) f(index(i, j, k));
      return;
    }
    // A long or large triangle goes only into the cells along it (a sliver across the model
    // would fill its whole box): per slab of cells in z, per row in y, the triangle clipped to
    // that slab and row (a little wider, so no cell it touches is missed) gives the cells in x.
    std::vector<Vec3> tri, slab, row;
    for (uint32_t v : mesh_.triangles[t]) tri.push_back(mesh_.vertices[v]);
    const double pad = 1e-9 * cell_ + 1e-12 * side;
    for (int k = c0[2]; k <= c1[2]; ++k) {
      slab = clip_to_band(tri, 2, lo_[2] + k * cell_ - pad, lo_[2] + (k + 1) * cell_ + pad);
      if (slab.empty()) continue;
      int j0, j1;
      cell_range(slab, 1, j0, j1);
      for (int j = std::max(j0, c0[1]); j <= std::min(j1, c1[1]); ++j) {
        row = clip_to_band(slab, 1, lo_[1] + j * cell_ - pad, lo_[1] + (j + 1) * cell_ + pad);
        if (row.empty()) continue;
        int i0, i1;
        cell_range(row, 0, i0, i1);
        for (int i = std::max(i0, c0[0]); i <= std::min(i1, c1[0]); ++i) f(index(i, j, k));
      }
    }
  };
  for (size_t t = 0; t < nt; ++t) for_cells(t, [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t t = 0; t < nt; ++t) for_cells(t, [&](size_t c) { items_[fill[c]++] = uint32_t(t); });
}

int TriangleIndex::clamp_cell(int c, int a) const {
  return std::clamp(c, 0, n_[a] - 1);
}

void TriangleIndex::cell_range(const std::vector<Vec3>& poly, int a, int& c0, int& c1) const {
  double lo = poly[0][a], hi = lo;
  for (const Vec3& p : poly) {
    lo = std::min(lo, p[a]);
    hi = std::max(hi, p[a]);
  }
  c0 = clamp_cell(int((lo - lo_[a]) / cell_), a);
  c1 = clamp_cell(int((hi - lo_[a]) / cell_), a);
}

Vec3 TriangleIndex::closest_on(uint32_t t, const Vec3& p, int& feature) const {
  const auto& tri = mesh_.triangles[t];
  return closest_on_triangle(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]],
                             mesh_.vertices[tri[2]], feature);
}

bool TriangleIndex::beyond(uint32_t t, const Vec3& p, double d) const {
  if (!(d < std::numeric_limits<double>::infinity())) return false;
  // (With a margin for rounding: a triangle this skips is surely farther than d.)
  const double r = (d + radii_[t]) * (1 + 1e-9) + 1e-12;
  const Vec3 off = p - centres_[t];
  return dot(off, off) > r * r;
}

std::vector<Box3> TriangleIndex::cells_near(const Box3& box, double cell, double reach) const {
  if (box.empty() || !(cell > 0)) return {};
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil((box.hi[a] - box.lo[a]) / cell)));
  const size_t count = size_t(n[0]) * n[1] * n[2];
  const Vec3 half(0.5 * cell, 0.5 * cell, 0.5 * cell);
  auto centre = [&](size_t i) {
    const size_t x = i / (size_t(n[1]) * n[2]), y = i / n[2] % n[1], z = i % n[2];
    return box.lo + Vec3(double(x), double(y), double(z)) * cell + half;
  };
  // (A triangle within reach of a cube is within reach plus the half-diagonal of its centre.)
  const double within = norm(half) + reach;
  std::vector<char> near(count);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 64), [&](const auto& range) {
    for (size_t i = range.begin(); i < range.end(); ++i)
      near[i] = closest(centre(i), within).distance <= within;
  });
  std::vector<Box3> out;
  for (size_t i = 0; i < count; ++i)
    if (near[i]) out.push_back({centre(i) - half, centre(i) + half});
  return out;
}

TriangleIndex::Hit TriangleIndex::closest(const Vec3& p, double reach) const {
  Hit best;
  if (items_.empty()) return best;
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = clamp_cell(int(std::floor((p[a] - lo_[a]) / cell_)), a);
  // Distance from p to the grid's box: shells nearer than that hold nothing reachable sooner.
  const Vec3 hi = lo_ + Vec3(n_[0], n_[1], n_[2]) * cell_;
  const Vec3 out = cwise_max(cwise_max(lo_ - p, p - hi), Vec3());
  const double outside = norm(out);
  if (outside > reach) return best;
  const int rmax = std::max({n_[0], n_[1], n_[2]});
  for (int r = 0; r <= rmax; ++r) {
    // Every triangle first met in shell r is at least (r − 1) cells away (p may sit anywhere in
    // its cell, or beyond the grid's box in the clamped one).
    const double bound = std::min(best.distance, reach);
    if (std::max(0.0, (r - 1) * cell_) > bound) break;
    for (int k = c[2] - r; k <= c[2] + r; ++k) {
      if (k < 0 || k >= n_[2]) continue;
      for (int j = c[1] - r; j <= c[1] + r; ++j) {
        if (j < 0 || j >= n_[1]) continue;
        const bool face = std::abs(k - c[2]) == r || std::abs(j - c[1]) == r;
        for (int i = c[0] - r; i <= c[0] + r; i += (face ? 1 : std::max(1, 2 * r))) {
          if (i < 0 || i >= n_[0]) continue;
          // A cell whose box is farther than the best so far holds nothing closer.
          const Vec3 cell_lo = lo_ + Vec3(i, j, k) * cell_;
          const Vec3 gap =
              cwise_max(cwise_max(cell_lo - p, p - (cell_lo + Vec3(cell_, cell_, cell_))), Vec3());
          if (dot(gap, gap) > std::min(best.distance, reach) * std::min(best.distance, reach))
            continue;
          const size_t cell = index(i, j, k);
          for (uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) {
            const uint32_t t = items_[s];
            if (beyond(t, p, std::min(best.distance, reach))) continue;
            int feature = 0;
            const Vec3 q = closest_on(t, p, feature);
            const double d = norm(q - p);
            if (d < best.distance) best = {q, t, feature, d};
          }
        }
      }
    }
  }
  if (best.distance > reach) return Hit();
  return best;
}

void TriangleIndex::touching(const Vec3& p, double eps, std::vector<uint32_t>& out) const {
  out.clear();
  if (items_.empty()) return;
  int c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    if (p[a] + eps < lo_[a] || p[a] - eps > lo_[a] + n_[a] * cell_) return;
    c0[a] = clamp_cell(int(std::floor((p[a] - eps - lo_[a]) / cell_)), a);
    c1[a] = clamp_cell(int(std::floor((p[a] + eps - lo_[a]) / cell_)), a);
  }
  for (int k = c0[2]; k <= c1[2]; ++k)
    for (int j = c0[1]; j <= c1[1]; ++j)
      for (int i = c0[0]; i <= c1[0]; ++i) {
        const size_t cell = index(i, j, k);
        for (uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) {
          const uint32_t t = items_[s];
          int feature = 0;
          if (!beyond(t, p, eps) && norm(closest_on(t, p, feature) - p) <= eps) out.push_back(t);
        }
      }
  // A triangle spanning several of the cells was met in each.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace vdbops
