/// @file write_3mf.h
/// @brief 3MF output through lib3mf (Debian's lib3mf 1.8): every print-ready part as a named mesh
/// object in millimetres, laid out side by side so a slicer opens them apart. Only write_3mf.cpp
/// includes lib3mf's headers.
#pragma once

#include <string>
#include <vector>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct NamedMesh {
  std::string name;
  const vdbops::TriangleMesh* mesh = nullptr;
  vdbops::Vec3 offset;  ///< added to every vertex
};

/// The object name of an output file: "parts/part_00.stl" → "part_00".
inline std::string object_name(const std::string& file) {
  const size_t start = file.rfind('/') + 1;  // 0 without a folder
  return file.substr(start, file.rfind('.') - start);
}

/// @throws std::runtime_error when lib3mf fails or the file cannot be written
void write_3mf(const std::string& path, const std::vector<NamedMesh>& objects);

struct Read3mfObject {
  std::string name;
  size_t vertices = 0, triangles = 0;
  double volume_mm3 = 0;
};

/// The mesh objects of a 3MF as lib3mf reads them back (for tests and checks).
std::vector<Read3mfObject> read_3mf_objects(const std::string& path);

}  // namespace chopper
