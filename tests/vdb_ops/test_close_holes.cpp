#include <catch2/catch.hpp>

#include "test_common.h"
#include "vdb_ops/close_holes.h"

using vdbops::TriangleMesh;
using vdbops::Vec3;

namespace {

/// The box without the two faces of its +z side.
TriangleMesh open_box(const Vec3& lo, const Vec3& hi) {
  const TriangleMesh m = vdbops::weld_exact(test::subdivided(vdbops::box_mesh(lo, hi), 2));
  TriangleMesh open;
  open.vertices = m.vertices;
  for (const auto& t : m.triangles)
    if (m.vertices[t[0]].z != hi.z || m.vertices[t[1]].z != hi.z || m.vertices[t[2]].z != hi.z)
      open.triangles.push_back(t);
  return open;
}

}  // namespace

TEST_CASE("close_holes: a box's missing side comes back flat, volume and every face exact",
          "[vdb_ops]") {
  const TriangleMesh open = open_box({0, 0, 0}, {10, 10, 10});
  REQUIRE(vdbops::analyze_topology(open).boundary_edges > 0);
  const vdbops::ClosedHoles c = vdbops::close_holes(open);
  INFO(c.why_not);
  REQUIRE(c.why_not.empty());
  CHECK(c.holes == 1);
  CHECK(c.patch_area_mm2 == Approx(100).epsilon(1e-12));
  const vdbops::MeshTopology t = vdbops::analyze_topology(c.mesh);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(1000).epsilon(1e-12));
  // The input's faces are kept as they were; the patch is new faces on z = 10 only.
  REQUIRE(c.mesh.triangles.size() == open.triangles.size() + c.patch_triangles);
  for (size_t f = open.triangles.size(); f < c.mesh.triangles.size(); ++f)
    for (uint32_t v : c.mesh.triangles[f]) CHECK(c.mesh.vertices[v].z == 10);
}

TEST_CASE("close_holes: a sphere's hole is capped inside the sphere, close to its volume",
          "[vdb_ops]") {
  const TriangleMesh sphere = test::icosphere(20, 4);
  const TriangleMesh open = test::punch_hole(sphere, {0, 0, 20}, 6);
  const vdbops::ClosedHoles c = vdbops::close_holes(open);
  INFO(c.why_not);
  REQUIRE(c.why_not.empty());
  CHECK(c.holes == 1);
  const vdbops::MeshTopology t = vdbops::analyze_topology(c.mesh);
  CHECK(t.closed_manifold_oriented());
  // The cap is a little flatter than the missing piece of sphere (a spherical cap of about
  // 6 mm radius on a 20 mm sphere: under 1 % of its volume).
  const double full = vdbops::signed_volume(sphere);
  CHECK(t.signed_volume < full);
  CHECK(t.signed_volume > 0.99 * full);
}

TEST_CASE("close_holes: a pinched vertex is split, flipped faces are turned", "[vdb_ops]") {
  // Two cubes that share one corner: closed, but that corner has two fans.
  TriangleMesh two = vdbops::box_mesh({0, 0, 0}, {10, 10, 10});
  vdbops::append(two, vdbops::box_mesh({10, 10, 10}, {20, 20, 20}));
  REQUIRE(vdbops::analyze_topology(two).nonmanifold_vertices == 1);
  vdbops::ClosedHoles c = vdbops::close_holes(two);
  INFO(c.why_not);
  REQUIRE(c.why_not.empty());
  CHECK(c.split_vertices == 1);
  CHECK(c.holes == 0);
  vdbops::MeshTopology t = vdbops::analyze_topology(c.mesh);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(2000).epsilon(1e-4));  // the copy is nudged a micron in
  // One face of an open box turned over: turned back, then the hole closed.
  TriangleMesh flipped = open_box({0, 0, 0}, {10, 10, 10});
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  c = vdbops::close_holes(flipped);
  REQUIRE(c.why_not.empty());
  CHECK(c.flipped_faces == 1);
  t = vdbops::analyze_topology(c.mesh);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(1000).epsilon(1e-12));
}

