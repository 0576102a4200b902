/// @file shape_csg.h
/// @brief Level-set CSG with implicit solids (connectors, labels): each edit adds (union) or
/// removes (difference) a shape given by a function that is negative inside and a distance, or a
/// lower bound on one, near its zero set. Only the voxels inside the shape's box are touched.
#pragma once

#include <functional>
#include <vector>

#include "sdf_grid.h"

namespace vdbops {

struct ShapeEdit {
  std::function<double(const Vec3&)> sdf;  ///< negative inside, mm
  Box3 box;                                ///< contains the shape's zero set
  bool add = true;                         ///< union when true, difference when false
};

/// The level set with every edit applied, adds before removals (so a pocket is never refilled).
SdfGrid apply_shapes(const SdfGrid& grid, const std::vector<ShapeEdit>& edits);

}  // namespace vdbops
