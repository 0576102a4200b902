/// @file simplify_mesh.h
/// @brief Quadric edge-collapse simplification with OpenMesh's decimater (no collapse that
/// flips a face's normal by more than a set angle or breaks the manifold): lighter copies of
/// the parts for the kit's 3D viewer, and the print meshes within a distance tolerance with
/// their cut faces, connectors and labels kept exactly.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "vdb_ops/closest_point.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct SimplifyParams {
  size_t target_triangles = 2000;
  double max_normal_change_deg = 45;  ///< a collapse may not turn any face further
};

/// @p mesh (closed and manifold) with about params.target_triangles triangles, or fewer
/// collapses where the normal bound stops them; the mesh itself when it is already as small.
vdbops::TriangleMesh simplify_mesh(const vdbops::TriangleMesh& mesh, const SimplifyParams& params);

struct BoundedSimplifyParams {
  double tolerance = 0.01;  ///< mm: no removed vertex farther than this from the result
  /// mm: the same for a vertex on no triangle of the input (the level set's own surface, itself
  /// a resampling: an open input's caps, overlapping sheets and rims); 0 = tolerance. Needs
  /// input.
  double level_set_tolerance = 0;
  double plane_tolerance = 1e-5;      ///< mm: a vertex this close to a cut plane is on it
  double max_normal_change_deg = 60;  ///< a collapse may not turn any face further
  /// Vertices removed only where the surface stays the same (a flat fan, within its plane):
  /// connector and label geometry.
  std::function<bool(const vdbops::Vec3&)> frozen;
  /// The input the outer surface was put onto (or null): a collapse whose every new face has
  /// its three corners on one of its triangles moves the surface off the input by nothing, and
  /// is allowed wherever the drift bound would stop it (a faceted input's creases and corners).
  const vdbops::TriangleIndex* input = nullptr;
  double on_input = 1e-5;  ///< mm: a vertex this close to an input triangle is on it
  /// mm: a collapse that is not exact and makes an edge longer than this is also checked edge
  /// by edge against the surface it replaces (0: every one). Exact collapses make long faces,
  /// across which the removed vertex's distance alone misses a crease.
  double checked_edge = 0;
  /// A larger mesh is decimated in slabs of about this many faces, in parallel, the vertices
  /// two slabs share kept (a part decimates serially: one large part would use one core).
  size_t block_faces = 200000;
};

/// @p mesh (closed and manifold; a part of @p cell) with every collapse the bounds allow:
/// vertices are removed, never moved, so those kept stay where they were; cut faces stay on
/// their planes with their outlines; vertices on two planes stay, and those frozen where their
/// fan is not flat. A collapse that leaves the surface on the input is allowed wherever the
/// others are not (params.input). The mesh
/// itself (or, in slabs, that slab) when OpenMesh cannot take it or nothing collapses. The same
/// result with any number of threads.
vdbops::TriangleMesh simplify_within(const vdbops::TriangleMesh& mesh,
                                     const std::vector<vdbops::HalfSpace>& cell,
                                     const BoundedSimplifyParams& params);

}  // namespace chopper