TEST_CASE("close_holes: a crack of rounding is welded shut, a wider gap is a hole", "[vdb_ops]") {
  // The top of a cube on copies of its corners 5 µm off: four cracks along its rim.
  auto cracked = [](double gap) {
    TriangleMesh m = vdbops::box_mesh({0, 0, 0}, {10, 10, 10});
    const uint32_t n = uint32_t(m.vertices.size());
    for (uint32_t v = 0; v < n; ++v) m.vertices.push_back(m.vertices[v] + Vec3(gap, 0, 0));
    for (auto& t : m.triangles)
      if (m.vertices[t[0]].z == 10 && m.vertices[t[1]].z == 10 && m.vertices[t[2]].z == 10)
        for (uint32_t& v : t) v += n;
    return m;
  };
  vdbops::ClosedHoles c = vdbops::close_holes(cracked(5e-6));
  INFO(c.why_not);
  REQUIRE(c.why_not.empty());
  CHECK(c.welded == 4);
  CHECK(c.holes == 0);
  vdbops::MeshTopology t = vdbops::analyze_topology(c.mesh);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(1000).epsilon(1e-6));
  // 0.1 mm apart is no rounding: an open box and a loose lid (a sheet: its patch would lie
  // back on it).
  c = vdbops::close_holes(cracked(0.1));
  CHECK(c.welded == 0);
  CHECK_THAT(c.why_not, Catch::Contains("fold 180"));
}

TEST_CASE("close_holes: a T-junction is zipped, a face of no area dropped and its crack zipped",
          "[vdb_ops]") {
  // A cube whose face (0, 2, 3) is split at the middle of edge 0-2; the face across that edge
  // is not: a crack along the line 0 - M - 2.
  TriangleMesh t = vdbops::box_mesh({0, 0, 0}, {10, 10, 10});
  REQUIRE(t.triangles[0] == (std::array<uint32_t, 3>{0, 2, 3}));
  const uint32_t mid = uint32_t(t.vertices.size());
  t.vertices.push_back((t.vertices[0] + t.vertices[2]) * 0.5);
  t.triangles[0] = {0, mid, 3};
  t.triangles.push_back({mid, 2, 3});
  vdbops::ClosedHoles c = vdbops::close_holes(t);
  INFO(c.why_not);
  REQUIRE(c.why_not.empty());
  CHECK(c.zipped == 1);
  CHECK(c.holes == 0);
  vdbops::MeshTopology topo = vdbops::analyze_topology(c.mesh);
  CHECK(topo.closed_manifold_oriented());
  CHECK(topo.signed_volume == Approx(1000).epsilon(1e-12));
  // The same crack closed by a face of no area: closed, but not sound until it goes.
  t.triangles.push_back({0, 2, mid});
  REQUIRE(vdbops::analyze_topology(t).closed());
  REQUIRE(vdbops::analyze_topology(t).degenerate_faces == 1);
  c = vdbops::close_holes(t);
  REQUIRE(c.why_not.empty());
  CHECK(c.dropped == 1);
  CHECK(c.zipped == 1);
  topo = vdbops::analyze_topology(c.mesh);
  CHECK(topo.closed_manifold_oriented());
  CHECK(topo.signed_volume == Approx(1000).epsilon(1e-12));
}

TEST_CASE("close_holes: sheets, patches through the surface and non-manifold edges are refused",
          "[vdb_ops]") {
  // A half sphere is a sheet: its "hole" is as large as itself.
  const TriangleMesh sphere = test::icosphere(20, 3);
  TriangleMesh half;
  half.vertices = sphere.vertices;
  for (const auto& t : sphere.triangles)
    if (sphere.vertices[t[0]].z + sphere.vertices[t[1]].z + sphere.vertices[t[2]].z > 0)
      half.triangles.push_back(t);
  vdbops::ClosedHoles c = vdbops::close_holes(half);
  CHECK_THAT(c.why_not, Catch::Contains("of the surface"));
  CHECK(c.mesh.triangles.empty());
  // A closed bar standing up through the open side: the lid would cut it.
  TriangleMesh pierced = open_box({0, 0, 0}, {10, 10, 10});
  vdbops::append(pierced, vdbops::box_mesh({4, 4, 5}, {6, 6, 15}));
  c = vdbops::close_holes(pierced);
  CHECK_THAT(c.why_not, Catch::Contains("pass through the surface"));
  // Three faces on one edge.
  TriangleMesh fin = vdbops::box_mesh({0, 0, 0}, {10, 10, 10});
  fin.vertices.push_back({5, -5, 0});
  fin.triangles.push_back({0, 1, uint32_t(fin.vertices.size() - 1)});
  c = vdbops::close_holes(fin);
  CHECK_THAT(c.why_not, Catch::Contains("three or more faces"));
}
