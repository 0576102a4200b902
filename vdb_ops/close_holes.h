/// @file close_holes.h
/// @brief A scan with a few holes made into the closed, oriented mesh the exact pipeline needs:
/// rims a rounding apart welded, faces of no area dropped, pinched vertices split, each hole's
/// boundary loop filled with the triangulation of its own vertices that has the smallest worst fold
/// and then the least area (Liepa's weight). Refused, with the reason, where a patch would be a
/// guess rather than a repair: a hole too large for the surface around it, a patch that folds back
/// or passes through the mesh, non-manifold edges, or faces that cannot be made to agree.
#pragma once

#include <string>

#include "mesh_topology.h"
#include "triangle_mesh.h"

namespace vdbops {

struct HoleClosingParams {
  /// The patches together may cover at most this share of the surface (an open sheet, a
  /// range scan, has one boundary that is not a hole: its "patch" is as large as itself).
  double max_patch_share = 0.2;
  /// Loops of more vertices are refused (the triangulation is cubic in them).
  size_t max_loop = 600;
  /// A patch face may meet its neighbour (mesh face or patch face) at most this far from flat.
  double max_fold_degrees = 150;
  /// mm: a hole narrower than this on average (patch area over half its perimeter: a crack, a
  /// pinhole) is patched however its patch folds: no print shows it.
  double pinhole = 0.05;
  /// mm: open-boundary vertices closer than this are one vertex (a crack of rounding).
  double weld = 1e-3;
};

struct ClosedHoles {
  TriangleMesh mesh;      ///< welded, closed, manifold, oriented as the input; empty when refused
  MeshTopology topology;  ///< of mesh
  size_t holes = 0;       ///< loops filled
  size_t zipped = 0;      ///< T-junction cracks closed by splitting the face along them
  size_t welded = 0;      ///< open-boundary vertices merged with one within `weld`
  size_t dropped = 0;     ///< faces of no area removed (their cracks zipped)
  size_t split_vertices = 0;  ///< pinched vertices given a copy per extra fan
  size_t flipped_faces = 0;   ///< faces turned to agree with their neighbours
  size_t patch_triangles = 0;
  double patch_area_mm2 = 0;
  size_t largest_loop = 0;  ///< vertices
  std::string why_not;      ///< non-empty when refused

  /// Was anything changed (or found to change, when refused)?
  bool repaired() const {
    return holes + zipped + welded + dropped + split_vertices + flipped_faces > 0;
  }
};

/// @p mesh as read (any indexing); the result is welded by exact position, every input face of
/// any area kept (turned where it disagreed with its neighbours, split where a crack ran along
/// it), the new faces only the patches' (appended after the input's).
ClosedHoles close_holes(const TriangleMesh& mesh, const HoleClosingParams& params = {});

}  // namespace vdbops
