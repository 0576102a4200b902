/// @file polygon_triangulation.h
/// @brief Triangles of a planar region bounded by closed loops (a cut face: the input's outline,
/// holes where connectors and labels meet it, islands inside those), by ear clipping with each
/// hole bridged into the loop around it. Every triangle uses only the loops' own points, so the
/// faces beside the region (sharing its loops' edges) meet it without T-junctions.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vdbops {

struct Point2 {
  double x = 0, y = 0;
};

/// @p loops index @p points; outer boundaries run counter-clockwise, holes clockwise (islands in
/// a hole counter-clockwise again). Appends counter-clockwise triangles to @p out; false when
/// the loops cross or nest in a way no triangulation covers (then @p out is as it was).
bool triangulate_loops(const std::vector<Point2>& points,
                       const std::vector<std::vector<uint32_t>>& loops,
                       std::vector<std::array<uint32_t, 3>>& out);

}  // namespace vdbops
