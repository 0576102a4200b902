#include "sdf_to_mesh.h"

#include <openvdb/tools/VolumeToMesh.h>

#include "detail/openvdb_grid.h"
#include "mesh_topology.h"

namespace vdbops {

namespace {

/// volumeToMesh's output as our triangles: outward, quads split, coincident points merged.
TriangleMesh triangles_of(const std::vector<openvdb::Vec3s>& points,
                          const std::vector<openvdb::Vec3I>& tris,
                          const std::vector<openvdb::Vec4I>& quads, double voxel) {
  TriangleMesh out;
  out.vertices.reserve(points.size());
  for (const auto& p : points) out.vertices.emplace_back(p.x(), p.y(), p.z());
  out.triangles.reserve(tris.size() + 2 * quads.size());
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a == b || b == c || a == c) return;
    // volumeToMesh winds faces inward-facing for level sets; flip to outward.
    out.triangles.push_back({a, c, b});
  };
  for (const auto& t : tris) add(t[0], t[1], t[2]);
  auto area2 = [&](uint32_t a, uint32_t b, uint32_t c) {
    const Vec3& p = out.vertices[a];
    return norm(cross(out.vertices[b] - p, out.vertices[c] - p));
  };
  for (const auto& q : quads) {
    // Split along the shorter diagonal, unless that leaves a zero-area triangle (three
    // collinear corners) and the other diagonal does not.
    const double ac =
        dot(out.vertices[q[0]] - out.vertices[q[2]], out.vertices[q[0]] - out.vertices[q[2]]);
    const double bd =
        dot(out.vertices[q[1]] - out.vertices[q[3]], out.vertices[q[1]] - out.vertices[q[3]]);
    const double min_ac = std::min(area2(q[0], q[1], q[2]), area2(q[0], q[2], q[3]));
    const double min_bd = std::min(area2(q[0], q[1], q[3]), area2(q[1], q[2], q[3]));
    const bool use_ac = (min_ac > 0) == (min_bd > 0) ? ac <= bd : min_ac > 0;
    if (use_ac) {
      add(q[0], q[1], q[2]);
      add(q[0], q[2], q[3]);
    } else {
      add(q[0], q[1], q[3]);
      add(q[1], q[2], q[3]);
    }
  }
  // Where the surface passes through a lattice point volumeToMesh emits coincident or nearly
  // coincident points; merging them removes the zero-area faces they make.
  return collapse_short_edges(out, 1e-4 * voxel);
}

}  // namespace

TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params) {
  if (sdf.empty()) return {};
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(vdb_grid(sdf), points, tris, quads, 0.0, params.adaptivity,
                               /*relaxDisorientedTriangles=*/true);
  return triangles_of(points, tris, quads, sdf.voxel_size());
}

TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params, double far_adaptivity,
                         const std::vector<Box3>& fine) {
  if (sdf.empty() || far_adaptivity <= params.adaptivity || fine.empty())
    return sdf_to_mesh(sdf, params);
  const openvdb::FloatGrid& grid = vdb_grid(sdf);
  // The multiplier of far_adaptivity: 1, and adaptivity / far_adaptivity over the fine boxes.
  openvdb::FloatGrid::Ptr scale = openvdb::FloatGrid::create(1.0f);
  scale->setTransform(grid.transform().copy());
  const openvdb::math::Transform& x = grid.transform();
  for (const Box3& b : fine) {
    const openvdb::Vec3d lo = x.worldToIndex(openvdb::Vec3d(b.lo.x, b.lo.y, b.lo.z));
    const openvdb::Vec3d hi = x.worldToIndex(openvdb::Vec3d(b.hi.x, b.hi.y, b.hi.z));
    scale->fill(openvdb::CoordBBox(openvdb::Coord::floor(lo), openvdb::Coord::ceil(hi)),
                float(params.adaptivity / far_adaptivity), true);
  }
  openvdb::tools::VolumeToMesh mesher(0.0, far_adaptivity, /*relaxDisorientedTriangles=*/true);
  mesher.setSpatialAdaptivity(scale);
  mesher(grid);
  std::vector<openvdb::Vec3s> points(mesher.pointList().get(),
                                     mesher.pointList().get() + mesher.pointListSize());
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  for (size_t n = 0; n < mesher.polygonPoolListSize(); ++n) {
    const openvdb::tools::PolygonPool& pool = mesher.polygonPoolList()[n];
    for (size_t i = 0; i < pool.numTriangles(); ++i) tris.push_back(pool.triangle(i));
    for (size_t i = 0; i < pool.numQuads(); ++i) quads.push_back(pool.quad(i));
  }
  return triangles_of(points, tris, quads, sdf.voxel_size());
}

}  // namespace vdbops
