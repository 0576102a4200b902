#include "surface_sides.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <tbb/parallel_for.h>

#include "mesh_topology.h"

namespace vdbops {
namespace {

/// × voxel: probes this near a hole's rim are left out (the cap takes over there). Half a
/// voxel, not one: a range scan's input → parts p95 0.126 → 0.110 mm, the other open scans the
/// same (session 31).
constexpr double kRimGap = 0.5;

/// The sides of the triangles marked in @p test (trust.rim_corners already set).
void probe_sides(const TriangleIndex& input, const SdfGrid& sdf, const std::vector<char>& test,
                 SurfaceTrust& trust) {
  const TriangleMesh& mesh = input.mesh();
  const size_t nt = mesh.triangles.size();
  const double h = sdf.voxel_size(), off = 0.75 * h;

  // Probe pairs, sampled in parallel a block of triangles at a time (a scan's million
  // triangles would hold a few hundred MB of probes at once).
  constexpr size_t kBlock = 1 << 16;
  std::vector<Vec3> probes;
  std::vector<size_t> first;
  for (size_t t0 = 0; t0 < nt; t0 += kBlock) {
    const size_t t1 = std::min(nt, t0 + kBlock);
    probes.clear();
    first.assign(t1 - t0 + 1, 0);
    for (size_t t = t0; t < t1; ++t) {
      first[t - t0] = probes.size();
      if (!test[t]) continue;
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const Vec3 n = cross(b - a, c - a);
      const double len = norm(n);
      if (!(len > 1e-12)) continue;
      const Vec3 d = n * (off / len);
      const uint8_t rim = trust.rim_corners[t];
      // Probes keep ¾ voxel (or half the inradius) off the triangle's edges: across a convex
      // crease of the input the level set is rounded, and the inward probe would miss it.
      const double ab = norm(b - a), bc = norm(c - b), ca = norm(a - c);
      const double inset = std::min(off, 0.5 * len / (ab + bc + ca));
      auto probe = [&](const Vec3& q) {
        // Beside a hole's rim the cap takes over: no crossing to expect there.
        for (int v = 0; v < 3; ++v)
          if ((rim >> v & 1) && norm(q - mesh.vertices[tri[v]]) < kRimGap * h) return;
        for (int e = 0; e < 3; ++e)
          if ((rim >> e & 1) && (rim >> ((e + 1) % 3) & 1)) {
            const Vec3 &u = mesh.vertices[tri[e]], &w = mesh.vertices[tri[(e + 1) % 3]];
            const double s = std::clamp(dot(q - u, w - u) / dot(w - u, w - u), 0.0, 1.0);
            if (norm(q - (u + (w - u) * s)) < kRimGap * h) return;
          }
        probes.push_back(q + d);
        probes.push_back(q - d);
      };
      probe((a + b + c) / 3.0);  // always clear of the inset
      const int m = 1 + int(std::max({ab, bc, ca}) / h);
      for (int j = 0; j <= m; ++j)
        for (int k = 0; j + k <= m; ++k) {
          const Vec3 q = a + (b - a) * (double(j) / m) + (c - a) * (double(k) / m);
          // (Distances to the edges' lines: twice the sub-triangle's area over the edge.)
          if (norm(cross(b - a, q - a)) >= inset * ab && norm(cross(c - b, q - b)) >= inset * bc &&
              norm(cross(a - c, q - c)) >= inset * ca)
            probe(q);
        }
    }
    first[t1 - t0] = probes.size();
    const std::vector<double> phi = sdf.sample(probes);
    for (size_t t = t0; t < t1; ++t) {
      const size_t b = first[t - t0], e = first[t - t0 + 1];
      if (b == e) continue;
      size_t out = 0, in = 0;
      for (size_t i = b; i < e; i += 2) {
        out += phi[i] > 0 && phi[i + 1] < 0;
        in += phi[i] < 0 && phi[i + 1] > 0;
      }
      const size_t pairs = (e - b) / 2;
      trust.side[t] = out == pairs ? 1 : in == pairs ? -1 : 0;
    }
  }
  // One sheet only: from ¾ voxel off the centroid on either side, nothing of the input nearer
  // than the triangle itself (a concave crease's other face can be, within ¾ voxel of it).
  tbb::parallel_for(size_t(0), nt, [&](size_t t) {
    if (trust.side[t] == 0) return;
    const auto& tri = mesh.triangles[t];
    const Vec3 c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    const Vec3 d = input.face_normal(uint32_t(t)) * off;
    if (input.closest(c + d, off).distance < 0.9 * off ||
        input.closest(c - d, off).distance < 0.9 * off)
      trust.side[t] = 0;
  });
  trust.trusted =
      size_t(std::count_if(trust.side.begin(), trust.side.end(), [](signed char c) { return c; }));
}

}  // namespace

SurfaceTrust surface_sides(const TriangleIndex& input, const SdfGrid& sdf) {
  const TriangleMesh& mesh = input.mesh();
  const size_t nt = mesh.triangles.size();
  SurfaceTrust trust;
  trust.side.assign(nt, 0);
  trust.rim_corners.assign(nt, 0);
  if (sdf.empty()) return trust;
  // Rim corners: ends of edges without exactly two faces, the vertices welded by position.
  const std::vector<uint32_t> rep = weld_map(mesh);
  TriangleMesh welded;
  welded.triangles.reserve(nt);
  for (const auto& t : mesh.triangles)
    welded.triangles.push_back({rep[t[0]], rep[t[1]], rep[t[2]]});
  std::vector<char> rough(mesh.vertices.size(), 0);
  for (const auto& [a, b] : rough_edges(welded)) rough[a] = rough[b] = 1;
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (rough[rep[mesh.triangles[t][k]]]) trust.rim_corners[t] |= uint8_t(1 << k);
  probe_sides(input, sdf, std::vector<char>(nt, 1), trust);
  return trust;
}

SurfaceTrust surface_sides_within(const TriangleIndex& input, const SdfGrid& sdf,
                                  const SurfaceTrust& whole, const Box3& within) {
  const TriangleMesh& mesh = input.mesh();
  const size_t nt = mesh.triangles.size();
  SurfaceTrust trust;
  trust.side.assign(nt, 0);
  trust.rim_corners = whole.rim_corners;
  if (sdf.empty()) return trust;
  std::vector<char> test(nt, 0);
  tbb::parallel_for(size_t(0), nt, [&](size_t t) {
    Box3 b;
    for (uint32_t v : mesh.triangles[t]) b.add(mesh.vertices[v]);
    test[t] = b.overlaps(within);
  });
  probe_sides(input, sdf, test, trust);
  return trust;
}

}  // namespace vdbops
