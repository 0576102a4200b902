/// @file sdf_to_mesh.h
/// @brief Level set → closed triangle mesh (OpenVDB volumeToMesh, quads split along their
/// shorter diagonal, degenerate faces removed).
#pragma once

#include <vector>

#include "geometry.h"
#include "sdf_grid.h"
#include "triangle_mesh.h"

namespace vdbops {

struct SdfToMeshParams {
  double adaptivity = 0.0;  ///< 0 = uniform; up to 1 merges flat regions into fewer faces
};

TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params = {});

/// As sdf_to_mesh, at @p params' adaptivity inside the boxes @p fine and at the larger
/// @p far_adaptivity elsewhere (OpenVDB's spatial adaptivity): a part built at a fine voxel for
/// one detail, meshed as finely only around it.
TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params, double far_adaptivity,
                         const std::vector<Box3>& fine);

}  // namespace vdbops
