/// @file print_placement.h
/// @brief How a part goes on the printer bed: a rotation (model → print) and a translation that
/// puts it at z = 0, x, y ≥ 0 inside the print volume, preferring the largest flat cut face down.
#pragma once

#include <array>
#include <vector>

#include "src/input/printer.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct Placement {
  std::array<vdbops::Vec3, 3> rows{vdbops::Vec3(1, 0, 0), vdbops::Vec3(0, 1, 0),
                                   vdbops::Vec3(0, 0, 1)};  ///< rotation, row-wise
  vdbops::Vec3 translation;
  vdbops::Vec3 print_size;  ///< extent in the printer, mm
  int face_down = -1;       ///< index into the part's cut faces, −1 if none is down
  bool fits = false;

  vdbops::Vec3 apply(const vdbops::Vec3& p) const {
    return vdbops::Vec3(vdbops::dot(rows[0], p), vdbops::dot(rows[1], p), vdbops::dot(rows[2], p)) +
           translation;
  }
};

/// Area (mm²) of the faces of @p mesh lying on each half-space's plane (within @p tol).
std::vector<double> cut_face_areas(const vdbops::TriangleMesh& mesh,
                                   const std::vector<vdbops::HalfSpace>& cuts, double tol);

/// Choose a placement: among the cut faces (largest first, none with anything beyond its plane)
/// one whose face-down pose fits; else the box pose (the search's box or the minimum oriented
/// box, any axis order and side) that fits with the most area on the bed; with @p rotate false,
/// the model orientation. When nothing fits, the pose that misses by the least (fits false).
/// @param hint  axes known to fit (the search's box of this part), tried before the mesh's own
Placement place_for_print(const vdbops::TriangleMesh& mesh,
                          const std::vector<vdbops::HalfSpace>& cuts,
                          const std::vector<double>& face_areas, const PrinterBox& printer,
                          bool rotate, const std::array<vdbops::Vec3, 3>* hint = nullptr);

/// A part whose final surface misses the printer in every pose by a little (the search tests
/// boxes measured on its own grid): the half-spaces, model frame, that take half the overshoot
/// off each end of every axis of its placement @p p that is too long. Empty when @p p fits or
/// misses by more than @p max_trim mm.
std::vector<vdbops::HalfSpace> trim_to_printer(const Placement& p, const PrinterBox& printer,
                                               double max_trim);

vdbops::TriangleMesh transformed(const vdbops::TriangleMesh& mesh, const Placement& p);

}  // namespace chopper
