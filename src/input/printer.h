/// @file printer.h
/// @brief The print volume, units of input files, and the fit test of a box against the printer.
#pragma once

#include <array>
#include <string>

#include "vdb_ops/geometry.h"

namespace chopper {

/// The six orders in which a box's axes can go along the printer's (the identity first).
inline constexpr std::array<std::array<int, 3>, 6> kPermutations{
    {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

struct PrinterBox {
  vdbops::Vec3 size;  ///< mm
  double diagonal() const { return vdbops::norm(size); }
};

/// Parse "XxYxZ" (mm, e.g. "250x210x210"). @throws InputError naming @p option.
PrinterBox parse_printer(const std::string& text, const std::string& option = "--printer");

/// Millimetres per unit for "mm", "cm", "m", "in". @throws InputError.
double unit_scale(const std::string& units);

/// Does a box of @p extent fit the printer? With @p rotate: in any of the 6 axis orders, or
/// turned about one printer axis (a bar across the bed's diagonal).
bool fits_printer(const vdbops::Vec3& extent, const PrinterBox& printer, bool rotate);

/// Does an a × b rectangle fit an A × B one at some angle?
bool rectangle_fits_rotated(double a, double b, double A, double B);

/// Number of printer boxes that tile @p extent in a regular grid (Θ of the paper), using the
/// best axis permutation when @p rotate.
double tiling_count(const vdbops::Vec3& extent, const PrinterBox& printer, bool rotate);

}  // namespace chopper
