/// @file kit_pictures.h
/// @brief The kit's overview pictures and its one-file print job: preview.png (assembled),
/// exploded.png (the cuts opened as explode.h says) and parts.3mf (every printable in a row).
#pragma once

#include <string>
#include <vector>

#include "output_folder.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// @param colours  the part number of each mesh (pictures colour a part by its number)
/// @param exploded the offset of each mesh in exploded.png
void render_kit_pictures(const std::vector<vdbops::TriangleMesh>& assembled,
                         const std::vector<size_t>& colours,
                         const std::vector<vdbops::Vec3>& exploded, const vdbops::Vec3& up,
                         const StagingFolder& out);

/// parts.3mf: the print-ready parts (and pins) in a row, 10 mm apart, each a named object.
void write_parts_3mf(const std::vector<vdbops::TriangleMesh>& printables,
                     const std::vector<std::string>& files, const std::string& path);

}  // namespace chopper
