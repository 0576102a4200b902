/// @file kit_pictures.h
/// @brief The kit's overview pictures and its one-file print job: preview.png (assembled),
/// exploded.png (each part pushed away from its cut faces) and parts.3mf (every printable in a
/// row).
#pragma once

#include <string>
#include <vector>

#include "output_folder.h"
#include "src/search/bsp_tree.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// @param colours  the part number of each mesh (pictures colour a part by its number)
/// @param leaves   the leaf of each mesh (its cut faces say where to push it)
/// @param push     mm each part moves away from each of its cut faces
void render_kit_pictures(const std::vector<vdbops::TriangleMesh>& assembled,
                         const std::vector<size_t>& colours, const std::vector<const Part*>& leaves,
                         const vdbops::Vec3* up, double push, const StagingFolder& out);

/// parts.3mf: the print-ready parts (and pins) in a row, 10 mm apart, each a named object.
void write_parts_3mf(const std::vector<vdbops::TriangleMesh>& printables,
                     const std::vector<std::string>& files, const std::string& path);

}  // namespace chopper
