/// @file sdf_from_function.h
/// @brief Level set sampled from an implicit function (negative inside, mm), for generated
/// samples and analytic tests. The function need only be a distance near its zero set; it is
/// redistanced into a proper level set.
#pragma once

#include <functional>

#include "sdf_grid.h"

namespace vdbops {

/// @param f             implicit function of a world point (mm)
/// @param box           region that contains the zero set (world mm)
/// @param voxel_size    mm
/// @param band_voxels   half width of the narrow band, voxel units
SdfGrid sdf_from_function(const std::function<double(const Vec3&)>& f, const Box3& box,
                          double voxel_size, double band_voxels = 3.0);

}  // namespace vdbops
