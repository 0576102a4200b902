/// @file model_input.h
/// @brief Load a mesh file into millimetres and take its defect census.
#pragma once

#include <string>

#include "mesh_reader.h"
#include "vdb_ops/close_holes.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {

struct LoadOptions {
  double scale = 1.0;  ///< mm per file unit (--units × --scale)
  /// Close a scan's few small holes after reading (vdbops::close_holes): mesh and topology are
  /// then the closed mesh's, file_topology the file's, closing what was done or why not.
  bool close_holes = false;
  ReadOptions read;
};

struct LoadedModel {
  std::string path;
  std::string format;
  vdbops::TriangleMesh mesh;           ///< mm (its holes closed, when asked and possible)
  vdbops::MeshTopology topology;       ///< of mesh
  vdbops::MeshTopology file_topology;  ///< of the file as read
  /// What closing the holes did (its mesh is moved into mesh); nothing repaired and why_not
  /// empty when it was not asked or the file is closed already.
  vdbops::ClosedHoles closing;
  vdbops::Box3 box;
  size_t repaired_faces = 0;  ///< malformed face records the reader kept in part
};

/// @throws InputError for unreadable files, no usable triangles, or absurd coordinates.
LoadedModel load_model(const std::string& path, const LoadOptions& options);

}  // namespace chopper
