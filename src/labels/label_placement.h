/// @file label_placement.h
/// @brief Where each part's labels go: on every cut face of a part, the text "N-M" (this part's
/// number, then the part it joins there), at the point of the face farthest from the model's
/// surface, the part's other cuts and the connectors on that face, sized to the room there.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "label_shape.h"
#include "src/connectors/connector.h"
#include "src/search/bsp_tree.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct PartLabel {
  int part = -1;  ///< part id
  int cut = -1;   ///< index into the tree's cuts
  std::string text;
  LabelPlacement at;
};

struct LabelSettings {
  bool emboss = false;      ///< raised text: only where no part mates (not used on cut faces)
  double depth = 0.6;       ///< mm
  double stroke = 0.8;      ///< mm: two 0.4 mm nozzle lines
  double min_height = 3.0;  ///< mm; smaller text is skipped
  double max_height = 8.0;
};

/// @param number  part id → the number printed (the part's file number)
/// @param skipped receives "part N, cut K: why" for faces that got no label
std::vector<PartLabel> place_labels(const vdbops::SdfGrid& solid,
                                    const vdbops::SolidSamples& samples, const BspTree& tree,
                                    const std::vector<Connector>& connectors,
                                    const ConnectorSpec& spec, const std::map<int, int>& number,
                                    const LabelSettings& settings,
                                    std::vector<std::string>* skipped);

}  // namespace chopper
