/// @file model_input.h
/// @brief Load a mesh file into millimetres and take its defect census.
#pragma once

#include <string>

#include "mesh_reader.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {

struct LoadOptions {
  double scale = 1.0;  ///< mm per file unit (--units × --scale)
  ReadOptions read;
};

struct LoadedModel {
  std::string path;
  std::string format;
  vdbops::TriangleMesh mesh;  ///< mm
  vdbops::MeshTopology topology;
  vdbops::Box3 box;
  size_t repaired_faces = 0;  ///< malformed face records the reader kept in part
};

/// @throws InputError for unreadable files, no usable triangles, or absurd coordinates.
LoadedModel load_model(const std::string& path, const LoadOptions& options);

}  // namespace chopper
