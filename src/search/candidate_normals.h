/// @file candidate_normals.h
/// @brief Plane normals tried at every cut (Section 3.1): the 129 vertices of a thrice-subdivided
/// octahedron, one of each opposite pair.
#pragma once

#include <vector>

#include "vdb_ops/geometry.h"

namespace chopper {

std::vector<vdbops::Vec3> octahedron_normals(int subdivisions = 3);

}  // namespace chopper
