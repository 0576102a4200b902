/// @file sdf_grid.h
/// @brief Opaque handle to a narrow-band signed distance level set (an OpenVDB FloatGrid).
/// Negative inside, world millimetres. Copies share the (immutable) grid; operations that change
/// a level set return a new SdfGrid. Only vdb_ops/*.cpp see OpenVDB (via detail/openvdb_grid.h).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "geometry.h"

namespace vdbops {

class SdfGrid {
 public:
  struct Impl;

  SdfGrid();
  explicit SdfGrid(std::shared_ptr<const Impl> impl);

  bool empty() const;            ///< no surface and nothing inside
  double voxel_size() const;     ///< mm
  double exterior_band() const;  ///< mm of distance kept outside the surface
  double interior_band() const;  ///< mm of distance kept inside the surface
  size_t active_voxels() const;
  size_t memory_bytes() const;
  Box3 active_bounds() const;  ///< world box of the active voxels
  double volume() const;       ///< mm³ enclosed by the zero level set
  double area() const;         ///< mm² of the zero level set
  /// Trilinear sample at a world point; clamps to ±band outside the narrow band.
  double sample(const Vec3& world) const;
  /// Trilinear samples at many world points, in parallel (the fast path for query loops).
  std::vector<double> sample(const std::vector<Vec3>& world) const;

  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// @p sdf with a flat copy of every value around its band: sampling it (SdfGrid::sample and the
/// queries of sdf_sampling.h) gives the same values faster (an array read, no tree walk). For the
/// small grids sampled millions of times (the search grid); @p sdf itself if the box holds
/// more than @p max_voxels voxels.
SdfGrid with_dense_copy(const SdfGrid& sdf, size_t max_voxels);

/// Ballpark active-voxel count of a level set with the given band around a surface of
/// @p area_mm2: the estimate the memory guard uses before any grid is built.
size_t estimate_active_voxels(double area_mm2, double voxel_mm, double band_voxels_total);
/// Bytes per active voxel used for memory estimates (tree + build temporaries).
constexpr double kBytesPerActiveVoxel = 40.0;

}  // namespace vdbops
