#include <catch2/catch.hpp>

#include "test_common.h"
#include "vdb_ops/plane_section.h"

using namespace vdbops;

TEST_CASE("plane section: signed in-plane distance to a cube's section", "[plane_section]") {
  const TriangleMesh cube = box_mesh({0, 0, 0}, {10, 10, 10});
  // Welded or as a soup, the section's ends meet bit-exactly: the corners read right.
  for (const TriangleMesh& m : {cube, test::unweld(cube)}) {
    const PlaneSection s(m, Plane{{0, 0, 1}, 5}, {1, 0, 0}, {0, 1, 0}, 8);
    CHECK(s.segments() > 0);
    CHECK(s.signed_distance(5, 5) == Approx(-5));
    CHECK(s.signed_distance(5, 9) == Approx(-1));
    CHECK(s.signed_distance(12, 5) == Approx(2));
    CHECK(s.signed_distance(11, 11) == Approx(std::sqrt(2.0)));  // off a corner: outside
    CHECK(s.signed_distance(9.5, 9.9) == Approx(-0.1));          // inside, near a corner
    CHECK(s.signed_distance(40, 5) == Approx(8));                // beyond reach: outside
  }
  // An inward-wound copy, told so, reads the same.
  TriangleMesh inward = cube;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  const PlaneSection s(inward, Plane{{0, 0, 1}, 5}, {1, 0, 0}, {0, 1, 0}, 8, -1);
  CHECK(s.signed_distance(5, 9) == Approx(-1));
  CHECK(s.signed_distance(12, 5) == Approx(2));
}

TEST_CASE("plane section: a thin wall's middle is inside, its hollow outside", "[plane_section]") {
  // A tube's section at x = 20 is a 4 mm ring: a point on the middle line of a wall is as near
  // both of its sides (whose normals cancel) and must still read inside.
  const TriangleMesh tube = test::tube_mesh(40, 60, 50, 4);
  const PlaneSection s(tube, Plane{{1, 0, 0}, 20}, {0, 1, 0}, {0, 0, 1}, 5);
  CHECK(s.signed_distance(30, 2) == Approx(-2));
  CHECK(s.signed_distance(2, 25) == Approx(-2));
  CHECK(s.signed_distance(30, 3.5) == Approx(-0.5));
  CHECK(s.signed_distance(30, 5) == Approx(1));   // in the hollow, a millimetre off the wall
  CHECK(s.signed_distance(30, 25) == Approx(5));  // the hollow's middle: beyond reach
  CHECK(s.signed_distance(5, 5) == Approx(1));    // in the hollow's corner
  CHECK(s.signed_distance(-1, -1) == Approx(std::sqrt(2.0)));  // off the outer corner
  CHECK(s.signed_distance(2, 2) == Approx(-2));
}
