#include "material.h"

#include "src/errors.h"

namespace chopper {

MaterialPreset material_preset(const std::string& name, const std::string& option) {
  // Moduli and densities are datasheet values of common filaments; strengths are the lower,
  // inter-layer figures; clearances are what fits first time on a tuned 0.4 mm-nozzle printer
  // (PETG and ABS string and shrink, resin prints tight).
  static const MaterialPreset presets[] = {
      {"pla", 0.20, 3500, 0.36, 1.24, 40, 24},
      {"petg", 0.25, 2100, 0.38, 1.27, 35, 21},
      {"abs", 0.25, 2200, 0.35, 1.04, 30, 18},
      {"resin", 0.10, 2500, 0.35, 1.18, 45, 27},
  };
  for (const auto& p : presets)
    if (p.name == name) return p;
  throw InputError(option + " '" + name + "': expected pla, petg, abs or resin");
}

}  // namespace chopper
