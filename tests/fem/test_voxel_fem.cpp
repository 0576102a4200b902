#include <catch2/catch.hpp>

#include <tbb/global_control.h>
#include <cmath>

#include "fem/validation.h"
#include "fem/voxel_fem.h"

using fem::Voxel;

TEST_CASE("fem: plane traction splits into tension and shear", "[fem]") {
  fem::Stress s{2, 0, -3, 0, 0, 1};  // σxx 2, σzz −3, τxy 1
  const auto x = fem::plane_load(s, {1, 0, 0});
  CHECK(x.tension == Approx(2));
  CHECK(x.shear == Approx(1));
  const auto z = fem::plane_load(s, {0, 0, 1});
  CHECK(z.tension == 0);  // compression is ignored
  CHECK(z.shear == Approx(0).margin(1e-12));
  // Uniaxial tension of 4: σ1 = 4, τmax = 2.
  CHECK(fem::utilisation({4, 0, 0, 0, 0, 0}, 40, 20) == Approx(4.0 / 40 + 2.0 / 20));
}

TEST_CASE("fem: a column under self-weight carries rho g (L - z)", "[fem]") {
  const fem::ColumnCheck c = fem::column_under_self_weight(1.0, 10, 100);
  INFO("iterations " << c.result.iterations << " levels " << c.result.levels);
  REQUIRE(c.result.converged);
  CHECK(c.result.fixed_nodes == 121);  // the 11 × 11 base nodes
  CHECK(c.result.unsupported_pieces == 0);
  for (size_t i = 0; i < c.z.size(); ++i) {
    INFO("z = " << c.z[i]);
    CHECK(c.fem[i] == Approx(c.theory[i]).epsilon(0.05));
  }
}

TEST_CASE("fem: a slender cantilever's root stress matches beam theory", "[fem]") {
  for (double x : {10.0, 50.0}) {  // one depth from the root, and a quarter of the span
    const fem::CantileverCheck c = fem::cantilever_under_self_weight(1.25, 200, 10, x);
    INFO("x = " << x);
    REQUIRE(c.result.converged);
    CHECK(c.fem == Approx(c.theory).epsilon(0.10));
  }
}

TEST_CASE("fem: refining the grid converges the root stress", "[fem]") {
  double s[3];
  const double hs[3] = {2.5, 1.25, 0.625};
  for (int i = 0; i < 3; ++i) s[i] = fem::cantilever_under_self_weight(hs[i], 200, 10, 10).fem;
  INFO(s[0] << " " << s[1] << " " << s[2]);
  CHECK(std::abs(s[2] - s[1]) < std::abs(s[1] - s[0]));
}

TEST_CASE("fem: the same answer with any number of threads, floating pieces held", "[fem]") {
  auto v = fem::voxel_box(6, 6, 30);
  // A loose cube beside the column, and one hanging on the column by an edge only.
  for (const auto& c : fem::voxel_box(3, 3, 3)) v.push_back({c.i + 20, c.j, c.k + 10});
  v.push_back({6, 6, 29});
  fem::FemSettings s;
  fem::FemResult a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = fem::solve_self_weight(v, 1.0, s);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = fem::solve_self_weight(v, 1.0, s);
  }
  CHECK(a.unsupported_pieces == 2);
  CHECK(a.converged);
  CHECK(a.stress == b.stress);
  CHECK(a.iterations == b.iterations);
}
