/// @file up_guess.h
/// @brief Which way is up when the user did not say (--up): the axis direction (±x, ±y, ±z)
/// on which the model stands on its largest stable base — the convex hull of its lowest points,
/// with the centre of its points over it. Pictures and the 3D viewer start from it.
#pragma once

#include <vector>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct UpGuess {
  vdbops::Vec3 up{0, 0, 1};
  double base_area_mm2 = 0;  ///< of the base it stands on (0: none found, +z kept)
};

/// @param meshes  the parts, model coordinates
UpGuess guess_up(const std::vector<vdbops::TriangleMesh>& meshes);

}  // namespace chopper
