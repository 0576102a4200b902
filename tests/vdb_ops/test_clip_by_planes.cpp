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

TEST_CASE("clip_by_planes: a wedge between two cuts leaves no solid beyond them", "[vdb_ops]") {
  // A 340 × 300 × 300 mm box at 1 mm holds 128³-voxel inside tiles (the one at x 170–298,
  // y and z 150–278 mm here). Two cuts whose kept wedge has its apex at x = 320 both cross that
  // tile: no single cut has the whole tile beyond it, yet none of it is kept. Left inside, it was
  // a solid without a surface, and a connector pocket cut near its corner opened the part (the
  // merged range scans at 0.7 mm).
  MeshToSdfParams p;
  p.voxel_size = 1.0;
  const SdfGrid box = mesh_to_sdf(box_mesh({0, 0, 0}, {340, 300, 300}), p);
  const Vec3 a = normalized(Vec3(-1, 1, 0)), b = normalized(Vec3(1, 1, 0));
  // Kept: y ≤ x − 106 and y ≥ 534 − x.
  const std::vector<HalfSpace> keep{{Plane{a, dot(a, Vec3(106, 0, 0))}, 1},
                                    {Plane{b, dot(b, Vec3(534, 0, 0))}, -1}};
  const SdfGrid part = clip_by_planes(box, keep);
  std::vector<Vec3> beyond;
  for (double x = 172; x < 297; x += 4)
    for (double y = 152; y < 277; y += 4)
      for (double z = 152; z < 277; z += 16) beyond.emplace_back(x, y, z);
  size_t inside = 0;
  for (double v : part.sample(beyond)) inside += v < 0;
  CHECK(inside == 0);
  // The kept wedge: x from 320 to 340, a triangle 40 mm across at x = 340, 300 mm high.
  CHECK(part.volume() == Approx(20.0 * 40 / 2 * 300).epsilon(0.03));
  CHECK(analyze_topology(sdf_to_mesh(part)).closed_manifold_oriented());
}
