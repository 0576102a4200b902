#include <catch2/catch.hpp>

#include <cmath>

#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;

TEST_CASE("clip_by_planes: snapping a thin wedge between two cuts keeps it manifold", "[vdb_ops]") {
  // Two cut faces at a small angle meet in a wedge thinner than a voxel: vertices of both faces
  // lie within the snap tolerance of both planes and would land on one another (on the igea
  // bust at 1 m this made a part with 18 non-manifold edges).
  const double angle = GENERATE(0.02, 0.05, 0.1, 0.3);
  MeshToSdfParams p;
  p.voxel_size = 1.0;
  const SdfGrid box = mesh_to_sdf(box_mesh({0, 0, 0}, {40, 40, 40}), p);
  const Vec3 tilted = normalized(Vec3(-std::sin(angle), 0, std::cos(angle)));
  // Below z = 20.5 (midway between lattice planes) and above the tilted plane through x = 5.
  const std::vector<HalfSpace> keep{{Plane{Vec3(0, 0, 1), 20.5}, 1},
                                    {Plane{tilted, dot(tilted, Vec3(5, 0, 20))}, -1}};
  TriangleMesh mesh = sdf_to_mesh(clip_by_planes(box, keep), {0.001});
  REQUIRE(analyze_topology(mesh).closed_manifold_oriented());
  const size_t moved = snap_to_planes(mesh, box, keep, 0.5);
  CHECK(moved > 100);
  const MeshTopology t = analyze_topology(mesh);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.degenerate_faces == 0);
  // The faces are flat where the snap could go: every vertex near a plane is on it or was left
  // within the tolerance.
  for (const Vec3& v : mesh.vertices)
    for (const HalfSpace& hs : keep) CHECK(hs.distance(v) < 0.5 + 1e-9);
}
