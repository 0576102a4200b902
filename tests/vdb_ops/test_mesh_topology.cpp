#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <random>
#include <utility>

#include "test_common.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sort_by_vertex.h"

using namespace vdbops;

TEST_CASE("mesh_topology: closed box is clean", "[vdb_ops]") {
  const auto t = analyze_topology(test::box_mesh({0, 0, 0}, {1, 2, 3}));
  CHECK(t.triangles == 12);
  CHECK(t.vertices == 8);
  CHECK(t.boundary_edges == 0);
  CHECK(t.nonmanifold_edges == 0);
  CHECK(t.inconsistent_edges == 0);
  CHECK(t.nonmanifold_vertices == 0);
  CHECK(t.degenerate_faces == 0);
  CHECK(t.duplicate_faces == 0);
  CHECK(t.shells == 1);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.signed_volume == Approx(6.0));
}

TEST_CASE("mesh_topology: defects are counted", "[vdb_ops]") {
  auto box = test::box_mesh({0, 0, 0}, {1, 1, 1});
  SECTION("open: one face removed leaves a square hole of 4 edges") {
    box.triangles.pop_back();
    box.triangles.pop_back();
    const auto t = analyze_topology(box);
    CHECK(t.boundary_edges == 4);
    CHECK_FALSE(t.closed());
  }
  SECTION("flipped face: its three edges disagree with their neighbours") {
    std::swap(box.triangles[0][1], box.triangles[0][2]);
    const auto t = analyze_topology(box);
    CHECK(t.closed());
    CHECK(t.inconsistent_edges == 3);
    CHECK_FALSE(t.closed_manifold_oriented());
  }
  SECTION("duplicate face makes three non-manifold edges") {
    box.triangles.push_back(box.triangles[3]);
    const auto t = analyze_topology(box);
    CHECK(t.duplicate_faces == 1);
    CHECK(t.nonmanifold_edges == 3);
  }
  SECTION("degenerate face") {
    box.triangles.push_back({0, 0, 1});
    box.vertices.push_back({0.5, 0, 0});  // collinear with 0 and 1
    box.triangles.push_back({0, 1, uint32_t(box.vertices.size() - 1)});
    CHECK(analyze_topology(box).degenerate_faces == 2);
  }
  SECTION("two boxes sharing an edge: one non-manifold edge, one shell") {
    append(box, test::box_mesh({1, 1, 0}, {2, 2, 1}));
    const auto t = analyze_topology(box);
    CHECK(t.nonmanifold_edges == 1);
    CHECK(t.shells == 1);
  }
  SECTION("two boxes sharing a corner: one pinched vertex") {
    append(box, test::box_mesh({1, 1, 1}, {2, 2, 2}));
    const auto t = analyze_topology(box);
    CHECK(t.nonmanifold_edges == 0);
    CHECK(t.nonmanifold_vertices == 1);
    CHECK_FALSE(t.closed_manifold_oriented());
  }
  SECTION("unwelded soup is judged by position") {
    const auto t = analyze_topology(test::unweld(box));
    CHECK(t.closed_manifold_oriented());
    CHECK(t.vertices == 8);
  }
  SECTION("two separate boxes are two shells") {
    append(box, test::box_mesh({3, 3, 3}, {4, 4, 4}));
    CHECK(analyze_topology(box).shells == 2);
  }
}

TEST_CASE("mesh_topology: orient_consistently repairs flipped faces and inverted shells",
          "[vdb_ops]") {
  auto sphere = test::flip_random_faces(test::icosphere(10, 3), 0.3, 7);
  CHECK(analyze_topology(sphere).inconsistent_edges > 0);
  const auto fixed = orient_consistently(weld_exact(sphere));
  const auto t = analyze_topology(fixed);
  CHECK(t.inconsistent_edges == 0);
  CHECK(t.signed_volume > 0);
  // A fully inverted shell comes back outward.
  auto inverted = test::flip_random_faces(test::icosphere(5, 2), 1.0, 1);
  CHECK(signed_volume(inverted) < 0);
  CHECK(signed_volume(orient_consistently(weld_exact(inverted))) > 0);
}

TEST_CASE("mesh_topology: open_edges finds the rim of a hole", "[vdb_ops]") {
  auto box = test::box_mesh({0, 0, 0}, {1, 1, 1});
  CHECK(open_edges(box).empty());
  box.triangles.pop_back();
  CHECK(open_edges(box).size() == 3);
}

TEST_CASE("mesh_topology: micron slivers are collapsed, the mesh stays closed", "[vdb_ops]") {
  // An icosphere with one vertex moved to within 1e-11 mm of a neighbour: the two faces on that
  // edge have (numerically) zero area, as marching cubes sometimes leaves.
  vdbops::TriangleMesh m = test::icosphere(10, 3);
  const auto& t = m.triangles[0];
  m.vertices[t[1]] = m.vertices[t[0]] + (m.vertices[t[1]] - m.vertices[t[0]]) * 1e-12;
  const vdbops::MeshTopology before = vdbops::analyze_topology(m);
  CHECK(before.degenerate_faces == 2);
  const vdbops::TriangleMesh fixed = vdbops::remove_degenerate_faces(m, 1e-9);
  const vdbops::MeshTopology after = vdbops::analyze_topology(fixed);
  CHECK(after.degenerate_faces == 0);
  CHECK(after.closed_manifold_oriented());
  CHECK(fixed.triangles.size() == m.triangles.size() - 2);
  CHECK(after.signed_volume == Approx(before.signed_volume).epsilon(1e-6));
}

TEST_CASE("sort_by_vertex: the same order as std::sort, ties included",
          "[vdb_ops][mesh_topology]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> vertex(0, 99), other(0, 9);
  std::vector<std::pair<uint32_t, uint32_t>> items(5000);
  for (auto& it : items) it = {vertex(rng), other(rng)};  // many equal pairs
  std::vector<std::pair<uint32_t, uint32_t>> expected = items;
  std::sort(expected.begin(), expected.end());
  sort_by_vertex(
      items, 100, [](const std::pair<uint32_t, uint32_t>& p) { return p.first; },
      std::less<std::pair<uint32_t, uint32_t>>());
  CHECK(items == expected);
}
