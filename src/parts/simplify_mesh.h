/// @file simplify_mesh.h
/// @brief Quadric edge-collapse simplification with OpenMesh's decimater (no collapse that
/// flips a face's normal by more than a set angle or breaks the manifold): lighter copies of
/// the parts for the kit's 3D viewer. The print files are never simplified here.
#pragma once

#include <cstddef>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct SimplifyParams {
  size_t target_triangles = 2000;
  double max_normal_change_deg = 45;  ///< a collapse may not turn any face further
};

/// @p mesh (closed and manifold) with about params.target_triangles triangles, or fewer
/// collapses where the normal bound stops them; the mesh itself when it is already as small.
vdbops::TriangleMesh simplify_mesh(const vdbops::TriangleMesh& mesh, const SimplifyParams& params);

}  // namespace chopper
