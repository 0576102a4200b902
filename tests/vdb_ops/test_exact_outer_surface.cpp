#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/exact_outer_surface.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/sdf_to_mesh.h"
#include "vdb_ops/shape_csg.h"

using namespace vdbops;

namespace {

constexpr double kVoxel = 1.0;

SdfGrid level_set_of(const TriangleMesh& m) {
  MeshToSdfParams p;
  p.voxel_size = kVoxel;
  p.interior_band_mm = 6;
  return mesh_to_sdf(m, p);
}

/// The part of @p input in @p cell as the parts stage makes it: clipped level set (with
/// @p edits), meshed, cut faces flattened; then its outer surface from the input.
ExactSurface exact_part(const TriangleMesh& input, const std::vector<HalfSpace>& cell,
                        const std::vector<ShapeEdit>& edits = {}) {
  const SdfGrid model = level_set_of(input);
  SdfGrid part = clip_by_planes(model, cell);
  if (!edits.empty()) part = apply_shapes(part, edits);
  TriangleMesh meshed = sdf_to_mesh(part, {0.001});
  snap_to_planes(meshed, model, cell, 0.5 * kVoxel);
  ExactSurfaceParams p;
  p.plane_tolerance = 1e-3 * kVoxel;
  p.keep = [&](const Vec3& v) {
    for (const ShapeEdit& e : edits)
      if (e.box.grown(2 * kVoxel).contains(v) && std::abs(e.sdf(v)) < 1.5 * kVoxel) return true;
    return false;
  };
  p.inside_limit = 2 * kVoxel;
  p.volume_slack = 0.5 * kVoxel;
  return exact_outer_surface(meshed, cell, welded_outward(input, 1), model, p);
}

HalfSpace keep_below(const Vec3& n, double d) {
  return HalfSpace{Plane{normalized(n), d}, 1};
}

bool has_vertex(const TriangleMesh& m, const Vec3& p) {
  for (const Vec3& v : m.vertices)
    if (norm(v - p) < 1e-9) return true;
  return false;
}

}  // namespace

TEST_CASE("exact outer surface: a box cut by three planes keeps every corner, exactly",
          "[vdb_ops][exact_outer_surface]") {
  const TriangleMesh box = test::box_mesh({-10, -10, -10}, {10, 10, 10});
  const std::vector<HalfSpace> cell{keep_below({1, 0, 0}, 3.3), keep_below({0, 1, 0}, -2.1),
                                    keep_below({0, 0, 1}, 4.7)};
  const ExactSurface part = exact_part(box, cell);
  REQUIRE(part.failure.empty());
  const MeshTopology topo = analyze_topology(part.mesh);
  CHECK(topo.closed_manifold_oriented());
  // The box [−10, 3.3] × [−10, −2.1] × [−10, 4.7], to rounding: the input's corner and the
  // cell's corner inside the box both sharp.
  CHECK(topo.signed_volume == Approx(13.3 * 7.9 * 14.7).epsilon(1e-12));
  CHECK(has_vertex(part.mesh, {-10, -10, -10}));
  CHECK(has_vertex(part.mesh, {3.3, -2.1, 4.7}));
  // A mesh cutter's triangle count, not a resampling's.
  CHECK(part.mesh.triangles.size() < 60);
}

TEST_CASE("exact outer surface: two sides of an oblique cut of a sphere add up to it",
          "[vdb_ops][exact_outer_surface]") {
  const TriangleMesh sphere = test::icosphere(15, 4);
  const Plane cut{normalized(Vec3(0.3, -0.5, 0.8)), 1.7};
  const ExactSurface a = exact_part(sphere, {HalfSpace{cut, 1}});
  const ExactSurface b = exact_part(sphere, {HalfSpace{cut, -1}});
  REQUIRE(a.failure.empty());
  REQUIRE(b.failure.empty());
  CHECK(analyze_topology(a.mesh).closed_manifold_oriented());
  CHECK(analyze_topology(b.mesh).closed_manifold_oriented());
  CHECK(signed_volume(a.mesh) + signed_volume(b.mesh) ==
        Approx(signed_volume(sphere)).epsilon(1e-10));
  // The outer surfaces are the sphere's own triangles, cut: their areas add up to its area.
  auto area_of = [](const ExactSurface& s, FaceSource from) {
    double area = 0;
    for (size_t f = 0; f < s.mesh.triangles.size(); ++f)
      if (s.source[f] == from) {
        const auto& t = s.mesh.triangles[f];
        area += 0.5 * norm(cross(s.mesh.vertices[t[1]] - s.mesh.vertices[t[0]],
                                 s.mesh.vertices[t[2]] - s.mesh.vertices[t[0]]));
      }
    return area;
  };
  CHECK(area_of(a, FaceSource::input) + area_of(b, FaceSource::input) ==
        Approx(surface_area(sphere)).epsilon(1e-10));
  // Both cut faces are one disc: the plane's section of the sphere.
  CHECK(area_of(a, FaceSource::cut_face) ==
        Approx(area_of(b, FaceSource::cut_face)).epsilon(1e-10));
  CHECK(std::count(a.source.begin(), a.source.end(), FaceSource::input) > 1000);
}

TEST_CASE("exact outer surface: a pocket in the cut face stays as remeshed, the rest exact",
          "[vdb_ops][exact_outer_surface]") {
  const TriangleMesh box = test::box_mesh({-10, -10, -10}, {10, 10, 10});
  const std::vector<HalfSpace> cell{keep_below({0, 0, 1}, 2.5)};
  ShapeEdit pocket;
  pocket.sdf = [](const Vec3& p) {
    return std::max(std::hypot(p.x, p.y) - 3, std::abs(p.z - 2.5) - 4);
  };
  pocket.box = Box3{{-4, -4, -2.5}, {4, 4, 7.5}};
  pocket.add = false;
  const ExactSurface part = exact_part(box, cell, {pocket});
  REQUIRE(part.failure.empty());
  const MeshTopology topo = analyze_topology(part.mesh);
  CHECK(topo.closed_manifold_oriented());
  const double solid = 20 * 20 * 12.5, hole = M_PI * 9 * 4;
  CHECK(topo.signed_volume == Approx(solid - hole).epsilon(0.01));
  CHECK(has_vertex(part.mesh, {10, 10, 2.5}));
  size_t remeshed = 0;
  for (FaceSource f : part.source) remeshed += f == FaceSource::remeshed;
  CHECK(remeshed > 20);  // the pocket's wall and floor
}

TEST_CASE("exact outer surface: doubtful inputs are refused with the reason",
          "[vdb_ops][exact_outer_surface]") {
  // A face of the box on the cut plane.
  const TriangleMesh box = test::box_mesh({-10, -10, -10}, {10, 10, 10});
  const ExactSurface on_plane = exact_part(box, {keep_below({1, 0, 0}, 10)});
  CHECK(on_plane.failure == "an edge of the input lies on a cut plane");
  CHECK(on_plane.mesh.triangles.empty());
  // Two overlapping boxes in one mesh: the inner walls are inside the solid.
  TriangleMesh two = box;
  append(two, test::box_mesh({0, -5, -5}, {18, 5, 5}));
  const ExactSurface overlapping = exact_part(two, {keep_below({1, 0, 0}, 13.2)});
  CHECK(overlapping.failure == "input surface inside the solid (it intersects itself)");
}
