#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_to_mesh.h"
#include "vdb_ops/snap_to_surface.h"

using namespace vdbops;

namespace {

TriangleMesh remeshed(const TriangleMesh& input, double h) {
  MeshToSdfParams p;
  p.voxel_size = h;
  return sdf_to_mesh(mesh_to_sdf(input, p), {});
}

/// Points along the 12 edges of the box [lo, hi], @p skip mm clear of the corners.
std::vector<Vec3> edge_points(const Vec3& lo, const Vec3& hi, double skip) {
  std::vector<Vec3> out;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 4; ++c) {
      Vec3 p = lo;
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      p[b] = c & 1 ? hi[b] : lo[b];
      p[d] = c & 2 ? hi[d] : lo[d];
      for (double t = lo[a] + skip; t <= hi[a] - skip; t += 0.1) {
        p[a] = t;
        out.push_back(p);
      }
    }
  return out;
}

double max_distance(const std::vector<Vec3>& points, const TriangleMesh& to) {
  const TriangleIndex index(to);
  double worst = 0;
  for (const Vec3& p : points) worst = std::max(worst, index.closest(p).distance);
  return worst;
}

}  // namespace

TEST_CASE("closest points: the index agrees with a search of every triangle",
          "[vdb_ops][closest_point]") {
  const TriangleMesh sphere = test::icosphere(20, 4);
  const TriangleIndex index(sphere);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-35, 35);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double brute = 1e300;
    for (const auto& t : sphere.triangles) {
      int f = 0;
      brute =
          std::min(brute, norm(closest_on_triangle(p, sphere.vertices[t[0]], sphere.vertices[t[1]],
                                                   sphere.vertices[t[2]], f) -
                               p));
    }
    const TriangleIndex::Hit h = index.closest(p);
    CHECK(h.distance == Approx(brute).margin(1e-9));
    // Within a reach: the same point, or none when it lies farther.
    const TriangleIndex::Hit near = index.closest(p, 2.0);
    if (brute <= 2.0)
      CHECK(near.distance == Approx(brute).margin(1e-9));
    else
      CHECK(!std::isfinite(near.distance));
  }
}

TEST_CASE("snapping: a cube remeshed at 1 mm gets its edges back, closed and manifold",
          "[vdb_ops][snap_to_surface]") {
  const Vec3 lo(-20.3, -15.7, -10.2), hi(19.6, 14.9, 12.45);  // off the lattice
  const TriangleMesh cube = box_mesh(lo, hi);
  const TriangleMesh mc = remeshed(cube, 1.0);
  const std::vector<Vec3> edges = edge_points(lo, hi, 1.5);
  const double before = max_distance(edges, mc);
  SnapParams p;
  p.reach = 1.0;
  p.tolerance = 0.01;
  const std::vector<Vec3> sharp = sharp_corners(cube);
  CHECK(sharp.size() == 8);
  p.corners = &sharp;
  SnapStats stats;
  const TriangleMesh snapped = snap_to_surface(mc, {}, TriangleIndex(cube), p, &stats);
  CHECK(stats.corners == 8);
  INFO("split " << stats.split_edges << " edges, reverted " << stats.reverted << " moves");
  const MeshTopology topo = analyze_topology(snapped);
  CHECK(topo.closed_manifold_oriented());
  CHECK(stats.moved > mc.vertices.size() / 2);
  const double after = max_distance(edges, snapped);
  INFO("edge deviation before " << before << " mm, after " << after << " mm");
  CHECK(before > 0.5);  // marching cubes rounds them
  CHECK(after < 0.02);  // the crease splits put the chords on the edges
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c)
    corners.emplace_back(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
  const double corner = max_distance(corners, snapped);
  INFO("corner deviation " << corner << " mm");
  CHECK(corner < 0.02);
  CHECK(signed_volume(snapped) == Approx(signed_volume(cube)).epsilon(0.002));
}

