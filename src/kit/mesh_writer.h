/// @file mesh_writer.h
/// @brief Binary STL output (the part files) and OBJ (debugging, samples).
#pragma once

#include <string>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// @throws std::runtime_error when the file cannot be written completely.
void write_stl(const std::string& path, const vdbops::TriangleMesh& mesh);
void write_obj(const std::string& path, const vdbops::TriangleMesh& mesh);

}  // namespace chopper
