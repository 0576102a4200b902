/// @file run_settings.h
/// @brief The one place where the user's options become the stages' parameters: the defaults
/// that follow from other options (connector size from the printer, clearance from the
/// material, the FEM's material and weight), the connector sizes the search tries and its
/// fragility scale. Choices that need the model (voxel sizes, the search voxel, Θ's frame)
/// are made by the stages that see it, from these values.
#pragma once

#include "fem/voxel_fem.h"
#include "src/connectors/annealing.h"
#include "src/connectors/connector.h"
#include "src/input/material.h"
#include "src/input/model_input.h"
#include "src/input/resolution.h"
#include "src/labels/label_placement.h"
#include "src/run_options.h"
#include "src/search/search_context.h"

namespace chopper {

struct RunSettings {
  double mm_per_unit = 1;       ///< --units × --scale
  double min_printer_side = 0;  ///< mm
  LoadOptions load;
  ResolutionParams resolution;  ///< the interior band reaches a hollow part's cavity
  MaterialPreset material;
  ConnectorSpec connector;  ///< radius, clearance and depth resolved
  AnnealParams anneal;
  SearchParams search;  ///< all but the model-dependent fields (frame, whole_fits, progress)
  bool labels = true;
  LabelSettings label;
  bool fem = false;  ///< run the FEM: --up given and not --no-fem
  fem::FemSettings fem_settings;
};

/// @throws InputError for an unknown material.
RunSettings run_settings(const RunOptions& options);

}  // namespace chopper
