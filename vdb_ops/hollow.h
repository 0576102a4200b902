/// @file hollow.h
/// @brief A part as a shell: everything deeper than a wall below its surface becomes a closed
/// cavity, except a cap under every cut face and cylinders kept solid around connectors.
#pragma once

#include <vector>

#include "sdf_grid.h"

namespace vdbops {

/// A capped cylinder of material the cavity must not reach (a connector and its walls).
struct SolidCylinder {
  Vec3 centre;             ///< on the axis, halfway along
  Vec3 axis;               ///< unit
  double radius = 0;       ///< mm
  double half_length = 0;  ///< mm
  /// Signed distance (negative inside).
  double distance(const Vec3& p) const;
};

struct HollowSpec {
  double wall = 2.0;                ///< mm of material under the model's surface
  double cap = 2.0;                 ///< mm of material under every cut face
  std::vector<HalfSpace> faces;     ///< the part's cut faces
  std::vector<SolidCylinder> keep;  ///< kept solid
};

/// φ_shell = max(φ, −c) with c = max(φ + wall, face distance + cap, −keep): negative in the
/// cavity. @throws std::invalid_argument when the grid's interior band is thinner than
/// wall + 2 voxels (the cavity's surface would fall where there are no distances).
/// @param removed_mm3  when given, the cavity's volume (voxels that turned from inside to outside)
SdfGrid hollow(const SdfGrid& part, const HollowSpec& spec, double* removed_mm3 = nullptr);

}  // namespace vdbops
