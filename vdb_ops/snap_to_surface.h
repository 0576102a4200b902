/// @file snap_to_surface.h
/// @brief A remeshed part put back onto the input's own surface: marching cubes places its
/// vertices by interpolating a sampled distance, which rounds sharp edges by up to a voxel and
/// misses curved surfaces by a fraction of one. Every outer vertex moves to its closest point on
/// the input (those on a cut face's rim to the closest point on the input's line across that
/// plane), then edges whose midpoint still misses the input by more than a tolerance are split
/// there, a few rounds, which walks the chords across an edge of the input onto it. Cut faces
/// stay on their planes and whatever a predicate marks (connectors, labels) stays as meshed.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "closest_point.h"
#include "geometry.h"
#include "surface_sides.h"
#include "triangle_mesh.h"

namespace vdbops {

struct SnapParams {
  double reach = 1;         ///< mm: a vertex farther than this from the input stays (a voxel)
  double tolerance = 0.01;  ///< mm: an edge whose midpoint misses the input by more is split
  /// mm: an input vertex or crease point the surface misses by more pulls the nearest face or
  /// edge onto it (0: no coverage step)
  double cover_tolerance = 0;
  int refine_rounds = 4;
  double plane_tolerance = 1e-5;  ///< mm: a vertex this close to a cell's plane is on it
  /// −1 when the input's triangles wind inward (its normals are flipped for the tests).
  double input_orientation = 1;
  /// Where an open input may be snapped to (surface_sides): a closest point on an untrusted
  /// triangle or beyond a rim leaves the vertex where it is. Null: everywhere, every triangle
  /// facing input_orientation.
  const SurfaceTrust* trust = nullptr;
  /// Vertices this returns true for are never moved, nor their edges split.
  std::function<bool(const Vec3&)> frozen;
  /// The input's sharp corners (sharp_corners): the nearest outer vertex of each goes there.
  const std::vector<Vec3>* corners = nullptr;
  /// The input's creases (sharp_creases): with cover_tolerance, points along them pull the
  /// surface in as the input's vertices do.
  const std::vector<std::array<Vec3, 2>>* creases = nullptr;
};

/// The vertices of @p mesh (welded here by position) where three of its faces meet at
/// independent normals (|det| > 0.25, e.g. a box's corners, a cone's apex): snapping moves the
/// nearest vertex of a part onto each, which chords and creases alone never reach.
std::vector<Vec3> sharp_corners(const TriangleMesh& mesh);

/// The edges of @p mesh (welded here by position; closed and manifold) whose two faces' normals
/// differ by more than @p min_angle_deg.
std::vector<std::array<Vec3, 2>> sharp_creases(const TriangleMesh& mesh, double min_angle_deg = 20);

struct SnapStats {
  size_t moved = 0;         ///< vertices put onto the input
  size_t corners = 0;       ///< of them, onto a sharp corner
  size_t rim_moved = 0;     ///< of them, on a cut face's rim
  size_t onto_creases = 0;  ///< then moved from beside an input crease onto it
  size_t split_edges = 0;   ///< refinement (coverage vertices included)
  size_t flipped = 0;       ///< edges flipped onto the input after it
  size_t reverted = 0;      ///< moves undone because a face would have turned over
};

/// @p mesh (closed, manifold, outward; its cut-face vertices exactly on the planes of @p cell)
/// with its outer surface on @p input. Topology is unchanged except by the splits, which keep
/// the mesh closed and manifold.
TriangleMesh snap_to_surface(const TriangleMesh& mesh, const std::vector<HalfSpace>& cell,
                             const TriangleIndex& input, const SnapParams& params,
                             SnapStats* stats = nullptr);

}  // namespace vdbops
