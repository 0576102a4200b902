#include "validation.h"

#include <algorithm>
#include <cmath>

namespace fem {

std::vector<Voxel> voxel_box(int nx, int ny, int nz) {
  std::vector<Voxel> v;
  v.reserve(size_t(nx) * ny * nz);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) v.push_back({i, j, k});
  return v;
}

ColumnCheck column_under_self_weight(double h, double side, double length) {
  const int ns = int(std::lround(side / h)), nz = int(std::lround(length / h));
  const auto v = voxel_box(ns, ns, nz);
  FemSettings s;
  s.support = Support::plane;
  s.tolerance = 1e-8;
  ColumnCheck c;
  c.result = solve_self_weight(v, h, s);
  const double rho_g = s.material.density * s.gravity;
  for (double f : {0.2, 0.35, 0.5, 0.65, 0.8}) {
    const int layer = int(f * nz);
    double mean = 0;
    int n = 0;
    for (size_t e = 0; e < v.size(); ++e)
      if (v[e].k == layer) {
        mean += c.result.stress[e][2];
        ++n;
      }
    const double z = (layer + 0.5) * h;
    c.z.push_back(z);
    c.fem.push_back(mean / n);
    c.theory.push_back(-rho_g * (nz * h - z));
  }
  return c;
}

CantileverCheck cantilever_under_self_weight(double h, double length, double depth, double x) {
  const int nx = int(std::lround(length / h)), nd = int(std::lround(depth / h));
  FemSettings s;
  s.fixed_node = [](const Eigen::Vector3d& p) { return p.x() < 1e-9; };
  s.tolerance = 1e-8;
  const auto v = voxel_box(nx, nd, nd);
  CantileverCheck c;
  c.result = solve_self_weight(v, h, s);
  const int col = std::clamp(int(x / h), 0, nx - 1);
  double sz = 0, ss = 0, szz = 0, szs = 0, n = 0;
  for (size_t e = 0; e < v.size(); ++e) {
    if (v[e].i != col) continue;
    const double z = (v[e].k + 0.5) * h - 0.5 * depth, sig = c.result.stress[e][0];
    sz += z;
    ss += sig;
    szz += z * z;
    szs += z * sig;
    n += 1;
  }
  c.fem = (n * szs - sz * ss) / (n * szz - sz * sz) * 0.5 * depth;
  const double q = s.material.density * s.gravity * depth * depth;
  const double I = depth * depth * depth * depth / 12;
  c.theory = q * (length - x) * (length - x) / 2 * (0.5 * depth) / I;
  return c;
}

}  // namespace fem
