#include <catch2/catch.hpp>

#include <cmath>

#include "test_common.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_to_mesh.h"
#include "vdb_ops/snap_to_surface.h"
#include "vdb_ops/surface_sides.h"

using namespace vdbops;

namespace {

/// A scan-like input: a sphere of radius 20 with a hole of radius 6 at +z, a fifth of its
/// faces flipped, and a small inner shell (an inner sheet of overlapping scans) at the centre.
struct OpenScan {
  TriangleMesh mesh;
  size_t sphere_faces = 0;
  std::vector<char> flipped;  // per sphere face
  const Vec3 hole{0, 0, 20};
};

OpenScan open_scan() {
  OpenScan s;
  const TriangleMesh holed = test::punch_hole(test::icosphere(20, 5), s.hole, 6);
  const TriangleMesh flipped = test::flip_random_faces(holed, 0.2, 11);
  s.mesh = flipped;
  s.sphere_faces = flipped.triangles.size();
  for (size_t t = 0; t < s.sphere_faces; ++t)
    s.flipped.push_back(flipped.triangles[t] != holed.triangles[t]);
  const TriangleMesh inner = test::icosphere(5, 3);
  const uint32_t base = uint32_t(s.mesh.vertices.size());
  s.mesh.vertices.insert(s.mesh.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles)
    s.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return s;
}

SdfGrid winding_level_set(const TriangleMesh& mesh, double h) {
  MeshToSdfParams p;
  p.voxel_size = h;
  p.winding_number_sign = true;
  return mesh_to_sdf(mesh, p);
}

Vec3 centroid(const TriangleMesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
}

}  // namespace

TEST_CASE(
    "surface sides: the outer sheet is trusted with its own orientation, the hole's rim "
    "and an inner sheet are not",
    "[vdb_ops][surface_sides]") {
  const OpenScan s = open_scan();
  const SdfGrid sdf = winding_level_set(s.mesh, 1.0);
  const SurfaceTrust trust = surface_sides(TriangleIndex(s.mesh), sdf);
  const std::vector<signed char>& side = trust.side;
  REQUIRE(side.size() == s.mesh.triangles.size());
  size_t away = 0, trusted = 0, rim = 0, rim_marked = 0;
  for (size_t t = 0; t < s.sphere_faces; ++t) {
    // Not one wrong sign: a trusted face points outward or is known to be flipped.
    if (side[t] != 0) CHECK(side[t] == (s.flipped[t] ? -1 : 1));
    const double from_hole = norm(centroid(s.mesh, t) - s.hole);
    if (from_hole > 9) {
      ++away;
      trusted += side[t] != 0;
    } else if (from_hole < 6.5) {
      ++rim;  // a corner on the open edge
      rim_marked += trust.rim_corners[t] != 0;
    }
  }
  INFO(trusted << " of " << away << " faces away from the hole trusted");
  CHECK(double(trusted) > 0.97 * double(away));
  CHECK(trust.trusted >= trusted);
  CHECK(rim > 0);
  CHECK(rim_marked == rim);
  for (size_t t = s.sphere_faces; t < s.mesh.triangles.size(); ++t) CHECK(side[t] == 0);
}

