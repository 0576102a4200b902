/// @file tet_fem.h
/// @brief The check of the voxel FEM: the same self-weight problem on a tetrahedral mesh of the
/// solid's closed surface (TetGen, quality mesh), solved with 10-node quadratic tetrahedra
/// (4-point Gauss, exact for their stiffness) and a sparse Cholesky factorisation. Quadratic
/// elements bend without the locking of linear ones, so a mesh of a few elements through a
/// section carries the beam-theory stress; the voxels' staircase boundary plays no part.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "voxel_fem.h"

namespace fem {

struct TetMesh {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<int, 4>> tets;  ///< positively oriented corners
};

/// TetGen could not mesh the surface (open, self-intersecting or degenerate input).
struct TetgenError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A quality tetrahedral mesh (radius-edge ratio ≤ 2, volume ≤ @p max_volume mm³) of the solid
/// bounded by a closed, non-self-intersecting triangle surface. @throws TetgenError
TetMesh tetrahedralize_surface(const std::vector<Eigen::Vector3d>& vertices,
                               const std::vector<std::array<int, 3>>& triangles, double max_volume);

struct TetFemStats {
  size_t tets = 0, nodes = 0, dofs = 0, fixed_nodes = 0;
  int unsupported_pieces = 0;   ///< pieces touching no support, held at their own lowest nodes
  double max_displacement = 0;  ///< mm
  double seconds = 0;
  bool solved = false;  ///< false when the factorisation failed (a singular system)
};

/// The solved problem: displacements on the quadratic mesh, and the stress at any point.
class TetSolution {
 public:
  TetSolution(const TetMesh& mesh, const FemSettings& settings);
  const TetFemStats& stats() const { return stats_; }
  /// Stress (MPa) at @p p, from the element holding it; none outside the mesh.
  std::optional<Stress> stress_at(const Eigen::Vector3d& p) const;

 private:
  struct Element {
    std::array<int, 10> nodes;         ///< 4 corners, then edges 01 12 02 03 13 23
    Eigen::Matrix<double, 4, 4> bary;  ///< barycentric coordinates = bary · (1, x, y, z)
  };
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<Element> elements_;
  Eigen::VectorXd displacement_;
  Eigen::Matrix<double, 6, 6> D_;
  TetFemStats stats_;
  // Point location: elements by the cells of a uniform grid their boxes touch.
  Eigen::Vector3d origin_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::vector<int>> cells_;
};

}  // namespace fem
