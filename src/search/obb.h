/// @file obb.h
/// @brief Oriented boxes of point sets and Θ, the number of printer volumes that tile a box
/// (Section 3.2.1).
#pragma once

#include <array>
#include <vector>

#include "src/input/printer.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

/// Orthonormal axes (rows of the rotation model → box).
struct Frame {
  std::array<vdbops::Vec3, 3> axis{vdbops::Vec3(1, 0, 0), vdbops::Vec3(0, 1, 0),
                                   vdbops::Vec3(0, 0, 1)};
};

struct OrientedBox {
  Frame frame;
  vdbops::Vec3 lo, hi;  ///< extents along the frame's axes
  vdbops::Vec3 size() const { return hi - lo; }
};

/// A frame whose first axis is @p n (unit).
Frame frame_on_normal(const vdbops::Vec3& n);

OrientedBox box_in_frame(const std::vector<vdbops::Vec3f>& points,
                         const std::vector<uint32_t>& subset, const Frame& frame);

/// Approximate minimum-volume oriented box: PCA axes of @p subset, then rounds of 2D
/// minimum-area rectangles (rotating calipers on the projected hull) about each axis; the box
/// itself is that of @p boundary, the points of @p subset that can be extreme (all of them when
/// empty). At most @p max_points are used for the axes.
OrientedBox minimum_obb(const std::vector<vdbops::Vec3f>& points,
                        const std::vector<uint32_t>& subset,
                        const std::vector<uint32_t>& boundary = {}, size_t max_points = 4000);

/// The convex hull of 2D points (x, y pairs), counter-clockwise, without collinear points.
std::vector<std::array<double, 2>> convex_hull_2d(std::vector<std::array<double, 2>> pts);

/// Area of the convex hull of 2D points (x, y pairs), and its perimeter.
void convex_hull_2d(std::vector<std::array<double, 2>> pts, double& area, double& perimeter);

}  // namespace chopper
