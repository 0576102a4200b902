// The kit's viewer and pictures: the simplified copies (OpenMesh), the up guess, the stress
// scale's labels.
#include <catch2/catch.hpp>

#include "src/kit/stress_image.h"
#include "src/kit/up_guess.h"
#include "src/parts/simplify_mesh.h"
#include "test_common.h"
#include "vdb_ops/mesh_topology.h"

TEST_CASE("simplify_mesh: a sphere's copy is small, closed, manifold and the same shape",
          "[viewer]") {
  const vdbops::TriangleMesh sphere = test::icosphere(20, 5);  // 20,480 triangles
  chopper::SimplifyParams p;
  p.target_triangles = 2000;
  const vdbops::TriangleMesh light = chopper::simplify_mesh(sphere, p);
  CHECK(light.triangles.size() <= 2000);
  CHECK(light.triangles.size() > 1500);
  CHECK(vdbops::analyze_topology(light).closed_manifold_oriented());
  CHECK(vdbops::signed_volume(light) == Approx(vdbops::signed_volume(sphere)).epsilon(0.02));
  for (const vdbops::Vec3& v : light.vertices) CHECK(vdbops::norm(v) == Approx(20).margin(0.3));
  // Already small enough: returned as it is.
  p.target_triangles = 50000;
  CHECK(chopper::simplify_mesh(sphere, p).triangles.size() == sphere.triangles.size());
}

TEST_CASE("guess_up: a model stands on its largest stable base", "[viewer]") {
  // A plank 100 × 20 × 60: its largest face is a y face (+y wins the tie with −y).
  CHECK(chopper::guess_up({test::box_mesh({0, 0, 0}, {100, 20, 60})}).up == vdbops::Vec3(0, 1, 0));
  // A mushroom: the stem's foot is small; upside down it stands on its wide cap.
  vdbops::TriangleMesh mushroom = test::box_mesh({0, 0, 0}, {10, 10, 50});
  vdbops::append(mushroom, test::box_mesh({-40, -40, 50}, {50, 50, 60}));
  const chopper::UpGuess g = chopper::guess_up({mushroom});
  CHECK(g.up == vdbops::Vec3(0, 0, -1));
  CHECK(g.base_area_mm2 == Approx(90.0 * 90.0));
  // A figure on a plinth, as a y-up scan stores it: up is +y.
  vdbops::TriangleMesh figure = test::box_mesh({-30, 0, -30}, {30, 10, 30});  // plinth
  vdbops::append(figure, test::box_mesh({-8, 10, -8}, {8, 120, 8}));
  CHECK(chopper::guess_up({figure}).up == vdbops::Vec3(0, 1, 0));
}

TEST_CASE("stress image: MPa labels have three significant digits and no exponent", "[viewer]") {
  CHECK(chopper::mpa_text(0) == "0");
  CHECK(chopper::mpa_text(0.008764) == "0.00876");
  CHECK(chopper::mpa_text(1.234) == "1.23");
  CHECK(chopper::mpa_text(12.34) == "12.3");
  CHECK(chopper::mpa_text(345.6) == "346");
}
