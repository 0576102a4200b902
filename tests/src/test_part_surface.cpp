#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "src/parts/print_placement.h"
#include "src/parts/simplify_mesh.h"
#include "test_common.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;
using chopper::BoundedSimplifyParams;
using chopper::simplify_within;

namespace {

/// The box [lo, hi] with every face cut into n × n squares (two triangles each), welded.
TriangleMesh fine_box(const Vec3& lo, const Vec3& hi, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = uint32_t(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[v] = lo[v] + (hi[v] - lo[v]) * j / n;
          m.vertices.push_back(p);
        }
      auto at = [&](int i, int j) { return base + uint32_t(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // Outward: +axis on the high side (u × v = axis), −axis on the low side.
          if (side) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  return weld_exact(m);
}

}  // namespace

TEST_CASE("bounded simplification: a finely tessellated cube keeps its 8 corners, closed",
          "[parts][simplify]") {
  const Vec3 lo(-10, -12, -7), hi(14, 9, 11);
  const TriangleMesh box = fine_box(lo, hi, 24);
  REQUIRE(analyze_topology(box).closed_manifold_oriented());
  BoundedSimplifyParams p;
  p.tolerance = 0.01;
  const TriangleMesh s = simplify_within(box, {}, p);
  const MeshTopology topo = analyze_topology(s);
  CHECK(topo.closed_manifold_oriented());
  CHECK(s.triangles.size() < box.triangles.size() / 10);  // fans stay under 24 faces
  CHECK(topo.signed_volume == Approx(signed_volume(box)).epsilon(1e-9));
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    double nearest = 1e300;
    for (const Vec3& v : s.vertices) nearest = std::min(nearest, norm(v - corner));
    CHECK(nearest < 0.001);
  }
}

namespace {

/// @p sphere remeshed at voxel @p h with everything above z = 0 pressed onto that plane: a
/// marching-cubes part with a cut face.
TriangleMesh remeshed_hemisphere(const TriangleMesh& sphere, double h) {
  MeshToSdfParams mp;
  mp.voxel_size = h;
  TriangleMesh half = sdf_to_mesh(mesh_to_sdf(sphere, mp), {});
  for (Vec3& v : half.vertices) v.z = std::min(v.z, 0.0);
  return collapse_short_edges(half, 1e-6);
}

}  // namespace

TEST_CASE(
    "bounded simplification in slabs: closed, within the tolerance, nearly as light as "
    "in one piece, the same with any slab order",
    "[parts][simplify]") {
  // A remeshed sphere (marching cubes: many collapses to make) with a cut face on z = 0.
  const TriangleMesh half = remeshed_hemisphere(test::icosphere(25, 6), 0.5);
  REQUIRE(analyze_topology(half).closed_manifold_oriented());
  HalfSpace cut;
  cut.plane = {Vec3(0, 0, 1), 0.0};
  cut.side = 1;
  BoundedSimplifyParams p;
  p.tolerance = 0.01;
  p.plane_tolerance = 1e-9;
  const TriangleMesh whole = simplify_within(half, {cut}, p);
  p.block_faces = half.triangles.size() / 2 + 1;  // two slabs
  const TriangleMesh slabs = simplify_within(half, {cut}, p);
  auto farthest = [&](const TriangleMesh& m) {
    const TriangleIndex result(m);
    double worst = 0;
    for (const Vec3& v : half.vertices) worst = std::max(worst, result.closest(v).distance);
    return worst;
  };
  const double worst_whole = farthest(whole), worst = farthest(slabs);
  INFO(half.triangles.size() << " triangles -> " << whole.triangles.size() << " in one piece ("
                             << worst_whole << " mm), " << slabs.triangles.size() << " in slabs ("
                             << worst << " mm)");
  CHECK(analyze_topology(slabs).closed_manifold_oriented());
  CHECK(slabs.triangles.size() < half.triangles.size() * 3 / 4);
  CHECK(double(slabs.triangles.size()) < 1.06 * double(whole.triangles.size()));
  CHECK(signed_volume(slabs) == Approx(signed_volume(half)).epsilon(1e-3));
  // (The drift bound is an estimate, not a guarantee: the seam may not make it worse.)
  CHECK(worst <= std::max(worst_whole, 0.0101) + 1e-4);
  for (const Vec3& v : slabs.vertices) CHECK(v.z <= 1e-9);
  // The same again (the slabs run in parallel).
  const TriangleMesh again = simplify_within(half, {cut}, p);
  CHECK(again.vertices == slabs.vertices);
  CHECK(again.triangles == slabs.triangles);
}

TEST_CASE("bounded simplification: a sphere stays within the tolerance, its cut face flat",
          "[parts][simplify]") {
  const TriangleMesh sphere = test::icosphere(25, 6);
  HalfSpace cut;
  cut.plane = {Vec3(0, 0, 1), 1e9};  // a plane the sphere never meets: no cut face
  const std::vector<HalfSpace> none;
  BoundedSimplifyParams p;
  p.tolerance = 0.01;
  const TriangleMesh s = simplify_within(sphere, none, p);
  CHECK(analyze_topology(s).closed_manifold_oriented());
  CHECK(s.triangles.size() < sphere.triangles.size() * 3 / 4);
  // Every vertex of the original lies within the tolerance of the result.
  const TriangleIndex result(s);
  double worst = 0;
  for (const Vec3& v : sphere.vertices) worst = std::max(worst, result.closest(v).distance);
  CHECK(worst <= 0.0101);

  // A hemisphere remeshed with its cut face on z = 0: the face's vertices stay on the plane,
  // frozen vertices stay.
  const TriangleMesh half = remeshed_hemisphere(sphere, 0.8);
  REQUIRE(analyze_topology(half).closed_manifold_oriented());
  cut.plane = {Vec3(0, 0, 1), 0.0};
  cut.side = 1;
  p.plane_tolerance = 1e-9;
  p.frozen = [](const Vec3& v) { return v.x > 20; };
  const TriangleMesh h = simplify_within(half, {cut}, p);
  CHECK(analyze_topology(h).closed_manifold_oriented());
  CHECK(h.triangles.size() < half.triangles.size() / 2);
  double flat_area = 0, flat_before = 0;
  auto area_on_plane = [](const TriangleMesh& m) {
    double a = 0;
    for (const auto& t : m.triangles)
      if (m.vertices[t[0]].z == 0 && m.vertices[t[1]].z == 0 && m.vertices[t[2]].z == 0)
        a += 0.5 *
             norm(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    return a;
  };
  flat_before = area_on_plane(half);
  flat_area = area_on_plane(h);
  CHECK(flat_area == Approx(flat_before).epsilon(0.002));
  // Frozen vertices off the cut face stay; those inside it may go only by collapses within its
  // plane, so each still lies on the result.
  const TriangleIndex frozen_result(h);
  size_t gone = 0;
  for (const Vec3& v : half.vertices)
    if (v.x > 20) {
      bool kept = false;
      for (const Vec3& w : h.vertices) kept |= norm(w - v) == 0;
      if (v.z != 0) CHECK(kept);
      CHECK(frozen_result.closest(v).distance < 1e-9);
      gone += !kept;
    }
  CHECK(gone > 0);
}

TEST_CASE("bounded simplification: the level set's own surface is held to its own tolerance",
          "[parts][simplify]") {
  // A sphere whose upper half lies on the input (snapped) and whose lower half does not (an
  // open input's cap): the input's 0.01 mm above, 0.1 mm below.
  const TriangleMesh sphere = test::icosphere(25, 6);
  TriangleMesh upper;
  upper.vertices = sphere.vertices;
  for (const auto& t : sphere.triangles)
    if (sphere.vertices[t[0]].z > 0 && sphere.vertices[t[1]].z > 0 && sphere.vertices[t[2]].z > 0)
      upper.triangles.push_back(t);
  const TriangleIndex input(upper);
  BoundedSimplifyParams p;
  p.tolerance = 0.01;
  p.input = &input;
  const TriangleMesh one = simplify_within(sphere, {}, p);
  p.level_set_tolerance = 0.1;
  const TriangleMesh two = simplify_within(sphere, {}, p);
  CHECK(analyze_topology(two).closed_manifold_oriented());
  auto faces_below = [](const TriangleMesh& m) {
    size_t n = 0;
    for (const auto& t : m.triangles) n += m.vertices[t[0]].z < -2;
    return n;
  };
  INFO("below: " << faces_below(one) << " -> " << faces_below(two));
  CHECK(faces_below(two) * 3 < faces_below(one));
  // Above, off the seam between the two, the input's tolerance still holds; below, the other.
  const TriangleIndex result(two);
  double above = 0, below = 0;
  for (const Vec3& v : sphere.vertices) {
    const double d = result.closest(v).distance;
    if (v.z > 3) above = std::max(above, d);
    if (v.z < 0) below = std::max(below, d);
  }
  CHECK(above <= 0.0101);
  CHECK(below <= 0.101);
  CHECK(below > 0.02);
}

TEST_CASE("bounded simplification: a dense mesh on a faceted input comes back to about its facets",
          "[parts][simplify]") {
  // An 80-facet polyhedron, each facet cut flat into 256 triangles: every vertex on the input,
  // the creases and corners among them, most of them standing far off their rings there.
  const TriangleMesh facets = test::icosphere(25, 1);
  const TriangleMesh dense = test::subdivided(facets, 4);
  REQUIRE(dense.triangles.size() == 80 * 256);
  BoundedSimplifyParams p;
  p.tolerance = 0.01;
  const TriangleMesh drift_only = simplify_within(dense, {}, p);
  const TriangleIndex input(facets);
  p.input = &input;
  const TriangleMesh exact = simplify_within(dense, {}, p);
  CHECK(analyze_topology(exact).closed_manifold_oriented());
  INFO("drift only " << drift_only.triangles.size() << ", exact " << exact.triangles.size());
  CHECK(exact.triangles.size() * 3 < drift_only.triangles.size());
  CHECK(exact.triangles.size() <= 2 * 80);
  // Nothing moved off the input, and its corners are all still there.
  for (const Vec3& v : exact.vertices) CHECK(input.closest(v).distance < 1e-9);
  const TriangleIndex result(exact);
  for (const Vec3& v : facets.vertices) CHECK(result.closest(v).distance < 1e-9);
  double area = 0, area_before = 0;
  for (const TriangleMesh* m : {&exact, &facets})
    for (const auto& t : m->triangles)
      (m == &exact ? area : area_before) +=
          0.5 *
          norm(cross(m->vertices[t[1]] - m->vertices[t[0]], m->vertices[t[2]] - m->vertices[t[0]]));
  CHECK(area == Approx(area_before).epsilon(1e-9));
}

TEST_CASE("fit re-check: a part 0.2 mm too big for the printer is trimmed to it", "[parts][fit]") {
  const chopper::PrinterBox printer{Vec3(150, 150, 150)};
  const TriangleMesh cube = box_mesh(Vec3(0, 0, 0), Vec3(150.2, 150.2, 150.2));
  const chopper::Placement p = chopper::place_for_print(cube, {}, {}, printer, true);
  REQUIRE(!p.fits);
  CHECK(std::max({p.print_size.x, p.print_size.y, p.print_size.z}) == Approx(150.2).margin(1e-6));
  const std::vector<HalfSpace> trim = chopper::trim_to_printer(p, printer, 1.0);
  REQUIRE(trim.size() == 6);
  // Whatever of the cube the trims keep lies inside the printer in that pose.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 150.2);
  int kept = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x(u(rng), u(rng), u(rng));
    bool in = true;
    for (const HalfSpace& h : trim) in = in && h.distance(x) <= 0;
    if (!in) continue;
    ++kept;
    const Vec3 q = p.apply(x);
    for (int a = 0; a < 3; ++a) {
      CHECK(q[a] >= 0.1 - 1e-9);
      CHECK(q[a] <= 150.1 + 1e-9);
    }
  }
  CHECK(kept > 19000);
  // A miss larger than the bound is not trimmed.
  const TriangleMesh big = box_mesh(Vec3(0, 0, 0), Vec3(152, 152, 152));
  CHECK(chopper::trim_to_printer(chopper::place_for_print(big, {}, {}, printer, true), printer, 1.0)
            .empty());
}