TEST_CASE(
    "surface sides within a part's finer grid: trusted nearer the rim, nothing beyond the part",
    "[vdb_ops][surface_sides]") {
  const Vec3 hole{0, 0, 20};
  const TriangleMesh holed = test::punch_hole(test::icosphere(20, 5), hole, 6);
  const TriangleIndex index(holed);
  const SurfaceTrust whole = surface_sides(index, winding_level_set(holed, 2.0));
  const Box3 within{{0, -25, -25}, {25, 25, 25}};  // the part x >= 0, at a quarter millimetre
  const SurfaceTrust part =
      surface_sides_within(index, winding_level_set(holed, 0.25), whole, within);
  CHECK(part.rim_corners == whole.rim_corners);
  size_t strip = 0, strip_whole = 0, strip_part = 0;
  for (size_t t = 0; t < holed.triangles.size(); ++t) {
    Box3 b;
    for (uint32_t v : holed.triangles[t]) b.add(holed.vertices[v]);
    if (!b.overlaps(within)) {
      CHECK(part.side[t] == 0);
      continue;
    }
    if (part.side[t] != 0) CHECK(part.side[t] == 1);
    // The strip up to 2.5 mm from the rim: where probes within a coarse voxel of it are left
    // out, and no coarse crossing runs along the sheet that close to the cap.
    const double from_hole = norm(centroid(holed, t) - hole);
    if (from_hole > 8.5) continue;
    ++strip;
    strip_whole += whole.side[t] != 0;
    strip_part += part.side[t] != 0;
  }
  REQUIRE(strip > 50);
  INFO(strip_part << " (part) and " << strip_whole << " (whole) of " << strip << " in the strip");
  CHECK(strip_part > 0.9 * strip);
  CHECK(strip_part > strip_whole);
}

TEST_CASE(
    "surface sides: an open scan's part snapped where trusted lies on the input there and "
    "keeps the cap over its hole, closed and manifold",
    "[vdb_ops][surface_sides][snap_to_surface]") {
  const OpenScan s = open_scan();
  const double h = 1.0;
  const SdfGrid sdf = winding_level_set(s.mesh, h);
  const TriangleIndex input(s.mesh);
  const SurfaceTrust trust = surface_sides(input, sdf);
  const TriangleMesh mc = sdf_to_mesh(sdf, {});
  REQUIRE(analyze_topology(mc).closed_manifold_oriented());
  SnapParams p;
  p.reach = h;
  p.tolerance = 0.01;
  p.trust = &trust;
  SnapStats stats;
  const TriangleMesh snapped = snap_to_surface(mc, {}, input, p, &stats);
  CHECK(analyze_topology(snapped).closed_manifold_oriented());
  // Samples of the sphere away from the hole: the surface comes to them.
  std::vector<Vec3> samples;
  for (size_t t = 0; t < s.sphere_faces; ++t)
    if (norm(centroid(s.mesh, t) - s.hole) > 9) samples.push_back(centroid(s.mesh, t));
  const TriangleIndex as_meshed(mc), refined(snapped);
  double before = 0, after = 0;
  for (const Vec3& q : samples) {
    before = std::max(before, as_meshed.closest(q).distance);
    after = std::max(after, refined.closest(q).distance);
  }
  INFO("sphere away from the hole: max " << before << " -> " << after << " mm; moved "
                                         << stats.moved << ", split " << stats.split_edges);
  CHECK(before > 2 * after);
  CHECK(after < 0.015);  // the chords' tolerance, 0.01 mm, at their midpoints
  // The cap over the hole (no input there) stays where the level set put it, and no vertex
  // went to the inner shell.
  const TriangleIndex inner_free(test::punch_hole(test::icosphere(20, 5), s.hole, 6));
  size_t cap = 0, cap_moved = 0;
  for (size_t v = 0; v < mc.vertices.size(); ++v) {
    CHECK(norm(snapped.vertices[v]) > 15);
    if (norm(mc.vertices[v] - s.hole) < 4 && inner_free.closest(mc.vertices[v]).distance > h) {
      ++cap;
      cap_moved += norm(snapped.vertices[v] - mc.vertices[v]) > 0;
    }
  }
  CHECK(cap > 10);
  CHECK(cap_moved == 0);
}

