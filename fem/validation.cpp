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

void box_surface(const Eigen::Vector3d& size, std::vector<Eigen::Vector3d>& vertices,
                 std::vector<std::array<int, 3>>& triangles) {
  vertices.clear();
  for (int n = 0; n < 8; ++n)
    vertices.push_back({(n & 1) * size.x(), ((n >> 1) & 1) * size.y(), ((n >> 2) & 1) * size.z()});
  // Two outward triangles per face (corner n at bit 0: x, bit 1: y, bit 2: z).
  triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
}

TetCantileverCheck tet_cantilever_under_self_weight(double length, double depth, double x,
                                                    double max_volume) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  box_surface({length, depth, depth}, v, t);
  FemSettings s;
  s.fixed_node = [](const Eigen::Vector3d& p) { return p.x() < 1e-9; };
  const TetSolution sol(tetrahedralize_surface(v, t, max_volume), s);
  TetCantileverCheck c;
  c.stats = sol.stats();
  // σxx on a 9 × 9 lattice of the section, least-squares slope against z.
  double sz = 0, ss = 0, szz = 0, szs = 0, n = 0;
  for (int i = 1; i <= 9; ++i)
    for (int j = 1; j <= 9; ++j) {
      const double y = depth * i / 10, z = depth * j / 10;
      const auto st = sol.stress_at({x, y, z});
      if (!st) continue;
      const double zc = z - 0.5 * depth, sig = (*st)[0];
      sz += zc;
      ss += sig;
      szz += zc * zc;
      szs += zc * sig;
      n += 1;
    }
  c.fem = n > 2 ? (n * szs - sz * ss) / (n * szz - sz * sz) * 0.5 * depth : 0;
  const double q = s.material.density * s.gravity * depth * depth;
  const double I = depth * depth * depth * depth / 12;
  c.theory = q * (length - x) * (length - x) / 2 * (0.5 * depth) / I;
  return c;
}

}  // namespace fem
