#include "plane_section.h"

#include <algorithm>
#include <cmath>

namespace vdbops {

namespace {

/// The point of the segment [a, b] nearest to (px, py).
void nearest_on_segment(double px, double py, const double a[2], const double b[2], double q[2]) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double len2 = ex * ex + ey * ey;
  const double t =
      len2 > 0 ? std::clamp(((px - a[0]) * ex + (py - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
  q[0] = a[0] + t * ex;
  q[1] = a[1] + t * ey;
}

}  // namespace

bool plane_crossing(const TriangleMesh& mesh, const std::array<uint32_t, 3>& tri,
                    const Plane& plane, Vec3 ends[2]) {
  const auto& P = mesh.vertices;
  double d[3];
  int below = 0;
  for (int k = 0; k < 3; ++k) {
    d[k] = plane.signed_distance(P[tri[k]]);
    below += d[k] < 0;  // a vertex on the plane counts as above: every edge crosses once
  }
  if (below == 0 || below == 3) return false;
  int found = 0;
  for (int k = 0; k < 3 && found < 2; ++k) {
    uint32_t i = tri[k], j = tri[(k + 1) % 3];
    double di = d[k], dj = d[(k + 1) % 3];
    if ((di < 0) == (dj < 0)) continue;
    const Vec3 &pi = P[i], &pj = P[j];
    if (pj.x < pi.x || (pj.x == pi.x && (pj.y < pi.y || (pj.y == pi.y && pj.z < pi.z)))) {
      std::swap(i, j);
      std::swap(di, dj);
    }
    ends[found++] = P[i] + (P[j] - P[i]) * (di / (di - dj));
  }
  return found == 2;
}

PlaneSection::PlaneSection(const TriangleMesh& mesh, const Plane& plane, const Vec3& u,
                           const Vec3& v, double reach, double orientation)
    : reach_(reach), cell_(std::max(0.5, reach / 4)) {
  const auto& P = mesh.vertices;
  for (const auto& tri : mesh.triangles) {
    Vec3 ends[2];
    if (!plane_crossing(mesh, tri, plane, ends)) continue;
    Segment s;
    s.a[0] = dot(u, ends[0]);
    s.a[1] = dot(v, ends[0]);
    s.b[0] = dot(u, ends[1]);
    s.b[1] = dot(v, ends[1]);
    const Vec3 n = cross(P[tri[1]] - P[tri[0]], P[tri[2]] - P[tri[0]]) * orientation;
    const double nu = dot(n, u), nv = dot(n, v), len = std::hypot(nu, nv);
    if (len == 0) continue;
    s.n[0] = nu / len;
    s.n[1] = nv / len;
    seg_.push_back(s);
  }
  if (seg_.empty()) return;
  double u1 = -1e300, v1 = -1e300;
  u0_ = v0_ = 1e300;
  for (const Segment& s : seg_) {
    u0_ = std::min({u0_, s.a[0], s.b[0]});
    v0_ = std::min({v0_, s.a[1], s.b[1]});
    u1 = std::max({u1, s.a[0], s.b[0]});
    v1 = std::max({v1, s.a[1], s.b[1]});
  }
  nu_ = int((u1 - u0_) / cell_) + 1;
  nv_ = int((v1 - v0_) / cell_) + 1;
  // Bucket grid by counting sort: every segment in every cell its box covers.
  auto cells_of = [&](const Segment& s, auto&& visit) {
    const int i0 = int((std::min(s.a[0], s.b[0]) - u0_) / cell_);
    const int i1 = int((std::max(s.a[0], s.b[0]) - u0_) / cell_);
    const int j0 = int((std::min(s.a[1], s.b[1]) - v0_) / cell_);
    const int j1 = int((std::max(s.a[1], s.b[1]) - v0_) / cell_);
    for (int j = j0; j <= std::min(j1, nv_ - 1); ++j)
      for (int i = i0; i <= std::min(i1, nu_ - 1); ++i) visit(size_t(j) * nu_ + i);
  };
  start_.assign(size_t(nu_) * nv_ + 1, 0);
  for (const Segment& s : seg_) cells_of(s, [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  index_.resize(start_.back());
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (uint32_t k = 0; k < seg_.size(); ++k)
    cells_of(seg_[k], [&](size_t c) { index_[fill[c]++] = k; });
}

bool PlaneSection::inside_by_parity(double pu, double pv) const {
  const int cj = int(std::floor((pv - v0_) / cell_));
  if (seg_.empty() || cj < 0 || cj >= nv_) return false;
  // Each crossing is counted in the one cell of the row that holds it (a segment sits in
  // every cell its box covers). Half-open in v: an end on the ray counts once.
  int crossings = 0;
  for (int i = std::max(0, int(std::floor((pu - u0_) / cell_))); i < nu_; ++i) {
    const size_t c = size_t(cj) * nu_ + i;
    for (uint32_t e = start_[c]; e < start_[c + 1]; ++e) {
      const Segment& s = seg_[index_[e]];
      if ((s.a[1] > pv) == (s.b[1] > pv)) continue;
      const double x = s.a[0] + (pv - s.a[1]) * (s.b[0] - s.a[0]) / (s.b[1] - s.a[1]);
      if (x <= pu) continue;
      const int cell = std::min(nu_ - 1, int(std::floor((x - u0_) / cell_)));
      if (cell == i) ++crossings;
    }
  }
  return crossings % 2 == 1;
}

double PlaneSection::signed_distance(double pu, double pv) const {
  if (seg_.empty()) return reach_;
  const int ci = int(std::floor((pu - u0_) / cell_)), cj = int(std::floor((pv - v0_) / cell_));
  const int rings = int(std::ceil(reach_ / cell_)) + 1;
  double best2 = reach_ * reach_;
  double sign_x = 0, sign_y = 0;  // outward normals summed over the segments nearest at q
  double q[2] = {0, 0};
  bool any = false;
  uint32_t summed[4];  // the segments in the sum (a segment sits in every cell it crosses)
  int nsummed = 0;
  for (int k = 0; k <= rings; ++k) {
    if (any && (k - 1) * cell_ > std::sqrt(best2)) break;
    for (int j = cj - k; j <= cj + k; ++j) {
      if (j < 0 || j >= nv_) continue;
      const bool edge_row = j == cj - k || j == cj + k;
      for (int i = ci - k; i <= ci + k; i += edge_row ? 1 : 2 * std::max(k, 1)) {
        if (i < 0 || i >= nu_) continue;
        const size_t c = size_t(j) * nu_ + i;
        for (uint32_t e = start_[c]; e < start_[c + 1]; ++e) {
          const Segment& s = seg_[index_[e]];
          double x[2];
          nearest_on_segment(pu, pv, s.a, s.b, x);
          const double d2 = (pu - x[0]) * (pu - x[0]) + (pv - x[1]) * (pv - x[1]);
          const double tol = 1e-12 * (1 + best2);
          if (d2 > best2 + tol) continue;
          if (!any || d2 < best2 - tol) {
            best2 = d2;
            q[0] = x[0];
            q[1] = x[1];
            sign_x = s.n[0];
            sign_y = s.n[1];
            any = true;
            summed[0] = index_[e];
            nsummed = 1;
          } else if (x[0] == q[0] && x[1] == q[1] && nsummed < 4 &&
                     std::find(summed, summed + nsummed, index_[e]) == summed + nsummed) {
            // The other segment of a shared end (ends are bit-identical by construction): the
            // two normals add up to the pseudonormal there. Equally near segments elsewhere
            // (the two sides of a wall, seen from its middle) each give the sign alone.
            sign_x += s.n[0];
            sign_y += s.n[1];
            summed[nsummed++] = index_[e];
          }
        }
      }
    }
  }
  if (!any) return inside_by_parity(pu, pv) ? -reach_ : reach_;
  const double d = std::sqrt(best2);
  return (pu - q[0]) * sign_x + (pv - q[1]) * sign_y > 0 ? d : -d;
}

}  // namespace vdbops
