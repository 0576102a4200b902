/// @file print_estimate.h
/// @brief Rough material and time for printing a part on a desktop FDM printer, so a user sees
/// the cost of the kit before slicing. The model (documented in the README): three 0.4 mm walls
/// and top/bottom skins (surface area × 1.2 mm), 15 % infill of the rest, 1.75 mm filament,
/// 8 mm³/s deposition and 2 s per 0.2 mm layer for travel and layer changes.
#pragma once

namespace chopper {

struct PrintEstimate {
  double deposited_cm3 = 0;
  double grams = 0;
  double filament_m = 0;
  double hours = 0;
};

/// @param volume_mm3  solid volume; @param area_mm2  surface area; @param height_mm  print height
/// @param density_g_cm3  of the material
PrintEstimate estimate_print(double volume_mm3, double area_mm2, double height_mm,
                             double density_g_cm3);

}  // namespace chopper
