/// @file material.h
/// @brief Print materials (`--material`): the connector clearance that fits on a typical
/// well-tuned FDM printer (resin: SLA/MSLA), and the properties the FEM and the estimates use.
#pragma once

#include <string>

namespace chopper {

struct MaterialPreset {
  std::string name;
  double clearance_mm;  ///< connector clearance, radial and at the pocket bottom
  double young_mpa;     ///< Young's modulus, N/mm²
  double poisson;
  double density_g_cm3;
  double tensile_mpa;  ///< strength across layers (the weak direction of a print)
  double shear_mpa;
};

/// "pla", "petg", "abs", "resin". @throws InputError naming @p option.
MaterialPreset material_preset(const std::string& name, const std::string& option = "--material");

}  // namespace chopper
