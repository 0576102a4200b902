#include "print_estimate.h"

#include <algorithm>
#include <cmath>

namespace chopper {

PrintEstimate estimate_print(double volume, double area, double height, double density) {
  constexpr double kShell = 1.2, kInfill = 0.15, kFlow = 8.0, kLayer = 0.2, kPerLayer = 2.0;
  constexpr double kFilamentArea = M_PI * 0.875 * 0.875;  // mm² of 1.75 mm filament
  const double shell = std::min(volume, area * kShell);
  const double deposited = shell + kInfill * (volume - shell);
  PrintEstimate e;
  e.deposited_cm3 = deposited / 1000;
  e.grams = e.deposited_cm3 * density;
  e.filament_m = deposited / kFilamentArea / 1000;
  e.hours = (deposited / kFlow + std::ceil(height / kLayer) * kPerLayer) / 3600;
  return e;
}

}  // namespace chopper
