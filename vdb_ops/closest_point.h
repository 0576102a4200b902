/// @file closest_point.h
/// @brief Exact closest points on a triangle set: the triangles bucketed in a uniform grid and
/// searched in growing shells of cells until no closer triangle can remain. Queries are const
/// and safe from many threads.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "triangle_mesh.h"

namespace vdbops {

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5) and the
/// feature it lies on: 0 the face, 1 + k corner k, 4 + k the edge from corner k to k + 1.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature);

class TriangleIndex {
 public:
  struct Hit {
    Vec3 point;
    uint32_t triangle = 0;
    int feature = 0;                                            ///< as closest_on_triangle's
    double distance = std::numeric_limits<double>::infinity();  ///< infinity: none in reach
  };

  /// @p mesh is copied; @p cell_hint > 0 sets the bucket size (mm), else ~2 mean triangle sizes.
  explicit TriangleIndex(TriangleMesh mesh, double cell_hint = 0);

  /// The closest point of the set to @p p, if one lies within @p reach.
  Hit closest(const Vec3& p, double reach = std::numeric_limits<double>::infinity()) const;

  /// The cells of a lattice of cubes of side @p cell from @p box's low corner over @p box that
  /// a triangle comes within @p reach of, in lattice order (parallel).
  std::vector<Box3> cells_near(const Box3& box, double cell, double reach) const;

  /// The triangles within @p eps of @p p, in ascending order (appended to @p out, cleared first).
  void touching(const Vec3& p, double eps, std::vector<uint32_t>& out) const;

  const TriangleMesh& mesh() const { return mesh_; }
  /// Unit normal of triangle @p t, as wound.
  const Vec3& face_normal(uint32_t t) const { return normals_[t]; }

 private:
  int clamp_cell(int c, int a) const;
  /// The cells along axis @p a that the points of @p poly fall in (clamped to the grid).
  void cell_range(const std::vector<Vec3>& poly, int a, int& c0, int& c1) const;
  /// The point of triangle @p t closest to @p p (closest_on_triangle's @p feature).
  Vec3 closest_on(uint32_t t, const Vec3& p, int& feature) const;
  /// Is triangle @p t surely farther than @p d from @p p (its bounding sphere is)?
  bool beyond(uint32_t t, const Vec3& p, double d) const;
  size_t index(int i, int j, int k) const { return (size_t(k) * n_[1] + j) * n_[0] + i; }

  TriangleMesh mesh_;
  std::vector<Vec3> normals_;
  /// Each triangle's bounding sphere (its box's centre, the farthest corner's distance): a
  /// query skips a triangle whose sphere is farther than the best so far without the exact
  /// closest point.
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  Vec3 lo_;
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<uint32_t> start_;  ///< cell c's triangles: items_[start_[c] .. start_[c + 1])
  std::vector<uint32_t> items_;
};

}  // namespace vdbops
