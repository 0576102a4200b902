/// @file part_files.h
/// @brief The printable files of the kit: parts/part_NN.stl (print pose) with a thumbnail,
/// assembled/part_NN.stl (model coordinates), parts/pin_NN.stl, each with its report entry
/// and print estimate.
#pragma once

#include <vector>

#include "output_folder.h"
#include "report.h"
#include "src/input/material.h"
#include "src/labels/label_placement.h"
#include "src/parts/part_stage.h"
#include "src/parts/pins.h"
#include "src/search/bsp_tree.h"

namespace chopper {

struct KitMeshes {
  std::vector<vdbops::TriangleMesh> assembled;   ///< per written part, model coordinates
  std::vector<vdbops::TriangleMesh> printables;  ///< parts, then pins, print poses
  std::vector<vdbops::TriangleMesh> light;       ///< per written part, BuiltPart::light
  std::vector<const Part*> leaves;               ///< the leaf of each written part
  std::vector<std::string> files;                ///< of each printable, as the report names it
};

/// Writes every built part that meshed (a sliver that did not leaves a gap in the numbers)
/// and every pin, and adds them to @p report (parts, pins, parts_volume_mm3).
/// @param tree  the chosen tree (for each part's face-down cut)
KitMeshes write_part_files(std::vector<BuiltPart>& parts, std::vector<Pin>& pins,
                           const BspTree& tree, const std::vector<PartLabel>& labels,
                           const MaterialPreset& material, const StagingFolder& out,
                           RunReport& report);

}  // namespace chopper
