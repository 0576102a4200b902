/// @file detail/triangle_band.h
/// @brief The unsigned distance to a triangle set in a narrow band, with each band voxel's
/// nearest triangle: what meshToVolume's UNSIGNED_DISTANCE_FIELD gives, but exact at every band
/// voxel (meshToVolume's run long far out in the band), made leaf by leaf from the triangles
/// whose grown boxes reach it. Included only by vdb_ops/*.cpp (and its test).
#pragma once

#include <vector>

#include <openvdb/openvdb.h>

#include "../geometry.h"

namespace vdbops {

struct TriangleBand {
  openvdb::FloatGrid::Ptr distance;  ///< world units; active within the band, else background
  /// the active voxels' nearest triangle (index in faces); null unless asked for
  openvdb::Int32Grid::Ptr nearest;
};

/// @p points are in the index space of @p xform; @p band is in voxels (the distance's
/// background is band × voxel). A voxel's nearest triangle is the lowest-numbered of those at
/// its distance: the same grid with any thread count. The leaves are made in slabs across x of
/// about @p slab_pairs (leaf, triangle) pairs each (a whole model's would take hundreds of MB).
TriangleBand triangle_band(const std::vector<Vec3>& points,
                           const std::vector<openvdb::Vec3I>& faces,
                           const openvdb::math::Transform::Ptr& xform, double band,
                           bool with_nearest = true, size_t slab_pairs = size_t(1) << 19);

}  // namespace vdbops
