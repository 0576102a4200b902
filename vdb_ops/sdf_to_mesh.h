/// @file sdf_to_mesh.h
/// @brief Level set → closed triangle mesh (OpenVDB volumeToMesh, quads split along their
/// shorter diagonal, degenerate faces removed).
#pragma once

#include "sdf_grid.h"
#include "triangle_mesh.h"

namespace vdbops {

struct SdfToMeshParams {
  double adaptivity = 0.0;  ///< 0 = uniform; up to 1 merges flat regions into fewer faces
};

TriangleMesh sdf_to_mesh(const SdfGrid& sdf, const SdfToMeshParams& params = {});

}  // namespace vdbops
