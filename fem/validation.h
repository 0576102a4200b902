/// @file validation.h
/// @brief Closed-form cases the solver is checked against (tests) and reported on (benchmark):
/// a column under self-weight, σzz(z) = −ρ g (L − z), and a slender cantilever, σ = M c / I with
/// M = ρ g A (L − x)² / 2.
#pragma once

#include <vector>

#include "tet_fem.h"
#include "voxel_fem.h"

namespace fem {

std::vector<Voxel> voxel_box(int nx, int ny, int nz);

struct ColumnCheck {
  std::vector<double> z, fem, theory;  ///< mean σzz of the layer at height z, MPa
  FemResult result;
};
/// A square column of side @p side and length @p length standing on its base (plane support).
ColumnCheck column_under_self_weight(double h, double side, double length);

struct CantileverCheck {
  double fem = 0, theory = 0;  ///< bending stress at the top fibre of the section at x, MPa
  FemResult result;
};
/// A square beam fixed at x = 0, loaded by its weight along −z; the fibre stress at @p x is the
/// slope of a least-squares line through the section's σxx times half the depth.
CantileverCheck cantilever_under_self_weight(double h, double length, double depth, double x);

/// The closed surface of the box [0, size] (12 triangles, outward).
void box_surface(const Eigen::Vector3d& size, std::vector<Eigen::Vector3d>& vertices,
                 std::vector<std::array<int, 3>>& triangles);

struct TetCantileverCheck {
  double fem = 0, theory = 0;  ///< as CantileverCheck, from σxx sampled across the section
  TetFemStats stats;
};
/// The same cantilever on TetGen's tetrahedra (volume bound @p max_volume mm³).
TetCantileverCheck tet_cantilever_under_self_weight(double length, double depth, double x,
                                                    double max_volume);

}  // namespace fem
