/// @file detail/openvdb_grid.h
/// @brief What SdfGrid holds; included only by vdb_ops/*.cpp.
#pragma once

#include <functional>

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

/// Turns into leaves the inside tiles under every 8³ block of the box of the grid's active voxels
/// and inside tiles whose centre
/// (world) @p near accepts: an edit is about to put a zero crossing there, and volumeToMesh only
/// sees crossings inside leaves.
void touch_inside_blocks(openvdb::FloatGrid& grid, const std::function<bool(const Vec3&)>& near);

/// The distance a voxel stands for: inactive inside voxels (and tiles) are at least the interior
/// band @p interior deep, whatever value they hold (OpenVDB keeps −background there).
template <typename Iter>
double band_value(const Iter& it, double interior) {
  return it.isValueOn() || *it > 0 ? double(*it) : -interior;
}

/// Store @p v clamped to the bands: active inside (−interior, background), else an inactive
/// ±background.
template <typename Iter>
void set_band_value(Iter& it, double v, float background, double interior) {
  if (v >= background) {
    it.setValue(background);
    it.setValueOff();
  } else if (v <= -interior) {
    it.setValue(-background);
    it.setValueOff();
  } else {
    it.setValue(float(v));
    it.setValueOn();
  }
}

/// Registers OpenVDB's grid types once; cheap to call repeatedly.
void ensure_openvdb_initialized();

}  // namespace vdbops
