/// @file detail/openvdb_grid.h
/// @brief What SdfGrid holds; included only by vdb_ops/*.cpp.
#pragma once

#include <openvdb/openvdb.h>

#include "../sdf_grid.h"

namespace vdbops {

struct SdfGrid::Impl {
  openvdb::FloatGrid::Ptr grid;
  double exterior_band = 0;  // mm
  double interior_band = 0;  // mm
};

/// Wrap a finished level set; the bands are read from the grid's background and its most
/// negative active value.
SdfGrid wrap_grid(openvdb::FloatGrid::Ptr grid, double exterior_band_mm, double interior_band_mm);

inline const openvdb::FloatGrid& vdb_grid(const SdfGrid& sdf) { return *sdf.impl().grid; }

/// A uniform transform with voxel size @p h whose index origin sits at @p origin (world), so
/// that models far from the world origin keep full float precision in index space.
openvdb::math::Transform::Ptr make_transform(double h, const Vec3& origin);

/// Registers OpenVDB's grid types once; cheap to call repeatedly.
void ensure_openvdb_initialized();

}  // namespace vdbops
