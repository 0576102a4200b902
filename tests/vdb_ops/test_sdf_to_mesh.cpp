#include <catch2/catch.hpp>

#include "test_common.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_from_function.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;

TEST_CASE("sdf_to_mesh: closed, manifold, outward, no degenerate faces", "[vdb_ops]") {
  const double adaptivity = GENERATE(0.0, 0.5);
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  // Two boxes touching along an edge: the hardest case for a surface extractor.
  TriangleMesh m = test::box_mesh({0, 0, 0}, {20, 20, 20});
  append(m, test::box_mesh({20, 20, 0}, {40, 40, 20}));
  p.winding_number_sign = true;
  const TriangleMesh out = sdf_to_mesh(mesh_to_sdf(m, p), {adaptivity});
  const MeshTopology t = analyze_topology(out);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(16000.0).epsilon(0.02));
}

TEST_CASE("sdf_to_mesh: adaptivity reduces the triangle count on flat faces", "[vdb_ops]") {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  const SdfGrid sdf = mesh_to_sdf(test::box_mesh({0, 0, 0}, {20, 20, 20}), p);
  const size_t uniform = sdf_to_mesh(sdf, {0.0}).triangles.size();
  const size_t adaptive = sdf_to_mesh(sdf, {0.8}).triangles.size();
  CHECK(adaptive < uniform / 2);
}

TEST_CASE("sdf_to_mesh: the default adaptivity (0.001) merges flat faces, keeps curved volume",
          "[vdb_ops]") {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  const SdfGrid box = mesh_to_sdf(test::box_mesh({0, 0, 0}, {20, 20, 20}), p);
  const TriangleMesh flat = sdf_to_mesh(box, {0.001});
  CHECK(flat.triangles.size() < sdf_to_mesh(box, {0.0}).triangles.size() / 4);
  CHECK(analyze_topology(flat).closed_manifold_oriented());
  const SdfGrid torus = mesh_to_sdf(test::torus_mesh(20, 8), p);
  const TriangleMesh uniform = sdf_to_mesh(torus, {0.0}), merged = sdf_to_mesh(torus, {0.001});
  const MeshTopology t = analyze_topology(merged);
  CHECK(t.closed_manifold_oriented());
  CHECK(merged.triangles.size() < uniform.triangles.size());
  CHECK(t.signed_volume == Approx(analyze_topology(uniform).signed_volume).epsilon(0.001));
}

TEST_CASE("sdf_to_mesh: empty grid gives an empty mesh", "[vdb_ops]") {
  CHECK(sdf_to_mesh(SdfGrid{}).triangles.empty());
}

TEST_CASE("sdf_to_mesh: fine boxes keep the base adaptivity, the rest is meshed coarser",
          "[vdb_ops]") {
  MeshToSdfParams p;
  p.voxel_size = 0.4;
  const SdfGrid torus = mesh_to_sdf(test::torus_mesh(20, 8), p);
  const Box3 fine{{10, -10, -10}, {30, 10, 10}};  // one side of the ring
  const auto inside = [&](const TriangleMesh& m) {
    size_t n = 0;
    for (const auto& t : m.triangles) {
      const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) * (1.0 / 3);
      n += c.x > fine.lo.x + 1 && c.x < fine.hi.x - 1 && c.y > fine.lo.y + 1 && c.y < fine.hi.y - 1;
    }
    return n;
  };
  const TriangleMesh base = sdf_to_mesh(torus, {0.001});
  const TriangleMesh mixed = sdf_to_mesh(torus, {0.001}, 0.05, {fine});
  const MeshTopology t = analyze_topology(mixed);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(analyze_topology(base).signed_volume).epsilon(0.01));
  INFO("triangles " << base.triangles.size() << " -> " << mixed.triangles.size() << ", in the box "
                    << inside(base) << " -> " << inside(mixed));
  CHECK(mixed.triangles.size() < 0.8 * double(base.triangles.size()));
  CHECK(double(inside(mixed)) > 0.95 * double(inside(base)));
  // Without boxes, or with a far adaptivity no larger, it is the plain meshing.
  CHECK(sdf_to_mesh(torus, {0.001}, 0.05, {}).triangles.size() == base.triangles.size());
}
