/// @file triangle_mesh.h
/// @brief The triangle soup that flows between io, vdb_ops and the core: indexed triangles,
/// with no topology assumed (faces may be duplicated, flipped, non-manifold or unwelded).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry.h"

namespace vdbops {

struct TriangleMesh {
  std::vector<Vec3> vertices;                      ///< world mm
  std::vector<std::array<uint32_t, 3>> triangles;  ///< indices into vertices
};

Box3 bounds(const TriangleMesh& mesh);
/// Sum of triangle areas (mm²); overlapping sheets count twice.
double surface_area(const TriangleMesh& mesh);
/// Divergence-theorem volume (mm³); positive for a closed outward-oriented mesh.
double signed_volume(const TriangleMesh& mesh);
/// Drop vertices no triangle uses (they would distort the bounding box); faces are unchanged.
/// @return the number of vertices removed
size_t remove_unreferenced_vertices(TriangleMesh& mesh);
/// Axis-aligned box [lo, hi] as 12 outward-oriented triangles.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi);
/// Append @p b to @p a (indices re-based).
void append(TriangleMesh& a, const TriangleMesh& b);
/// Bit k set: @p p lies within @p tol of the plane of cell[k] (cells of at most 64 planes).
uint64_t plane_mask(const Vec3& p, const std::vector<HalfSpace>& cell, double tol);
/// Per face, the planes all three of its vertices lie on (the AND of their plane_masks).
std::vector<uint64_t> face_plane_masks(const TriangleMesh& mesh,
                                       const std::vector<uint64_t>& vertex_masks);

}  // namespace vdbops
