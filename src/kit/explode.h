/// @file explode.h
/// @brief How the kit comes apart, in the pictures and in the viewer alike: every cut opens
/// along its normal, the root cut first and furthest, each deeper cut over its own share of the
/// way and by a distance that shrinks with depth — so the model stays recognisable at every
/// amount (pushing every part out from each of its cut faces scattered a 12-part bunny).
#pragma once

#include <vector>

#include "report.h"

namespace chopper {

struct ExplodeCut {
  vdbops::Vec3 normal;
  int depth = 0;        ///< of the node it splits (the root: 0)
  double distance = 0;  ///< mm each side moves at full explosion
};

/// One per report.cuts entry; @p diagonal is the model's.
std::vector<ExplodeCut> explode_cuts(const RunReport& report, double diagonal);

/// The offset of each report.parts entry at explosion @p amount (0 = assembled, 1 = fully).
std::vector<vdbops::Vec3> explode_offsets(const RunReport& report, double diagonal, double amount);

}  // namespace chopper
