/// @file hex_element.h
/// @brief The 8-node trilinear hexahedron of the voxel FEM: a cube of side h, isotropic linear
/// elastic material, stiffness integrated with 2×2×2 Gauss points.
///
/// Node numbering: node n sits at corner (n & 1, (n >> 1) & 1, (n >> 2) & 1) × h; degrees of
/// freedom are ordered (u_x, u_y, u_z) per node, so K is 24 × 24.
#pragma once

#include <Eigen/Core>

namespace fem {

struct Material {
  double young_modulus = 3.5e3;  ///< N/mm² (MPa); PLA
  double poisson_ratio = 0.36;
  double density = 1.24e-6;  ///< kg/mm³; PLA
};

using ElementStiffness = Eigen::Matrix<double, 24, 24>;
using StrainDisplacement = Eigen::Matrix<double, 6, 24>;

/// 6 × 6 isotropic elasticity matrix D (Voigt order xx, yy, zz, yz, xz, xy; engineering shear).
Eigen::Matrix<double, 6, 6> elasticity_matrix(const Material& m);

/// Strain-displacement matrix B at local point (ξ, η, ζ) ∈ [0, 1]³ of a cube of side @p h (mm).
StrainDisplacement strain_displacement(double h, double xi, double eta, double zeta);

/// K = ∫ Bᵀ D B dV over the cube (2×2×2 Gauss; exact for the trilinear element).
ElementStiffness hex_stiffness(double h, const Material& m);

}  // namespace fem
