/// @file load_stage.h
/// @brief Stage "load": the input mesh in millimetres with its defect census, and the user's
/// seam guidance (regions and paint) scaled like it; refuses models no printer run can mean.
#pragma once

#include <string>
#include <vector>

#include "guidance.h"
#include "model_input.h"
#include "printer.h"

namespace chopper {

struct LoadedInput {
  LoadedModel model;
  SeamGuidance guidance;              ///< mm
  double theta0 = 1;                  ///< printer boxes the model's box tiles into (its own axes)
  std::vector<std::string> warnings;  ///< repairs made to the input (closed holes)
};

struct LoadRequest {
  std::string path;
  LoadOptions load;
  std::vector<SeamRegion> avoid, prefer;  ///< INPUT's units
  std::vector<std::string> paint;         ///< PLYs
  double search_voxels = 160;             ///< the paint is sampled at half a search voxel
  PrinterBox printer;
  bool rotate = true;
};

/// @throws InputError for unreadable input, coordinates beyond single precision, or a model of
/// more than 100,000 printer volumes (a units mistake).
LoadedInput load_input(const LoadRequest& request);

}  // namespace chopper
