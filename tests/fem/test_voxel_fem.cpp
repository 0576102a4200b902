#include <catch2/catch.hpp>

#include <cmath>

#include <tbb/global_control.h>

#include "fem/voxel_fem.h"

using fem::Voxel;

namespace {

std::vector<Voxel> box(int nx, int ny, int nz) {
  std::vector<Voxel> v;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) v.push_back({i, j, k});
  return v;
}

const double kRhoG = fem::Material{}.density * 9.81;  // N/mm³

/// Cantilever along x, fixed at x = 0, under self-weight along −z: the bending stress at the
/// fibre of the section at @p x, from a line fitted through the element layers' σ_xx.
double fibre_stress(double h, double length, double depth, double x) {
  const int nx = int(std::lround(length / h)), nd = int(std::lround(depth / h));
  fem::FemSettings s;
  s.fixed_node = [](const Eigen::Vector3d& p) { return p.x() < 1e-9; };
  s.tolerance = 1e-8;
  const auto v = box(nx, nd, nd);
  const fem::FemResult r = fem::solve_self_weight(v, h, s);
  REQUIRE(r.converged);
  const int col = std::clamp(int(x / h), 0, nx - 1);
  // Least-squares slope of σ_xx against z over the elements of the column of voxels at x.
  double sz = 0, ss = 0, szz = 0, szs = 0, n = 0;
  for (size_t e = 0; e < v.size(); ++e) {
    if (v[e].i != col) continue;
    const double z = (v[e].k + 0.5) * h - 0.5 * depth, sig = r.stress[e][0];
    sz += z;
    ss += sig;
    szz += z * z;
    szs += z * sig;
    n += 1;
  }
  const double slope = (n * szs - sz * ss) / (n * szz - sz * sz);
  return slope * 0.5 * depth;
}

}  // namespace

TEST_CASE("fem: plane traction splits into tension and shear", "[fem]") {
  fem::Stress s{2, 0, -3, 0, 0, 1};  // σxx 2, σzz −3, τxy 1
  const auto x = fem::plane_load(s, {1, 0, 0});
  CHECK(x.tension == Approx(2));
  CHECK(x.shear == Approx(1));
  const auto z = fem::plane_load(s, {0, 0, 1});
  CHECK(z.tension == 0);  // compression is ignored
  CHECK(z.shear == Approx(0).margin(1e-12));
}

TEST_CASE("fem: a column under self-weight carries rho g (L - z)", "[fem]") {
  const double h = 1, L = 100;
  const auto v = box(10, 10, int(L / h));
  fem::FemSettings s;
  s.support = fem::Support::plane;
  s.tolerance = 1e-8;
  const fem::FemResult r = fem::solve_self_weight(v, h, s);
  INFO("iterations " << r.iterations << " levels " << r.levels << " residual " << r.residual);
  REQUIRE(r.converged);
  CHECK(r.fixed_nodes == 121);  // the 11 × 11 base nodes
  CHECK(r.unsupported_pieces == 0);
  for (int layer : {20, 35, 50, 65, 80}) {
    double mean = 0;
    int n = 0;
    for (size_t e = 0; e < v.size(); ++e)
      if (v[e].k == layer) {
        mean += r.stress[e][2];
        ++n;
      }
    mean /= n;
    const double z = (layer + 0.5) * h;
    CHECK(mean == Approx(-kRhoG * (L - z)).epsilon(0.05));
  }
}

TEST_CASE("fem: a slender cantilever's root stress matches beam theory", "[fem]") {
  const double L = 200, d = 10, h = 1.25;
  const double q = kRhoG * d * d, I = d * d * d * d / 12;
  for (double x : {d, 0.25 * L}) {
    const double M = q * (L - x) * (L - x) / 2;
    const double expect = M * (d / 2) / I;  // tension at the top fibre
    INFO("x = " << x);
    CHECK(fibre_stress(h, L, d, x) == Approx(expect).epsilon(0.10));
  }
}

TEST_CASE("fem: refining the grid converges the root stress", "[fem]") {
  const double L = 200, d = 10;
  const double s1 = fibre_stress(2.5, L, d, d), s2 = fibre_stress(1.25, L, d, d),
               s3 = fibre_stress(0.625, L, d, d);
  INFO(s1 << " " << s2 << " " << s3);
  CHECK(std::abs(s3 - s2) < std::abs(s2 - s1));
}

TEST_CASE("fem: the same answer with any number of threads, floating pieces held", "[fem]") {
  auto v = box(6, 6, 30);
  // A loose cube beside the column: no support reaches it.
  for (const auto& c : box(3, 3, 3)) v.push_back({c.i + 20, c.j, c.k + 10});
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
  CHECK(a.unsupported_pieces == 1);
  CHECK(a.converged);
  CHECK(a.stress == b.stress);
  CHECK(a.iterations == b.iterations);
}
