#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "fem/hex_element.h"

using namespace fem;

TEST_CASE("hex_element: stiffness is symmetric with exactly six rigid-body modes", "[fem]") {
  const Material m;
  const ElementStiffness K = hex_stiffness(2.0, m);
  CHECK((K - K.transpose()).norm() < 1e-9 * K.norm());
  Eigen::SelfAdjointEigenSolver<ElementStiffness> eig(K);
  const auto& ev = eig.eigenvalues();
  const double top = ev.maxCoeff();
  int zero = 0;
  for (int i = 0; i < 24; ++i) {
    CHECK(ev[i] > -1e-9 * top);
    zero += ev[i] < 1e-9 * top;
  }
  CHECK(zero == 6);
  // A translation and a rotation cost no energy.
  Eigen::Matrix<double, 24, 1> u;
  for (int n = 0; n < 8; ++n) {
    const double x = n & 1, y = (n >> 1) & 1;
    u.segment<3>(3 * n) << -y, x, 0;  // rotation about z
  }
  CHECK((K * u).norm() < 1e-9 * top);
}

TEST_CASE("hex_element: uniaxial stretch gives sigma = E eps with free lateral faces", "[fem]") {
  Material m;
  m.poisson_ratio = 0.0;  // no lateral coupling: sigma_xx = E eps_xx exactly
  const double h = 1.0, eps = 1e-3;
  Eigen::Matrix<double, 24, 1> u = Eigen::Matrix<double, 24, 1>::Zero();
  for (int n = 0; n < 8; ++n) u[3 * n] = eps * (n & 1) * h;
  const Eigen::Matrix<double, 6, 1> stress =
      elasticity_matrix(m) * strain_displacement(h, 0.5, 0.5, 0.5) * u;
  CHECK(stress[0] == Approx(m.young_modulus * eps));
  CHECK(std::abs(stress[1]) < 1e-12);
  CHECK(std::abs(stress[5]) < 1e-12);
}
