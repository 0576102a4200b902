#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Geometry>

#include "fem/tet_fem.h"
#include "fem/validation.h"

TEST_CASE("tet fem: TetGen meshes a box into positive tetrahedra of its volume", "[fem]") {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  fem::box_surface({40, 20, 10}, v, t);
  const fem::TetMesh m = fem::tetrahedralize_surface(v, t, 50);
  REQUIRE(m.tets.size() > 100);
  double volume = 0, largest = 0;
  for (const auto& c : m.tets) {
    const double vol = (m.nodes[c[1]] - m.nodes[c[0]])
                           .cross(m.nodes[c[2]] - m.nodes[c[0]])
                           .dot(m.nodes[c[3]] - m.nodes[c[0]]) /
                       6;
    CHECK(vol > 0);
    volume += vol;
    largest = std::max(largest, vol);
  }
  CHECK(volume == Approx(8000).epsilon(1e-9));
  CHECK(largest <= 50 * (1 + 1e-9));
}

TEST_CASE("tet fem: an open surface is refused with a clear error", "[fem]") {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  fem::box_surface({10, 10, 10}, v, t);
  t.pop_back();
  t.pop_back();  // one face missing: nothing is enclosed
  CHECK_THROWS_AS(fem::tetrahedralize_surface(v, t, 5), fem::TetgenError);
}

TEST_CASE("tet fem: a column under self-weight carries rho g (L - z)", "[fem]") {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  fem::box_surface({20, 20, 100}, v, t);
  fem::FemSettings s;
  s.support = fem::Support::plane;
  const fem::TetSolution sol(fem::tetrahedralize_surface(v, t, 40), s);
  REQUIRE(sol.stats().solved);
  const double rho_g = s.material.density * s.gravity;
  for (double z : {30.0, 50.0, 70.0}) {
    double mean = 0;
    int n = 0;
    for (int i = 1; i < 10; ++i)
      for (int j = 1; j < 10; ++j) {
        const auto st = sol.stress_at({2.0 * i, 2.0 * j, z});
        REQUIRE(st);
        mean += (*st)[2];
        ++n;
      }
    INFO("z = " << z);
    CHECK(mean / n == Approx(-rho_g * (100 - z)).epsilon(0.05));
  }
  CHECK_FALSE(sol.stress_at({50, 50, 50}));  // outside the solid
}

TEST_CASE("tet fem: a slender cantilever's root stress matches beam theory", "[fem]") {
  for (double x : {20.0, 50.0}) {
    const fem::TetCantileverCheck c = fem::tet_cantilever_under_self_weight(200, 10, x, 8.0);
    INFO("x = " << x << " tets " << c.stats.tets << " dofs " << c.stats.dofs);
    REQUIRE(c.stats.solved);
    CHECK(c.fem == Approx(c.theory).epsilon(0.10));
  }
}
