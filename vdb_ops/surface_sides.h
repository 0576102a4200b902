/// @file surface_sides.h
/// @brief Where an open or broken input can be trusted as the surface: the triangles the level
/// set's zero crossing runs along, alone, and which of their sides is outside. A scan's sheet
/// qualifies; its inner sheets, flaps, overlapping scans and the caps over its holes do not, and
/// keep the level set's surface.
#pragma once

#include <cstdint>
#include <vector>

#include "closest_point.h"
#include "sdf_grid.h"

namespace vdbops {

struct SurfaceTrust {
  /// Per triangle: +1 outward as wound, −1 inward, 0 not to be snapped to.
  std::vector<signed char> side;
  /// Per triangle, bit k: corner k is on an open or non-manifold edge (a hole's rim). A closest
  /// point there, or on an edge between two such corners, lies beyond the sheet (over the hole,
  /// whose cap is the level set's), not on it.
  std::vector<uint8_t> rim_corners;
  size_t trusted = 0;  ///< triangles with a side

  /// May a closest point on @p feature (closest_on_triangle's) of triangle @p t be snapped to?
  bool on_sheet(uint32_t t, int feature) const {
    const uint8_t r = rim_corners[t];
    if (feature >= 1 && feature <= 3) return !(r >> (feature - 1) & 1);
    if (feature >= 4) return !(r >> (feature - 4) & 1 && r >> ((feature - 3) % 3) & 1);
    return true;
  }
};

/// Per triangle of @p input's mesh: trusted, with the side the level set's outside is on, when
/// @p sdf (the mesh's level set) crosses zero across the whole triangle with its outside on one
/// side — probes a voxel apart over it, ¾ voxel off each side, leaving out those within half a
/// voxel of its rim corners and edges — and no other sheet of the input lies within ¾ voxel of it
/// (overlapping scans: their sheets disagree by their noise, and a surface snapped to whichever is
/// nearest would zigzag between them). Not trusted: some probe without the crossing, no probe left,
/// a degenerate face.
SurfaceTrust surface_sides(const TriangleIndex& input, const SdfGrid& sdf);

/// surface_sides against a finer level set of the same input that covers only @p within (a
/// part's own grid): the triangles overlapping that box are tested against @p sdf, at its
/// voxel, the others get no side; the rims are @p whole's (surface_sides of the input).
SurfaceTrust surface_sides_within(const TriangleIndex& input, const SdfGrid& sdf,
                                  const SurfaceTrust& whole, const Box3& within);

}  // namespace vdbops
