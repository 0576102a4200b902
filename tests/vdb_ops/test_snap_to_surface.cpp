#include <catch2/catch.hpp>

#include <algorithm>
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

/// The distance from @p p to @p mesh by a search of every triangle.
double brute_distance(const TriangleMesh& mesh, const Vec3& p) {
  double d = 1e300;
  for (const auto& t : mesh.triangles) {
    int f = 0;
    d = std::min(d, norm(closest_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                             mesh.vertices[t[2]], f) -
                         p));
  }
  return d;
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
    const double brute = brute_distance(sphere, p);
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

TEST_CASE("closest points: the lattice cells an open bowl comes near, and only those",
          "[vdb_ops][closest_point]") {
  // The lower half of a sphere: cells over its open top are farther from it than the reach.
  const TriangleMesh sphere = test::icosphere(20, 4);
  TriangleMesh bowl = sphere;
  bowl.triangles.clear();
  for (const auto& t : sphere.triangles)
    if (sphere.vertices[t[0]].z < 0 && sphere.vertices[t[1]].z < 0 && sphere.vertices[t[2]].z < 0)
      bowl.triangles.push_back(t);
  const TriangleIndex index(bowl);
  const Box3 box{Vec3(-22, -22, -22), Vec3(22, 22, 22)};
  const double cell = 4, reach = 1.5;
  const std::vector<Box3> near = index.cells_near(box, cell, reach);
  // Every cell of the lattice, by a search of every triangle from its centre.
  size_t expected = 0, cap_cells = 0;
  for (double x = box.lo.x; x < box.hi.x; x += cell)
    for (double y = box.lo.y; y < box.hi.y; y += cell)
      for (double z = box.lo.z; z < box.hi.z; z += cell) {
        const Vec3 c(x + 0.5 * cell, y + 0.5 * cell, z + 0.5 * cell);
        const bool is_near = brute_distance(bowl, c) <= 0.5 * std::sqrt(3.0) * cell + reach;
        expected += is_near;
        const bool listed = std::any_of(near.begin(), near.end(), [&](const Box3& b) {
          return b.contains(c) && std::abs(b.hi.x - b.lo.x - cell) < 1e-9;
        });
        CHECK(listed == is_near);
        // (The disc over the opening, at the level of the rim and inward of it.)
        cap_cells += !is_near && z > 0 && std::hypot(x, y) < 12;
      }
  CHECK(near.size() == expected);
  CHECK(cap_cells > 0);
}

TEST_CASE("closest points: slivers across the model are found where they run, and only there",
          "[vdb_ops][closest_point]") {
  // A fine sphere (small cells) and slanted slivers 300 mm long through its box and beyond:
  // each goes only into the cells along it, and every query still finds what a search of
  // every triangle finds.
  TriangleMesh mesh = test::icosphere(20, 5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-150, 150);
  for (int s = 0; s < 40; ++s) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const Vec3 c = a + Vec3(0.01 * u(rng), 0.01 * u(rng), 0.3);
    const uint32_t base = uint32_t(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  const TriangleIndex index(mesh);
  std::uniform_real_distribution<double> q(-160, 160);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(q(rng), q(rng), q(rng));
    const double brute = brute_distance(mesh, p);
    CHECK(index.closest(p).distance == Approx(brute).margin(1e-9));
    const TriangleIndex::Hit near = index.closest(p, 1.0);
    if (brute <= 1.0) CHECK(near.distance == Approx(brute).margin(1e-9));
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
  // Both come back: the vertices beside the ridges go onto them and the faces across them flip
  // onto the faces (before those steps: 0.2 mm off without coverage; 0.09 with it, where a split
  // turned a face over).
  CHECK(before < 0.02);
  CHECK(after < 0.02);
  CHECK(signed_volume(covered) == Approx(signed_volume(pyramid)).epsilon(0.01));
}

TEST_CASE("snapping: an L-shaped board comes back with its edges at every lattice offset",
          "[vdb_ops][snap_to_surface]") {
  // An L in plan (arms 12 mm wide), extruded 9 mm, meshed at 1 and 1.33 mm voxels from eight
  // offsets against the lattice. Marching cubes leaves vertices on a wall just beside a convex
  // edge, and a face from one of them to the other side chamfers the edge (a board of the
  // pychop3d shoe rack came out 0.15 mm inside); a split on the crease there turns a face over
  // and is cancelled. Without the moves onto the creases and the flips onto the input, 8 of
  // the 16 placements leave a point over 1 mm from any corner more than 0.02 mm off (up to
  // 0.26) and the worst point anywhere is 0.29 mm off; with them, 3 and 0.23 mm.
  int chamfered = 0;
  double worst = 0;
  for (const double h : {1.0, 1.33})
    for (int k = 0; k < 8; ++k) {
      const double off = 0.13 * k;
      const Vec3 o(0.31 + off, 0.27 + 0.7 * off, 0);
      const std::vector<std::array<double, 2>> ccw{{0, 0},   {40, 0},  {40, 12},
                                                   {12, 12}, {12, 40}, {0, 40}};
      const double z0 = 0.23 + 0.37 * off, z1 = 9.53;
      TriangleMesh board;
      for (const double z : {z0, z1})
        for (const auto& c : ccw) board.vertices.push_back(o + Vec3(c[0], c[1], z));
      const uint32_t n = uint32_t(ccw.size());
      for (const std::array<uint32_t, 3>& t :
           {std::array<uint32_t, 3>{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}) {
        board.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});  // top, facing up
        board.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing down
      }
      for (uint32_t a = 0; a < n; ++a) {
        const uint32_t b = (a + 1) % n;
        board.triangles.push_back({a, b, b + n});
        board.triangles.push_back({a, b + n, a + n});
      }
      REQUIRE(analyze_topology(board).closed_manifold_oriented());
      SnapParams p;
      p.reach = h;
      p.tolerance = 0.025;  // the parts' split sag
      const std::vector<Vec3> sharp = sharp_corners(board);
      const std::vector<std::array<Vec3, 2>> creases = sharp_creases(board);
      p.corners = &sharp;
      p.creases = &creases;
      p.cover_tolerance = 0.05;
      const TriangleMesh snapped = snap_to_surface(remeshed(board, h), {}, TriangleIndex(board), p);
      CHECK(analyze_topology(snapped).closed_manifold_oriented());
      // Points every 0.2 mm or so over every face of the board.
      const TriangleIndex out(snapped);
      double far = 0;
      for (const auto& t : board.triangles) {
        const Vec3 &a = board.vertices[t[0]], &b = board.vertices[t[1]], &c = board.vertices[t[2]];
        const int steps = int(std::max(norm(b - a), norm(c - a)) / 0.2) + 1;
        for (int i = 0; i <= steps; ++i)
          for (int j = 0; i + j <= steps; ++j) {
            const Vec3 q = a + (b - a) * (double(i) / steps) + (c - a) * (double(j) / steps);
            const double d = out.closest(q).distance;
            worst = std::max(worst, d);
            double to_corner = 1e300;
            for (const Vec3& v : board.vertices) to_corner = std::min(to_corner, norm(v - q));
            if (to_corner > 1.0) far = std::max(far, d);
          }
      }
      INFO("voxel " << h << " mm, offset " << off << ": " << far << " mm off away from corners");
      chamfered += far > 0.02;
      CHECK(signed_volume(snapped) == Approx(signed_volume(board)).epsilon(0.005));
    }
  INFO(chamfered << " of 16 placements chamfered; worst point " << worst << " mm off");
  CHECK(chamfered <= 3);
  CHECK(worst < 0.25);
}
