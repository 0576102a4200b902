#include "triangle_mesh.h"

#include <cmath>

namespace vdbops {

Box3 bounds(const TriangleMesh& mesh) {
  Box3 box;
  for (const Vec3& p : mesh.vertices) box.add(p);
  return box;
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    area += 0.5 * norm(cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a));
  }
  return area;
}

double signed_volume(const TriangleMesh& mesh) {
  // Relative to the box centre, so that far-off coordinates do not cancel catastrophically.
  const Vec3 c = bounds(mesh).center();
  double vol = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - c, b = mesh.vertices[t[1]] - c,
               d = mesh.vertices[t[2]] - c;
    vol += dot(a, cross(b, d));
  }
  return vol / 6.0;
}

size_t remove_unreferenced_vertices(TriangleMesh& mesh) {
  std::vector<uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t) remap[v] = 0;
  uint32_t next = 0;
  for (size_t i = 0; i < remap.size(); ++i)
    if (remap[i] == 0) {
      remap[i] = next;
      mesh.vertices[next++] = mesh.vertices[i];
    }
  const size_t removed = mesh.vertices.size() - next;
  mesh.vertices.resize(next);
  for (auto& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v];
  return removed;
}

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh b;
  for (int i = 0; i < 8; ++i)
    b.vertices.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    b.triangles.push_back({f[0], f[1], f[2]});
    b.triangles.push_back({f[0], f[2], f[3]});
  }
  return b;
}

void append(TriangleMesh& a, const TriangleMesh& b) {
  const auto base = static_cast<uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  a.triangles.reserve(a.triangles.size() + b.triangles.size());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

uint64_t plane_mask(const Vec3& p, const std::vector<HalfSpace>& cell, double tol) {
  uint64_t m = 0;
  for (size_t k = 0; k < cell.size() && k < 64; ++k)
    if (std::abs(cell[k].distance(p)) <= tol) m |= uint64_t(1) << k;
  return m;
}

std::vector<uint64_t> face_plane_masks(const TriangleMesh& mesh,
                                       const std::vector<uint64_t>& vertex_masks) {
  std::vector<uint64_t> out(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    out[t] = vertex_masks[tri[0]] & vertex_masks[tri[1]] & vertex_masks[tri[2]];
  }
  return out;
}

}  // namespace vdbops
