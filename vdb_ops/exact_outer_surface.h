/// @file exact_outer_surface.h
/// @brief A part made the way a mesh cutter makes it, where the input allows: the closed
/// input's own triangles clipped exactly by the part's cell, each cut face triangulated in its
/// plane from the input's outline on it (joined along the cell's edges, so the part's edges are
/// sharp), and only connector and label geometry kept from the remeshed level set, its rims
/// holes in the cut faces. Every edge and corner of the input survives, in the input's own
/// triangle count, with no snapping or decimation. Any doubt (an input edge on a cut plane, an
/// outline that does not close, a connector reaching the outer surface, input surface inside
/// the solid, a volume that is not the level set's) returns the reason instead, and the caller
/// keeps the level set's surface.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geometry.h"
#include "sdf_grid.h"
#include "triangle_mesh.h"

namespace vdbops {

/// @p mesh welded by exact position (weld_exact) and wound outward (reversed when
/// @p orientation < 0): what every part clips.
TriangleMesh welded_outward(const TriangleMesh& mesh, double orientation);

struct ExactSurfaceParams {
  double plane_tolerance = 1e-5;  ///< mm: a remeshed vertex this close to a cut plane is on it
  /// mm: a kept face's corner this close to one cut plane (and no other) is put onto it
  double rim_reach = 0.5;
  /// mm: the result's volume may differ from the remeshed part's by this much times its area
  /// (the level set's own error is a fraction of a voxel; a wrong cut face is far more).
  double volume_slack = 0.5;
  /// Remeshed vertices (off the cut planes) of geometry the input does not have: connectors,
  /// labels, a hollow's cavity. Their faces are kept as remeshed, as are those of every vertex
  /// beyond a cut plane (a peg).
  std::function<bool(const Vec3&)> keep;
  /// mm: input surface deeper inside the level set than this is an inner sheet of a
  /// self-intersecting input, which no part may have.
  double inside_limit = 2;
};

/// Where a face of an exact part comes from.
enum class FaceSource : uint8_t { remeshed, input, cut_face };

struct ExactSurface {
  TriangleMesh mesh;               ///< empty when @p failure says why not
  std::vector<FaceSource> source;  ///< per face of mesh
  std::string failure;
};

/// The part of @p input (welded_outward) in @p cell, with the connector and label geometry of
/// @p remeshed (the part's level set meshed: closed, manifold, outward, its cut faces on the
/// planes of @p cell). @p level_set is the input's, before the clip and the edits. Closed and
/// manifold by construction when no failure is given (the caller checks it as any surface).
ExactSurface exact_outer_surface(const TriangleMesh& remeshed, const std::vector<HalfSpace>& cell,
                                 const TriangleMesh& input, const SdfGrid& level_set,
                                 const ExactSurfaceParams& params);

}  // namespace vdbops
