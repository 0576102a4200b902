/// @file pins.h
/// @brief Dowel pins, the separate parts of dowel connectors: one per connector, standing on
/// the bed at the printer's corner.
#pragma once

#include <vector>

#include "src/connectors/connector.h"
#include "src/input/printer.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

struct Pin {
  vdbops::TriangleMesh mesh;  ///< print pose
  double radius_mm = 0, length_mm = 0, volume_mm3 = 0;
  int cut = 0;
  int connector = 0;  ///< index among the cut's connectors
};

/// @param voxel  the output voxel (pins are meshed at a fifth of their radius at least)
/// @throws InputError when a pin does not fit the printer
std::vector<Pin> make_pins(const std::vector<Connector>& connectors, size_t cuts,
                           const ConnectorSpec& spec, double voxel, const PrinterBox& printer);

}  // namespace chopper
