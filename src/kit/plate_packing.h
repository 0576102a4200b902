/// @file plate_packing.h
/// @brief `--pack`: print boxes arranged onto as few build plates as possible. 2D bin packing by
/// maximal free rectangles (best short-side fit, largest footprint first, 90° turns allowed),
/// a new plate only when no open plate takes the next box.
#pragma once

#include <vector>

namespace chopper {

struct Footprint {
  double w = 0, d = 0;  ///< mm along the bed's x and y
};

struct PlacedFootprint {
  int plate = 0;
  double x = 0, y = 0;  ///< low corner on the bed, mm
  bool turned = false;  ///< w and d swapped
};

/// One entry per footprint, in input order. Footprints are kept @p spacing apart (not from the
/// bed's edges); one larger than the bed either way gets a plate of its own at (0, 0).
std::vector<PlacedFootprint> pack_plates(const std::vector<Footprint>& items, double bed_w,
                                         double bed_d, double spacing);

}  // namespace chopper
