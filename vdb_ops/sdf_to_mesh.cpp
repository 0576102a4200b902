#include "sdf_to_mesh.h"

#include <openvdb/tools/VolumeToMesh.h>

#include "detail/openvdb_grid.h"
#include "mesh_topology.h"

namespace vdbops {

TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params) {
  TriangleMesh out;
  if (sdf.empty()) return out;
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(vdb_grid(sdf), points, tris, quads, 0.0, params.adaptivity,
                               /*relaxDisorientedTriangles=*/true);
  out.vertices.reserve(points.size());
  for (const auto& p : points) out.vertices.emplace_back(p.x(), p.y(), p.z());
  out.triangles.reserve(tris.size() + 2 * quads.size());
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a == b || b == c || a == c) return;
    // volumeToMesh winds faces inward-facing for level sets; flip to outward.
    out.triangles.push_back({a, c, b});
  };
  for (const auto& t : tris) add(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    const Vec3 &a = out.vertices[q[0]], &b = out.vertices[q[1]], &c = out.vertices[q[2]],
               &d = out.vertices[q[3]];
    if (dot(a - c, a - c) <= dot(b - d, b - d)) {
      add(q[0], q[1], q[2]);
      add(q[0], q[2], q[3]);
    } else {
      add(q[0], q[1], q[3]);
      add(q[1], q[2], q[3]);
    }
  }
  // volumeToMesh can emit coincident points with distinct indices (where the surface passes
  // through a lattice point); merging them removes the zero-area faces they make.
  return weld_exact(out);
}

}  // namespace vdbops
