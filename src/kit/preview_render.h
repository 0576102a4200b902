/// @file preview_render.h
/// @brief A small software rasterizer for preview pictures: each mesh in its own colour, flat
/// shaded with a key and a fill light, z-buffered, written as PNG (libpng).
#pragma once

#include <string>
#include <vector>

#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct RenderView {
  int width = 800, height = 800;
  double azimuth_deg = 35, elevation_deg = 25;  ///< camera direction, looking at the centre
  size_t first_colour = 0;                      ///< colour of meshes[0] (part number)
  std::vector<size_t> colours;                  ///< colour per mesh; empty = first_colour + index
  vdbops::Vec3 up{0, 0, 1};                     ///< the world direction shown upright
};

/// The colour of part number @p i in every picture and the viewer (golden-angle hues), 0..1.
vdbops::Vec3 part_colour(size_t i);

/// Renders @p meshes (world mm) into @p path. @throws std::runtime_error if it cannot write.
void render_preview(const std::vector<vdbops::TriangleMesh>& meshes, const std::string& path,
                    const RenderView& view = {});

}  // namespace chopper
