#include "triangle_mesh.h"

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

void append(TriangleMesh& a, const TriangleMesh& b) {
  const auto base = static_cast<uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  a.triangles.reserve(a.triangles.size() + b.triangles.size());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace vdbops
