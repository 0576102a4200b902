/// @file model_input.h
/// @brief Load a mesh file into millimetres and take its defect census.
#pragma once

#include <string>

#include "mesh_reader.h"
#include "vdb_ops/close_holes.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {

struct LoadOptions {
  double scale = 1.0;        ///< mm per file unit (--units × --scale)
  bool close_holes = false;  ///< close_small_holes after reading (load_input)
  ReadOptions read;
};

struct LoadedModel {
  std::string path;
  std::string format;
  vdbops::TriangleMesh mesh;           ///< mm (with its holes closed, when close_small_holes could)
  vdbops::MeshTopology topology;       ///< of mesh
  vdbops::MeshTopology file_topology;  ///< of the file as read
  /// What close_small_holes did (its mesh is moved into mesh); holes = 0 and why_not empty
  /// when it was not asked or the file is closed already.
  vdbops::ClosedHoles closing;
  vdbops::Box3 box;
  size_t repaired_faces = 0;  ///< malformed face records the reader kept in part
};

/// @throws InputError for unreadable files, no usable triangles, or absurd coordinates.
LoadedModel load_model(const std::string& path, const LoadOptions& options);

/// A scan with a few small holes, pinched vertices or flipped faces becomes a closed, oriented
/// mesh (vdbops::close_holes), so it is cut exactly as a closed model; anything else is left
/// as read (the winding number makes its level set) with the reason in model.closing.
void close_small_holes(LoadedModel& model);

}  // namespace chopper
