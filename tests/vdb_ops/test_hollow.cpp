#include <catch2/catch.hpp>

#include <cmath>

#include "test_common.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/hollow.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_to_mesh.h"

using namespace vdbops;

namespace {

/// The half x < 20 of a 40 mm cube, with distances kept @p interior mm deep.
SdfGrid half_cube(double interior) {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  p.interior_band_mm = interior;
  const SdfGrid cube = mesh_to_sdf(test::box_mesh({0, 0, 0}, {40, 40, 40}), p);
  return clip_by_planes(cube, {HalfSpace{Plane{{1, 0, 0}, 20}, 1}});
}

}  // namespace

TEST_CASE("hollow: a shell under the surface, a cap under the cut, solid around a connector",
          "[vdb_ops][hollow]") {
  const SdfGrid part = half_cube(3.5);
  CHECK(part.volume() == Approx(20.0 * 40 * 40).epsilon(0.01));
  HollowSpec spec;
  spec.wall = 2;
  spec.cap = 2;
  spec.faces = {HalfSpace{Plane{{1, 0, 0}, 20}, 1}};
  spec.keep = {SolidCylinder{{20, 20, 20}, {1, 0, 0}, 4, 8}};
  double removed = 0;
  const SdfGrid shell = hollow(part, spec, &removed);
  // Cavity [2,18] × [2,38]², less the cylinder's 6 mm inside it.
  const double cavity = 16.0 * 36 * 36 - 6 * M_PI * 16;
  CHECK(removed == Approx(cavity).epsilon(0.02));
  CHECK(shell.sample({10, 20, 20}) > 0);  // the cavity
  CHECK(shell.sample({15, 20, 26}) > 0);  // beside the kept cylinder
  CHECK(shell.sample({1, 20, 20}) < 0);   // the outer wall
  CHECK(shell.sample({10, 20, 39}) < 0);  // the top wall
  CHECK(shell.sample({19, 10, 10}) < 0);  // the cap under the cut face
  CHECK(shell.sample({14, 20, 20}) < 0);  // around the connector
  CHECK(shell.sample({14, 20, 23}) < 0);
  // The remesh has two closed shells, outside and cavity, with the hollow's volume.
  const TriangleMesh m = sdf_to_mesh(shell, {});
  const MeshTopology t = analyze_topology(m);
  CHECK(t.closed_manifold_oriented());
  CHECK(t.shells == 2);
  CHECK(t.signed_volume == Approx(20.0 * 40 * 40 - cavity).epsilon(0.02));
}

TEST_CASE("hollow: a part thinner than two walls stays solid, too thin a band is refused",
          "[vdb_ops][hollow]") {
  MeshToSdfParams p;
  p.voxel_size = 0.5;
  p.interior_band_mm = 3.5;
  const SdfGrid slab = mesh_to_sdf(test::box_mesh({0, 0, 0}, {40, 40, 3.5}), p);
  HollowSpec spec;
  spec.wall = 2;
  double removed = 1;
  const double solid = analyze_topology(sdf_to_mesh(slab, {})).signed_volume;
  CHECK(analyze_topology(sdf_to_mesh(hollow(slab, spec, &removed), {})).signed_volume ==
        Approx(solid).epsilon(1e-3));
  CHECK(removed == 0);
  spec.wall = 4;
  CHECK_THROWS_AS(hollow(half_cube(3.5), spec), std::invalid_argument);
}
