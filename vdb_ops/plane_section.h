/// @file plane_section.h
/// @brief The exact cross-section of a closed, outward-oriented triangle mesh on a plane: the
/// segments where its triangles cross the plane, each with the in-plane outward normal of its
/// triangle, and the signed in-plane distance to that outline. What a joint thinner than the
/// search grid's voxel is designed from (a 4 mm wall is two voxels of a coarse grid, but its
/// section's outline is exact here).
#pragma once

#include <array>
#include <vector>

#include "triangle_mesh.h"

namespace vdbops {

/// Where triangle @p tri of @p mesh crosses @p plane: false when it does not (a vertex on the
/// plane counts as above it). The same edge of the neighbouring triangle gives the same point
/// to the bit, welded or not: each crossing is computed from the edge's lexicographically lower
/// end.
bool plane_crossing(const TriangleMesh& mesh, const std::array<uint32_t, 3>& tri,
                    const Plane& plane, Vec3 ends[2]);

class PlaneSection {
 public:
  /// In-plane coordinates of a point are (u·x, v·x) for the orthonormal axes @p u, @p v of
  /// @p plane. Every triangle of the mesh that crosses the plane is cut.
  /// @param reach  distances are exact up to this much (mm), clamped beyond
  /// @param orientation  −1 for a mesh that winds inward
  PlaneSection(const TriangleMesh& mesh, const Plane& plane, const Vec3& u, const Vec3& v,
               double reach, double orientation = 1);

  /// Negative inside the section, magnitude the distance to its outline, clamped at ±reach.
  /// The sign is the nearest segment's side, its two segments' joint side at a shared end (the
  /// 2D angle-weighted pseudonormal); farther than reach from every segment, the parity of the
  /// outline's crossings along +u. Both exact for a closed mesh's section.
  double signed_distance(double pu, double pv) const;

  size_t segments() const { return seg_.size(); }
  /// Does the ray from (pu, pv) along +u cross the outline an odd number of times?
  bool inside_by_parity(double pu, double pv) const;
  double reach() const { return reach_; }

 private:
  struct Segment {
    double a[2], b[2];  ///< ends (u, v)
    double n[2];        ///< outward unit normal in the plane
  };
  std::vector<Segment> seg_;
  double reach_ = 0, cell_ = 1, u0_ = 0, v0_ = 0;
  int nu_ = 0, nv_ = 0;
  std::vector<uint32_t> start_, index_;  ///< bucket grid: cell k holds index_[start_[k]..]
};

}  // namespace vdbops
