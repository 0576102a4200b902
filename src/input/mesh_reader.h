/// @file mesh_reader.h
/// @brief Readers for STL (ASCII/binary), OBJ, PLY (ASCII, binary LE/BE, faces and tristrips) and
/// OFF that keep every face exactly as the file gives it: no welding, no dropped non-manifold or
/// degenerate faces. Polygons are fan-triangulated. Errors are InputError naming the file.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct ReadOptions {
  uint64_t max_file_bytes = 4ULL << 30;  ///< refuse larger files before reading them
};

struct ReadResult {
  vdbops::TriangleMesh mesh;
  std::string format;         ///< "stl-binary", "stl-ascii", "obj", "ply-ascii", ...
  size_t repaired_faces = 0;  ///< malformed face records read as far as they were valid
  /// Per vertex, 0..1 (PLY red/green/blue); empty when the file has no colours.
  std::vector<std::array<float, 3>> vertex_colours;
};

/// The bytes of a regular file of at most @p max_bytes. @throws InputError naming @p path: missing,
/// unreadable, a directory (not a @p kind), a device or pipe, or over the limit (set by
/// @p limit_option, named in the message when not empty).
std::string read_file_bytes(const std::string& path, uint64_t max_bytes, const std::string& kind,
                            const std::string& limit_option = "");

/// Does @p path end in .stl, .obj, .ply or .off (any case)?
bool has_mesh_extension(const std::string& path);

/// Reads @p path by its extension (or by content when the extension is unknown), checks that
/// there is at least one triangle and that every coordinate is finite.
ReadResult read_mesh(const std::string& path, const ReadOptions& options = {});

// Per-format parsers over the whole file's bytes; @p name is used in error messages.
ReadResult parse_stl(const std::string& bytes, const std::string& name);
ReadResult parse_obj(const std::string& bytes, const std::string& name);
ReadResult parse_ply(const std::string& bytes, const std::string& name);
ReadResult parse_off(const std::string& bytes, const std::string& name);

}  // namespace chopper
