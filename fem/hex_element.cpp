#include "hex_element.h"

#include <cmath>

namespace fem {

Eigen::Matrix<double, 6, 6> elasticity_matrix(const Material& m) {
  const double E = m.young_modulus, nu = m.poisson_ratio;
  const double c = E / ((1 + nu) * (1 - 2 * nu));
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) D(i, j) = c * (i == j ? 1 - nu : nu);
  for (int i = 3; i < 6; ++i) D(i, i) = c * (1 - 2 * nu) / 2;
  return D;
}

StrainDisplacement strain_displacement(double h, double xi, double eta, double zeta) {
  StrainDisplacement B = StrainDisplacement::Zero();
  const double p[3] = {xi, eta, zeta};
  for (int n = 0; n < 8; ++n) {
    const int c[3] = {n & 1, (n >> 1) & 1, (n >> 2) & 1};
    // Shape function N = Π (c ? p : 1 - p); derivative along axis a in world units.
    double dN[3];
    for (int a = 0; a < 3; ++a) {
      double d = (c[a] ? 1.0 : -1.0) / h;
      for (int b = 0; b < 3; ++b)
        if (b != a) d *= c[b] ? p[b] : 1 - p[b];
      dN[a] = d;
    }
    const int k = 3 * n;
    B(0, k) = dN[0];
    B(1, k + 1) = dN[1];
    B(2, k + 2) = dN[2];
    B(3, k + 1) = dN[2];
    B(3, k + 2) = dN[1];
    B(4, k) = dN[2];
    B(4, k + 2) = dN[0];
    B(5, k) = dN[1];
    B(5, k + 1) = dN[0];
  }
  return B;
}

ElementStiffness hex_stiffness(double h, const Material& m) {
  const Eigen::Matrix<double, 6, 6> D = elasticity_matrix(m);
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  const double weight = h * h * h / 8.0;
  ElementStiffness K = ElementStiffness::Zero();
  for (double a : g)
    for (double b : g)
      for (double c : g) {
        const StrainDisplacement B = strain_displacement(h, a, b, c);
        K += B.transpose() * D * B * weight;
      }
  return K;
}

}  // namespace fem