TEST_CASE(
    "surface sides: an open box's big faces are trusted to their rim, its bottom edges "
    "come back sharp and the cap over its open top stays",
    "[vdb_ops][surface_sides][snap_to_surface]") {
  const Vec3 lo(-20.3, -15.7, -10.2), hi(19.6, 14.9, 12.45);  // off the lattice
  const TriangleMesh closed = test::box_mesh(lo, hi);
  TriangleMesh open;  // the top face (z = hi.z) gone
  open.vertices = closed.vertices;
  for (size_t t = 0; t < closed.triangles.size(); ++t)
    if (centroid(closed, t).z < hi.z - 1e-9) open.triangles.push_back(closed.triangles[t]);
  REQUIRE(open.triangles.size() == 10);
  const double h = 1.0;
  const SdfGrid sdf = winding_level_set(open, h);
  const TriangleIndex input(open);
  const SurfaceTrust trust = surface_sides(input, sdf);
  CHECK(trust.trusted == 10);
  for (signed char c : trust.side) CHECK(c == 1);
  const TriangleMesh mc = sdf_to_mesh(sdf, {});
  SnapParams p;
  p.reach = h;
  p.tolerance = 0.01;
  p.trust = &trust;
  const TriangleMesh snapped = snap_to_surface(mc, {}, input, p);
  CHECK(analyze_topology(snapped).closed_manifold_oriented());
  // The four bottom edges, clear of the corners.
  std::vector<Vec3> edge;
  for (double t = 1.5; t < 38; t += 0.1) {
    edge.emplace_back(lo.x + t, lo.y, lo.z);
    edge.emplace_back(lo.x + t, hi.y, lo.z);
  }
  for (double t = 1.5; t < 29; t += 0.1) {
    edge.emplace_back(lo.x, lo.y + t, lo.z);
    edge.emplace_back(hi.x, lo.y + t, lo.z);
  }
  const TriangleIndex as_meshed(mc), refined(snapped);
  double before = 0, after = 0;
  for (const Vec3& q : edge) {
    before = std::max(before, as_meshed.closest(q).distance);
    after = std::max(after, refined.closest(q).distance);
  }
  INFO("bottom edges: " << before << " -> " << after << " mm");
  CHECK(before > 0.3);
  CHECK(after < 0.02);
  // Vertices over the opening (a voxel in from its rim) are the cap's: none moved.
  size_t cap = 0, cap_moved = 0;
  for (size_t v = 0; v < mc.vertices.size(); ++v) {
    const Vec3& q = mc.vertices[v];
    if (q.z > hi.z - 0.5 * h && q.x > lo.x + h && q.x < hi.x - h && q.y > lo.y + h &&
        q.y < hi.y - h) {
      ++cap;
      cap_moved += norm(snapped.vertices[v] - q) > 0;
    }
  }
  CHECK(cap > 100);
  CHECK(cap_moved == 0);
}

TEST_CASE("surface sides: two overlapping scans are trusted only where one is alone",
          "[vdb_ops][surface_sides]") {
  // A whole sphere scan and, 0.3 mm outside it, a second scan of its lower part.
  TriangleMesh mesh = test::icosphere(20, 5);
  const size_t first = mesh.triangles.size();
  const TriangleMesh outer = test::icosphere(20.3, 4);
  const uint32_t base = uint32_t(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), outer.vertices.begin(), outer.vertices.end());
  for (size_t t = 0; t < outer.triangles.size(); ++t)
    if (centroid(outer, t).z < -8) {
      const auto& tri = outer.triangles[t];
      mesh.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
    }
  const std::vector<signed char> side =
      surface_sides(TriangleIndex(mesh), winding_level_set(mesh, 1.0)).side;
  size_t under = 0, under_trusted = 0, bare = 0, bare_trusted = 0, patch = 0, patch_trusted = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (side[t] != 0) CHECK(side[t] == 1);
    const double z = centroid(mesh, t).z;
    if (t < first && z < -10) ++under, under_trusted += side[t] != 0;
    if (t < first && z > -6) ++bare, bare_trusted += side[t] != 0;
    if (t >= first && z < -10) ++patch, patch_trusted += side[t] != 0;
  }
  INFO("trusted: under the patch " << under_trusted << " of " << under << ", elsewhere "
                                   << bare_trusted << " of " << bare << ", the patch "
                                   << patch_trusted << " of " << patch);
  CHECK(under_trusted == 0);
  CHECK(patch_trusted == 0);
  CHECK(patch > 0);
  CHECK(double(bare_trusted) > 0.97 * double(bare));
}
