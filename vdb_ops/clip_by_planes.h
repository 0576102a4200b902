/// @file clip_by_planes.h
/// @brief A BSP leaf as a level set: φ_part = max(φ_model, max_i s_i(n_i·x − d_i)) on the same
/// grid, and the snap that makes the remeshed cut faces exactly planar.
#pragma once

#include <vector>

#include "sdf_grid.h"
#include "triangle_mesh.h"

namespace vdbops {

/// The model's level set intersected with the half-spaces (voxels along each new face are
/// activated, everything on the far side becomes outside).
SdfGrid clip_by_planes(const SdfGrid& model, const std::vector<HalfSpace>& keep);

/// Move every vertex that lies on a cut face (within @p tolerance of a plane and at least
/// @p tolerance inside the model) exactly onto that plane, so mating faces are coplanar, and every
/// surface vertex up to a voxel beyond a plane back onto it.
/// @return the number of vertices moved
size_t snap_to_planes(TriangleMesh& mesh, const SdfGrid& model, const std::vector<HalfSpace>& keep,
                      double tolerance);

}  // namespace vdbops
