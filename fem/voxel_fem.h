/// @file voxel_fem.h
/// @brief Linear elasticity under self-weight on a voxel model: 8-node hexahedra (one per voxel,
/// closed-form trilinear stiffness, 2×2×2 Gauss), supports at the lowest nodes along gravity,
/// conjugate gradients preconditioned by a geometric multigrid V-cycle (voxels coarsened 2×
/// per level, coarse elements weighted by their fill, Jacobi smoothing, a sparse Cholesky at the
/// coarsest level). Matrix-free, threaded, deterministic for any thread count.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "hex_element.h"

namespace fem {

/// A voxel of the lattice: it spans [i, i+1] × [j, j+1] × [k, k+1] in units of the voxel size.
struct Voxel {
  int i = 0, j = 0, k = 0;
};

/// One key for a lattice point (21 bits per axis, coordinates from −2²⁰ to 2²⁰ − 1): the hash
/// key of voxels and nodes.
inline uint64_t lattice_key(int i, int j, int k) {
  const uint64_t o = 1u << 20;
  return (uint64_t(i + o) << 42) | (uint64_t(j + o) << 21) | uint64_t(k + o);
}

enum class Support {
  lowest,  ///< the lowest 5 % of the exterior nodes along gravity (at least 20), the paper's rule
  plane,   ///< every node within half a voxel of the lowest point: a figure standing on a table
};

struct FemSettings {
  Material material;
  Eigen::Vector3d up{0, 0, 1};  ///< unit; gravity pulls along −up
  double gravity = 9.81;        ///< m/s²
  Support support = Support::lowest;
  double support_fraction = 0.05;
  int min_support_nodes = 20;
  /// When set, replaces the support rule: is the node at this lattice position (× h, mm) fixed?
  std::function<bool(const Eigen::Vector3d&)> fixed_node;
  double tolerance = 1e-6;  ///< relative residual ‖r‖ / ‖f‖
  int max_iterations = 400;
};

/// The support rule on candidate nodes (exterior nodes of a mesh) at heights @p heights along
/// `up`: which of them are fixed, as indices into @p heights. Support::lowest takes the lowest
/// support_fraction (at least min_support_nodes, and every node tied with the last); plane
/// every node within @p plane_band of the lowest. Shared by the voxel and tetrahedral FEMs.
std::vector<size_t> lowest_supports(const std::vector<double>& heights, const FemSettings& s,
                                    double plane_band);

/// Stress tensor, MPa (N/mm²), Voigt order xx, yy, zz, yz, xz, xy.
using Stress = std::array<float, 6>;

struct FemResult {
  std::vector<Stress> stress;  ///< per input voxel, at its centre
  bool converged = false;
  int iterations = 0;
  double residual = 0;  ///< relative
  double seconds = 0;
  int levels = 0;  ///< multigrid levels
  size_t dofs = 0;
  size_t fixed_nodes = 0;
  int unsupported_pieces = 0;   ///< pieces touching no support, held at their own lowest nodes
  double max_displacement = 0;  ///< mm
};

/// Solves for the displacement under gravity and returns the element stresses.
/// @param voxels  the solid (duplicates not allowed); @param h  voxel size, mm
FemResult solve_self_weight(const std::vector<Voxel>& voxels, double h,
                            const FemSettings& settings);

/// On a plane of unit normal @p n: traction t = σn, tension max(0, n·t), shear |t − (n·t)n|.
struct PlaneLoad {
  double tension = 0, shear = 0;
};
PlaneLoad plane_load(const Stress& s, const Eigen::Vector3d& n);

/// How close a point is to failing on its worst plane: max(0, σ1) / tensile + τmax / shear, with
/// σ1 the largest principal stress and τmax = (σ1 − σ3) / 2 (strengths in MPa).
double utilisation(const Stress& s, double tensile, double shear);

/// The von Mises equivalent stress (MPa): what stress.png shows.
double von_mises(const Stress& s);

}  // namespace fem
