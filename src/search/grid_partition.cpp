#include "grid_partition.h"

#include <algorithm>
#include <cmath>

#include "connector_feasibility.h"
#include "cut_evaluation.h"

namespace chopper {

namespace {

/// How far short of a printer side a cut may slide for better connectors (× the side).
constexpr double kSlide = 0.25;

/// Where along an axis a grid cuts a part: a printer side from the part's end (a hand cut's
/// habit, which can leave a sliver slab at the far end), or at the even split of the part into
/// as many slabs as it needs (never a sliver: every slab is size / n thick).
enum class GridSpacing { from_end, even };

/// @p tree cut until every part fits, with printer sides @p pitch along the world axes; each
/// cut placed by @p spacing_rule or, @p for_connectors, slid from there for better connectors.
BspTree grid_partition(const SearchContext& ctx, BspTree tree, const vdbops::Vec3& pitch,
                       GridSpacing spacing_rule, bool for_connectors) {
  // Each step cuts one part: a model of ~1,000 printer boxes needs more than max_steps (the
  // 3.6 m sculpture's grid stopped short at 400 parts); the cells never outnumber the printer
  // boxes that tile each part's box.
  double tiles = 0;
  for (const auto& p : tree.leaves)
    tiles += p->fits ? 0.0 : tiling_count(p->world_box.size(), PrinterBox{pitch}, false);
  const int max_steps = ctx.params.max_steps + 2 * int(std::min(tiles, 1e6));
  for (int step = 0; step < max_steps; ++step) {
    auto open = std::find_if(tree.leaves.begin(), tree.leaves.end(),
                             [](const auto& p) { return !p->fits; });
    if (open == tree.leaves.end()) break;
    const Part& part = **open;
    const vdbops::Vec3 size = part.world_box.size();
    // Across the axis of the most printer sides first: slabs, then columns, then cells.
    std::array<int, 3> axes{0, 1, 2};
    std::stable_sort(axes.begin(), axes.end(),
                     [&](int a, int b) { return size[a] / pitch[a] > size[b] / pitch[b]; });
    bool cut = false;
    for (int a : axes) {
      if (size[a] <= pitch[a]) break;
      // The cut's offsets from the part's low end, nearest the rule's first: a printer side
      // (a little short: both sides must keep solid, and a box can reach past every interior
      // sample) or the even split; slid up to a quarter side toward the low end where that
      // cut takes connectors better (eq. 4, then the seam: a thin board cut across has no room
      // for one), and for the even split as far the other way, as long as the rest still
      // takes no more slabs.
      const double spacing = std::max(ctx.params.plane_spacing, ctx.grid.voxel_size());
      const double side = pitch[a] - kPrinterShort;
      const int slabs = int(std::ceil(size[a] / side));
      const double first = spacing_rule == GridSpacing::even ? size[a] / slabs : side;
      const double lowest = std::max(first - kSlide * pitch[a], spacing);
      const double highest =
          spacing_rule == GridSpacing::even ? std::min(side, first + kSlide * pitch[a]) : first;
      // The even split keeps its slab count: the rest must take no more than slabs − 1.
      auto keeps_count = [&](double o) {
        return spacing_rule == GridSpacing::from_end || size[a] - o <= (slabs - 1) * side;
      };
      std::vector<double> offsets{first};
      for (int k = 1; k * spacing <= kSlide * pitch[a]; ++k) {
        const double back = first - k * spacing, ahead = first + k * spacing;
        if (back >= lowest && keeps_count(back)) offsets.push_back(back);
        if (ahead <= highest && keeps_count(ahead)) offsets.push_back(ahead);
      }
      CutCandidate best;
      double best_key = 1e300;
      for (double o : offsets) {
        vdbops::Plane plane;
        plane.normal = vdbops::Vec3(a == 0, a == 1, a == 2);
        plane.offset = part.world_box.lo[a] + o;
        if (!plane_splits(ctx, part, plane)) continue;
        CutCandidate c = plane_candidate(ctx, part, plane);
        if (!for_connectors) {
          best = c;
          best_key = 0;
          break;
        }
        const double key =
            connector_feasibility(ctx, part, plane).value + ctx.params.weights.seam * c.seam;
        if (key < best_key) {
          best_key = key;
          best = c;
        }
        if (key == 0) break;  // nothing better further off
      }
      if (best_key < 1e300) {
        tree = apply_cut(ctx, tree, part, best);
        cut = true;
        break;
      }
    }
    if (!cut) break;  // left short of the goal
  }
  return tree;
}

}  // namespace

std::vector<BspTree> grid_partitions(const SearchContext& ctx, const BspTree& start) {
  // The orientations of the fewest printer boxes over the model's box (all six tie for a cube).
  vdbops::Vec3 model_size(0, 0, 0);
  {
    vdbops::Vec3 lo(1e300, 1e300, 1e300), hi = -lo;
    for (const auto& p : start.leaves) {
      lo = vdbops::cwise_min(lo, p->world_box.lo);
      hi = vdbops::cwise_max(hi, p->world_box.hi);
    }
    model_size = hi - lo;
  }
  const size_t orders = ctx.params.rotate ? kPermutations.size() : 1;
  // The printer with its axis perm[a] along world axis a, as a box in the model's frame.
  std::vector<PrinterBox> pitches(orders);
  for (size_t k = 0; k < orders; ++k)
    for (int a = 0; a < 3; ++a) pitches[k].size[a] = ctx.params.printer.size[kPermutations[k][a]];
  const double fewest = tiling_count(model_size, ctx.params.printer, ctx.params.rotate);
  std::vector<BspTree> out;
  std::vector<vdbops::Vec3> tried;  // orders that give the same pitches (a cube) once
  for (const PrinterBox& pitch : pitches) {
    if (tiling_count(model_size, pitch, false) != fewest ||
        std::find(tried.begin(), tried.end(), pitch.size) != tried.end())
      continue;
    tried.push_back(pitch.size);
    for (GridSpacing rule : {GridSpacing::from_end, GridSpacing::even})
      for (bool for_connectors : {false, true}) {
        out.push_back(grid_partition(ctx, start, pitch.size, rule, for_connectors));
        out.back().grid = true;
      }
  }
  return out;
}

}  // namespace chopper
