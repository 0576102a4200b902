#include "plate_packing.h"

#include <algorithm>
#include <numeric>

namespace chopper {
namespace {

struct Rect {
  double x = 0, y = 0, w = 0, d = 0;
  bool contains(const Rect& o) const {
    return o.x >= x && o.y >= y && o.x + o.w <= x + w && o.y + o.d <= y + d;
  }
};

/// One plate's free space as maximal free rectangles (Jylänki's MaxRects).
class Plate {
 public:
  Plate(double w, double d) { free_.push_back({0, 0, w, d}); }

  /// Best short-side fit for a w × d box (either way round); false if none.
  bool best_fit(double w, double d, Rect& at, bool& turned, double& score) const {
    bool found = false;
    for (const Rect& f : free_)
      for (int t = 0; t < 2; ++t) {
        const double bw = t ? d : w, bd = t ? w : d;
        if (bw > f.w + 1e-9 || bd > f.d + 1e-9) continue;
        const double s = std::min(f.w - bw, f.d - bd);
        if (!found || s < score) {
          found = true;
          score = s;
          at = {f.x, f.y, bw, bd};
          turned = t == 1;
        }
      }
    return found;
  }

  void occupy(const Rect& used) {
    std::vector<Rect> next;
    for (const Rect& f : free_) {
      if (used.x >= f.x + f.w || used.x + used.w <= f.x || used.y >= f.y + f.d ||
          used.y + used.d <= f.y) {
        next.push_back(f);
        continue;
      }
      // The parts of f left, right, below and above the used box.
      if (used.x > f.x) next.push_back({f.x, f.y, used.x - f.x, f.d});
      if (used.x + used.w < f.x + f.w)
        next.push_back({used.x + used.w, f.y, f.x + f.w - used.x - used.w, f.d});
      if (used.y > f.y) next.push_back({f.x, f.y, f.w, used.y - f.y});
      if (used.y + used.d < f.y + f.d)
        next.push_back({f.x, used.y + used.d, f.w, f.y + f.d - used.y - used.d});
    }
    // Drop rectangles inside others.
    free_.clear();
    for (size_t i = 0; i < next.size(); ++i) {
      bool inside = false;
      for (size_t j = 0; j < next.size() && !inside; ++j)
        inside = j != i && next[j].contains(next[i]) &&
                 (!next[i].contains(next[j]) || j < i);  // of two equal ones keep the first
      if (!inside) free_.push_back(next[i]);
    }
  }

 private:
  std::vector<Rect> free_;
};

}  // namespace

std::vector<PlacedFootprint> pack_plates(const std::vector<Footprint>& items, double bed_w,
                                         double bed_d, double spacing) {
  std::vector<size_t> order(items.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return items[a].w * items[a].d > items[b].w * items[b].d;
  });
  // Each box takes its spacing on the high sides; the bed grows by one spacing to match.
  const double W = bed_w + spacing, D = bed_d + spacing;
  std::vector<Plate> plates;
  std::vector<PlacedFootprint> out(items.size());
  for (size_t i : order) {
    const double w = items[i].w + spacing, d = items[i].d + spacing;
    // The first plate that takes it (fills early plates), at its best position there.
    int best_plate = -1;
    Rect at;
    bool turned = false;
    double score = 0;
    for (size_t p = 0; p < plates.size() && best_plate < 0; ++p)
      if (plates[p].best_fit(w, d, at, turned, score)) best_plate = int(p);
    if (best_plate < 0) {
      plates.emplace_back(W, D);
      best_plate = int(plates.size() - 1);
      if (!plates.back().best_fit(w, d, at, turned, score)) {
        // Larger than the bed (a part placed diagonally): alone, where it was.
        out[i] = {best_plate, 0, 0, false};
        plates.back().occupy({0, 0, W, D});
        continue;
      }
    }
    plates[best_plate].occupy(at);
    out[i] = {best_plate, at.x, at.y, turned};
  }
  return out;
}

}  // namespace chopper
