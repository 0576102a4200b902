/// @file winding_number.h
/// @brief Generalised winding number of a triangle soup (Jacobson et al. 2013), evaluated with the
/// hierarchical far-field expansion of Barill et al. 2018 ("Fast Winding Numbers"): a BVH whose
/// nodes carry the dipole (order 1) and quadrupole (order 2) moments of their triangles; a node
/// far enough from the query (distance > beta × radius) is replaced by its expansion, near
/// leaves are summed exactly with the Van Oosterom–Strackee solid angle.
///
/// w ≈ 1 inside a closed outward-oriented surface, ≈ 0 outside, ±0.5 across holes; |w| ≥ 0.5
/// is "inside" for any orientation. Thread-safe for concurrent queries after construction.
#pragma once

#include <memory>

#include "triangle_mesh.h"

namespace vdbops {

class WindingNumber {
 public:
  /// @param beta      accuracy: a node is expanded when |q - centre| > beta · radius (Barill: 2)
  /// @param max_edge  triangles with a longer edge are split first (w is additive, so this is
  ///                  exact): large triangles would otherwise give every BVH node a large
  ///                  radius and defeat the far-field expansion. 0 = no splitting.
  explicit WindingNumber(const TriangleMesh& mesh, double beta = 2.0, double max_edge = 0.0);
  ~WindingNumber();
  WindingNumber(WindingNumber&&) noexcept;
  WindingNumber& operator=(WindingNumber&&) noexcept;

  /// Winding number at @p q (world units of the mesh).
  double operator()(const Vec3& q) const;
  /// Exact brute-force sum over all triangles (for tests).
  double exact(const Vec3& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdbops
