#include "simplify_mesh.h"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside libstdc++ when
// optimised (a false positive in third-party templates, instantiated only in this file).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

namespace chopper {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

}  // namespace

vdbops::TriangleMesh simplify_mesh(const vdbops::TriangleMesh& mesh, const SimplifyParams& params) {
  if (mesh.triangles.size() <= params.target_triangles) return mesh;
  OMesh m;
  std::vector<OMesh::VertexHandle> handles;
  handles.reserve(mesh.vertices.size());
  for (const vdbops::Vec3& v : mesh.vertices) handles.push_back(m.add_vertex({v.x, v.y, v.z}));
  size_t refused = 0;
  for (const auto& t : mesh.triangles)
    if (!m.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) ++refused;
  // A face OpenMesh cannot take (a non-manifold configuration) would leave a hole in the copy.
  if (refused > 0) return mesh;
  m.request_face_normals();
  m.update_face_normals();
  // The heap decimater (the cheapest collapse first): deterministic and safe to run on several
  // meshes at once. (The multiple-choice one is faster on large inputs, but samples with the
  // C library's rand(), shared by every thread: kits came out different with -j 1 and -j 2.)
  // Quadric collapses, none turning a face further than the bound.
  OpenMesh::Decimater::DecimaterT<OMesh> decimater(m);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(flipping);
  decimater.module(quadric).unset_max_err();
  decimater.module(flipping).set_max_normal_deviation(params.max_normal_change_deg);
  if (!decimater.initialize() || decimater.decimate_to_faces(0, params.target_triangles) == 0)
    return mesh;
  m.garbage_collection();
  vdbops::TriangleMesh out;
  out.vertices.reserve(m.n_vertices());
  for (const auto v : m.vertices()) {
    const OMesh::Point& p = m.point(v);
    out.vertices.emplace_back(p[0], p[1], p[2]);
  }
  out.triangles.reserve(m.n_faces());
  for (const auto f : m.faces()) {
    std::array<uint32_t, 3> tri{};
    int k = 0;
    for (const auto v : m.fv_range(f)) tri[k++] = uint32_t(v.idx());
    out.triangles.push_back(tri);
  }
  return out;
}

}  // namespace chopper