TEST_CASE("snapping: cut faces stay on their planes and frozen vertices stay put",
          "[vdb_ops][snap_to_surface]") {
  const TriangleMesh sphere = test::icosphere(20, 5);
  MeshToSdfParams mp;
  mp.voxel_size = 1.0;
  const SdfGrid grid = mesh_to_sdf(sphere, mp);
  HalfSpace cut;
  cut.plane = {Vec3(0, 0, 1), 3.3};
  cut.side = 1;  // z ≤ 3.3
  const std::vector<HalfSpace> cell{cut};
  TriangleMesh part = sdf_to_mesh(clip_by_planes(grid, cell), {});
  snap_to_planes(part, grid, cell, 0.5);
  SnapParams p;
  p.reach = 1.0;
  p.plane_tolerance = 1e-6;
  // Freeze everything near x > 15: it must not move.
  p.frozen = [](const Vec3& v) { return v.x > 15; };
  SnapStats stats;
  const TriangleMesh snapped = snap_to_surface(part, cell, TriangleIndex(sphere), p, &stats);
  CHECK(analyze_topology(snapped).closed_manifold_oriented());
  CHECK(stats.rim_moved > 0);
  size_t on_plane_before = 0, on_plane_after = 0;
  for (const Vec3& v : part.vertices) on_plane_before += std::abs(v.z - 3.3) < 1e-6;
  for (const Vec3& v : snapped.vertices) on_plane_after += std::abs(v.z - 3.3) < 1e-6;
  CHECK(on_plane_after >= on_plane_before);
  for (size_t i = 0; i < part.vertices.size(); ++i) {
    if (part.vertices[i].x > 15) CHECK(norm(snapped.vertices[i] - part.vertices[i]) == 0.0);
    CHECK(snapped.vertices[i].z <= 3.3 + 1e-6);
  }
  // The outer surface lies on the sphere (the icosphere's own faces), away from the frozen side.
  const TriangleIndex input(sphere);
  size_t outer = 0, on_input = 0;
  for (const Vec3& v : snapped.vertices)
    if (v.x < 14 && v.z < 3.3 - 1e-6) {
      ++outer;
      on_input += input.closest(v).distance < 1e-6;
    }
  INFO(on_input << " of " << outer << " outer vertices on the input; reverted " << stats.reverted);
  CHECK(double(on_input) > 0.99 * double(outer));
}

TEST_CASE("snapping: the ridges and apex of a slender pyramid are covered, closed and manifold",
          "[vdb_ops][snap_to_surface]") {
  // A 12 mm square base, apex 30 mm up: marching cubes at 1 mm cuts off the tip and rounds
  // the ridges, and the chords of the snapped surface run along the faces, not the ridges.
  TriangleMesh pyramid;
  pyramid.vertices = {
      {-6.1, -5.9, 0.3}, {5.9, -6.1, 0.3}, {6.1, 5.9, 0.3}, {-5.9, 6.1, 0.3}, {0.17, -0.23, 30.3}};
  pyramid.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  REQUIRE(analyze_topology(pyramid).closed_manifold_oriented());
  const TriangleMesh mc = remeshed(pyramid, 1.0);
  // Points along the four ridges where the pyramid is two voxels wide (5 mm below the apex)
  // down to 1 mm above the base.
  std::vector<Vec3> ridge;
  for (int k = 0; k < 4; ++k)
    for (double t = 5.0 / 30; t <= 29.0 / 30; t += 0.01)
      ridge.push_back(pyramid.vertices[4] + (pyramid.vertices[k] - pyramid.vertices[4]) * t);
  const std::vector<Vec3> sharp = sharp_corners(pyramid);
  const std::vector<std::array<Vec3, 2>> creases = sharp_creases(pyramid);
  CHECK(creases.size() == 8);  // the 4 ridges and the base's rim (not its diagonal)
  SnapParams p;
  p.reach = 1.0;
  p.tolerance = 0.03;
  p.corners = &sharp;
  const TriangleIndex input(pyramid);
  const TriangleMesh plain = snap_to_surface(mc, {}, input, p);
  p.creases = &creases;
  p.cover_tolerance = 0.05;
  SnapStats stats;
  const TriangleMesh covered = snap_to_surface(mc, {}, input, p, &stats);
  CHECK(analyze_topology(covered).closed_manifold_oriented());
  const double before = max_distance(ridge, plain), after = max_distance(ridge, covered);
  INFO("ridge deviation without coverage " << before << " mm, with " << after << " mm; split "
                                           << stats.split_edges);
  CHECK(before > 0.2);
  CHECK(after < 0.1);  // (two points low on the ridges miss by 0.09: a split there turned a face)
  CHECK(signed_volume(covered) == Approx(signed_volume(pyramid)).epsilon(0.01));
}
