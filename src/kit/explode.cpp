#include "explode.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "assembly_guide.h"

namespace chopper {

std::vector<ExplodeCut> explode_cuts(const RunReport& r, double diagonal) {
  std::map<int, int> node_depth{{0, 0}};
  std::vector<ExplodeCut> cuts;
  for (const CutReport& c : r.cuts) {
    const int depth = node_depth[c.parent];
    node_depth[c.negative_child] = node_depth[c.positive_child] = depth + 1;
    cuts.push_back({c.normal, depth, 0.12 * diagonal * std::pow(0.7, depth)});
  }
  return cuts;
}

std::vector<vdbops::Vec3> explode_offsets(const RunReport& r, double diagonal, double amount) {
  const std::vector<ExplodeCut> cuts = explode_cuts(r, diagonal);
  int levels = 1;
  for (const ExplodeCut& c : cuts) levels = std::max(levels, c.depth + 1);
  const auto sides = cut_sides(r);
  std::vector<vdbops::Vec3> offsets(r.parts.size());
  for (size_t k = 0; k < cuts.size(); ++k) {
    // Cut k opens over its own share of the way: the root's first.
    const double open = std::clamp(amount * levels - cuts[k].depth, 0.0, 1.0);
    for (int s = 0; s < 2; ++s)
      for (size_t p : sides[k][s])
        offsets[p] += cuts[k].normal * (open * cuts[k].distance * (s ? 1.0 : -1.0));
  }
  return offsets;
}

}  // namespace chopper
