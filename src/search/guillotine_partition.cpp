#include "guillotine_partition.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "beam_search.h"
#include "cut_evaluation.h"
#include "grid_partition.h"

namespace chopper {

namespace {

/// Slab and row widths tried below each printer side, in lattice steps: a narrower slab only
/// pays where it lets the next one start better, a few steps back at most.
constexpr int kWidthSteps = 4;
/// The lattice is the search grid's voxels, coarsened to at most this many cells.
constexpr double kMaxCells = 4e6;
/// ... and to at most this many steps along the printer's shortest side: finer places a cut
/// no better than the printer's own rounding, at the cube of the cost.
constexpr double kStepsPerSide = 40;
constexpr int kUnreachable = std::numeric_limits<int>::max() / 4;

/// The box of the material in a lattice cell (or a union of cells); empty: lo > hi. Solid: it
/// holds interior samples — only those decide which side of a cut a part is (plane_splits),
/// so a cut between two pieces is made only where both sides have some.
struct MaterialBox {
  std::array<float, 3> lo{HUGE_VALF, HUGE_VALF, HUGE_VALF}, hi{-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
  bool solid = false;
  bool empty() const { return lo[0] > hi[0]; }
  void unite(const MaterialBox& b) {
    solid = solid || b.solid;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
};

/// The part's material on a lattice of the search grid's voxel faces.
struct Lattice {
  std::array<double, 3> origin{};
  double step = 1;
  std::array<int, 3> n{};
  std::vector<MaterialBox> cells;  ///< x fastest
  size_t index(int i, int j, int k) const { return (size_t(k) * n[1] + j) * n[0] + i; }
  const MaterialBox& at(const std::array<int, 3>& c) const {
    return cells[index(c[0], c[1], c[2])];
  }
  double face(int axis, int i) const { return origin[axis] + i * step; }
  /// The cell holding @p p (the nearest one for a point outside).
  std::array<int, 3> cell_of(const vdbops::Vec3f& p) const {
    const std::array<float, 3> q{p.x, p.y, p.z};
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(std::floor((q[a] - origin[a]) / step)), 0, n[a] - 1);
    return c;
  }
};

/// A part's box also holds the points of its cut edges within half a search voxel of the
/// search grid's surface (cut_edge_points), which can lie past its own samples: beside a
/// neighbour's bulge, or where the fine surface is beyond the coarse one. Every lattice edge
/// can be a cut edge, so its such points (at the same half-voxel marks) join the boxes of the
/// cells around it, as reach without samples. Only near the surface: deeper points are inside
/// the interior samples' reach.
void add_cut_edge_reach(const SearchContext& ctx, const Part& part, Lattice& L) {
  const double h = ctx.grid.voxel_size();
  const std::array<int, 3> n = L.n;
  std::vector<char> near(L.cells.size(), 0);
  for (uint32_t s : part.surface) {
    const std::array<int, 3> c = L.cell_of(ctx.samples.surface.points[s]);
    // Two cells around: a cell's far edges are its neighbours' own.
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di) {
          const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
          if (i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2])
            near[L.index(i, j, k)] = 1;
        }
  }
  // Each near cell's three edges from its low corner, marked every half voxel from the
  // world's origin (as cut_edge_points marks a line from its point nearest the origin), and
  // the corner itself.
  struct Mark {
    vdbops::Vec3 p;
    std::array<int, 3> vertex;
    int axis;  ///< the edge's axis; −1 for the corner
  };
  std::vector<Mark> marks;
  const double half = 0.5 * h;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        if (!near[L.index(i, j, k)]) continue;
        const vdbops::Vec3 corner(L.face(0, i), L.face(1, j), L.face(2, k));
        marks.push_back({corner, {i, j, k}, -1});
        for (int a = 0; a < 3; ++a) {
          const double x0 = corner[a], x1 = x0 + L.step;
          for (double m = std::floor(x0 / half) + 1; m * half < x1; m += 1) {
            vdbops::Vec3 p = corner;
            p[a] = m * half;
            marks.push_back({p, {i, j, k}, a});
          }
        }
      }
  std::vector<vdbops::Vec3> points(marks.size());
  for (size_t m = 0; m < marks.size(); ++m) points[m] = marks[m].p;
  const std::vector<double> phi = ctx.grid.sample(points);
  const float reach = float(kSurfaceReach * h);
  for (size_t m = 0; m < marks.size(); ++m) {
    if (phi[m] >= half) continue;
    const Mark& mk = marks[m];
    // The cells that share the edge (or the corner): one or zero steps below on each other axis.
    for (int dk = -1; dk <= 0; ++dk)
      for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di) {
          const std::array<int, 3> d{di, dj, dk};
          if (mk.axis >= 0 && d[mk.axis] != 0) continue;
          const int i = mk.vertex[0] + di, j = mk.vertex[1] + dj, k = mk.vertex[2] + dk;
          if (i < 0 || j < 0 || k < 0) continue;
          MaterialBox& b = L.cells[L.index(i, j, k)];
          for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], float(mk.p[a]) - reach);
            b.hi[a] = std::max(b.hi[a], float(mk.p[a]) + reach);
          }
        }
  }
}

Lattice lattice_of(const SearchContext& ctx, const Part& part) {
  const double h = ctx.grid.voxel_size();
  const auto& interior = ctx.samples.interior;
  const auto& surface = ctx.samples.surface.points;
  std::array<double, 3> lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  auto extend = [&](const vdbops::Vec3f& p, double reach) {
    const std::array<double, 3> q{p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], q[a] - reach);
      hi[a] = std::max(hi[a], q[a] + reach);
    }
  };
  for (uint32_t i : part.interior) extend(interior[i], 0);
  Lattice L;
  if (part.interior.empty()) return L;
  const std::array<double, 3> centre0 = lo;  // an interior voxel centre's coordinates
  for (uint32_t i : part.surface) extend(surface[i], 0);
  const double volume = (hi[0] - lo[0] + h) * (hi[1] - lo[1] + h) * (hi[2] - lo[2] + h);
  const vdbops::Vec3& P = ctx.params.printer.size;
  const double side = std::min({P.x, P.y, P.z});
  L.step = h * std::max({1.0, std::ceil(std::cbrt(volume / (h * h * h) / kMaxCells)),
                         std::floor(side / (kStepsPerSide * h))});
  // Faces between voxel centres: a cut there leaves every sample whole on one side.
  for (int a = 0; a < 3; ++a) {
    const double face0 = centre0[a] - 0.5 * h;
    L.origin[a] = face0 - L.step * std::ceil((face0 - lo[a]) / L.step + 1e-9);
    L.n[a] = std::max(1, int(std::ceil((hi[a] - L.origin[a]) / L.step + 1e-9)));
  }
  L.cells.assign(size_t(L.n[0]) * L.n[1] * L.n[2], MaterialBox{});
  auto add = [&](const vdbops::Vec3f& p, double reach, bool solid) {
    const std::array<float, 3> q{p.x, p.y, p.z};
    const std::array<int, 3> c = L.cell_of(p);
    MaterialBox& b = L.cells[L.index(c[0], c[1], c[2])];
    b.solid = b.solid || solid;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], float(q[a] - reach));
      b.hi[a] = std::max(b.hi[a], float(q[a] + reach));
    }
  };
  for (uint32_t i : part.interior) add(interior[i], kInteriorReach * h, true);
  for (uint32_t i : part.surface) add(surface[i], kSurfaceReach * h, false);
  add_cut_edge_reach(ctx, part, L);
  return L;
}

/// Does a box of these extents along axes (A, B, C) fit the printer, axis-aligned in some
/// order (or in the given one without rotation)? Turned fits are left to the part boxes.
struct FitTest {
  std::array<double, 3> sorted_printer{};
  std::array<double, 3> printer_along{};  ///< without rotation: the printer side along A, B, C
  bool rotate = true;
  bool operator()(double a, double b, double c) const {
    if (!rotate) return a <= printer_along[0] && b <= printer_along[1] && c <= printer_along[2];
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return a <= sorted_printer[0] && b <= sorted_printer[1] && c <= sorted_printer[2];
  }
};

/// Pieces along one axis: [begin, end) in lattice layers, ascending, gaps between them empty.
using Pieces = std::vector<std::array<int, 2>>;

/// One axis order's partition: slabs along A, per slab its rows along B, per row its cells
/// along C.
struct Guillotine {
  std::array<int, 3> axes{};
  int boxes = kUnreachable;
  Pieces slabs;
  std::vector<Pieces> rows;                ///< per slab
  std::vector<std::vector<Pieces>> cells;  ///< per slab, per row
};

/// The layers of a piece along one axis: which hold any samples, and the first and last that
/// hold interior samples (−1 when none).
struct Layers {
  std::vector<char> has;
  std::array<int, 2> solid{-1, -1};
  explicit Layers(int n) : has(n, 0) {}
  void add(int i, const MaterialBox& m) {
    if (m.empty()) return;
    has[i] = 1;
    if (!m.solid) return;
    if (solid[0] < 0 || i < solid[0]) solid[0] = i;
    solid[1] = std::max(solid[1], i);
  }
};

/// The pieces of fewest boxes along an axis of @p n layers (@p has: which hold material; a
/// piece begins at material, empty layers between pieces are passed), given each piece's boxes
/// @p cost[i0][k] for [i0, min(i0 + widths[k], n)); each piece ends in the middle of the ends
/// that still allow the fewest, so the slack is shared rather than left to the last piece.
/// Their boxes in @p boxes (kUnreachable, and no pieces, when none cover the axis).
Pieces balanced_pieces(int n, const std::vector<char>& has, const std::vector<int>& widths,
                       const std::vector<std::vector<int>>& cost, int& boxes) {
  std::vector<int> rest(n + 1, kUnreachable);  // fewest boxes for [i, n)
  rest[n] = 0;
  auto end_of = [&](int i, size_t k) { return std::min(i + widths[k], n); };
  for (int i = n - 1; i >= 0; --i) {
    if (!has[i]) {
      rest[i] = rest[i + 1];
      continue;
    }
    for (size_t k = 0; k < widths.size(); ++k)
      if (cost[i][k] < kUnreachable && rest[end_of(i, k)] < kUnreachable)
        rest[i] = std::min(rest[i], cost[i][k] + rest[end_of(i, k)]);
  }
  Pieces out;
  boxes = rest[0];
  if (boxes >= kUnreachable) return out;
  for (int p = 0; p < n;) {
    if (!has[p]) {
      ++p;
      continue;
    }
    std::vector<int> ends;
    for (size_t k = 0; k < widths.size(); ++k) {
      const int q = end_of(p, k);
      if (cost[p][k] < kUnreachable && rest[q] < kUnreachable && cost[p][k] + rest[q] == rest[p] &&
          (ends.empty() || ends.back() != q))
        ends.push_back(q);
    }
    const int q = ends[ends.size() / 2];
    out.push_back({p, q});
    p = q;
  }
  return out;
}

class Solver {
 public:
  Solver(const Lattice& L, std::array<int, 3> axes, const FitTest& fit,
         const std::vector<int>& widths, const std::function<void()>& tick)
      : L_(L), axes_(axes), fit_(fit), widths_(widths), tick_(tick) {}

  /// The fewest boxes over the slabs' choice, and the pieces.
  Guillotine solve() const {
    const int na = L_.n[axes_[0]];
    const Layers layers = layers_along_a();
    const std::vector<char>& has = layers.has;
    // Every slab start and width, in parallel: each slab's rows are their own problem.
    std::vector<std::vector<int>> slab_cost(na, std::vector<int>(widths_.size(), kUnreachable));
    tbb::parallel_for(0, na, [&](int i0) {
      if (!has[i0]) return;  // a slab begins at material (the skip passes empty layers)
      SlabWork w(*this);
      int at = i0;
      for (size_t k = 0; k < widths_.size(); ++k) {
        const int i1 = std::min(i0 + widths_[k], na);
        while (at < i1) w.add_layer(at++);
        slab_cost[i0][k] = w.rows(bounds(0, i0, i1, layers), nullptr, nullptr);
        if (i1 == na) break;
      }
      if (tick_) tick_();
    });
    Guillotine g;
    g.axes = axes_;
    g.slabs = balanced_pieces(na, has, widths_, slab_cost, g.boxes);
    for (const auto& slab : g.slabs) {
      SlabWork w(*this);
      for (int i = slab[0]; i < slab[1]; ++i) w.add_layer(i);
      g.rows.emplace_back();
      g.cells.emplace_back();
      w.rows(bounds(0, slab[0], slab[1], layers), &g.rows.back(), &g.cells.back());
    }
    return g;
  }

 private:
  struct Bounds {
    double lo, hi;
  };
  /// The limits of a piece [i0, i1) along the order's @p level-th axis: the cut faces at its
  /// ends where a cut is made (interior samples beyond), and none below a gap — the cut is at
  /// the end of the piece before it, a layer or more away, beyond this piece's samples' reach.
  Bounds bounds(int level, int i0, int i1, const Layers& l) const {
    const bool below = l.solid[0] >= 0 && l.solid[0] < i0 && l.has[i0 - 1];
    return {below ? L_.face(axes_[level], i0) : -HUGE_VAL,
            l.solid[1] >= i1 ? L_.face(axes_[level], i1) : HUGE_VAL};
  }

  /// The material of one slab per (B, C) column, and its rows' dynamic programme.
  struct SlabWork {
    const Solver& s;
    int nb, nc;
    std::vector<MaterialBox> column;  ///< nb × nc, C fastest
    explicit SlabWork(const Solver& solver)
        : s(solver),
          nb(solver.L_.n[solver.axes_[1]]),
          nc(solver.L_.n[solver.axes_[2]]),
          column(size_t(nb) * nc) {}
    void add_layer(int i) {
      std::array<int, 3> c{};
      c[s.axes_[0]] = i;
      for (int j = 0; j < nb; ++j) {
        c[s.axes_[1]] = j;
        for (int k = 0; k < nc; ++k) {
          c[s.axes_[2]] = k;
          column[size_t(j) * nc + k].unite(s.L_.at(c));
        }
      }
    }
    /// Boxes of the slab's best rows; with @p rows, the rows and their cells.
    int rows(const Bounds& slab, Pieces* rows, std::vector<Pieces>* cells_of) const {
      Layers layers(nb);
      for (int j = 0; j < nb; ++j)
        for (int k = 0; k < nc; ++k) layers.add(j, column[size_t(j) * nc + k]);
      const std::vector<char>& has = layers.has;
      if (layers.solid[0] < 0) return kUnreachable;  // nothing a cut could part from the rest
      std::vector<MaterialBox> layer(nc);
      // The boxes of every row from @p j0, one per width, passed to @p take(k, j1, boxes).
      auto rows_from = [&](int j0, const auto& take) {
        std::fill(layer.begin(), layer.end(), MaterialBox{});
        int at = j0;
        for (size_t k = 0; k < s.widths_.size(); ++k) {
          const int j1 = std::min(j0 + s.widths_[k], nb);
          for (; at < j1; ++at)
            for (int c = 0; c < nc; ++c) layer[c].unite(column[size_t(at) * nc + c]);
          take(k, j1, cells(layer, slab, s.bounds(1, j0, j1, layers), nullptr));
          if (j1 == nb) break;
        }
      };
      // The count alone from the low end, rows only from where some rows reach.
      std::vector<int> best(nb + 1, kUnreachable);  // fewest boxes for [0, j)
      best[0] = 0;
      for (int j0 = 0; j0 < nb; ++j0) {
        if (best[j0] >= kUnreachable) continue;
        if (!has[j0]) {
          best[j0 + 1] = std::min(best[j0 + 1], best[j0]);
          continue;
        }
        rows_from(j0, [&](size_t, int j1, int c) {
          if (c < kUnreachable) best[j1] = std::min(best[j1], best[j0] + c);
        });
      }
      if (best[nb] >= kUnreachable || !rows) return best[nb];
      // Every row's boxes, for the balanced choice among the rows of fewest boxes.
      std::vector<std::vector<int>> cost(nb, std::vector<int>(s.widths_.size(), kUnreachable));
      for (int j0 = 0; j0 < nb; ++j0)
        if (has[j0]) rows_from(j0, [&](size_t k, int, int c) { cost[j0][k] = c; });
      int boxes = 0;
      *rows = balanced_pieces(nb, has, s.widths_, cost, boxes);
      for (const auto& row : *rows) {
        std::fill(layer.begin(), layer.end(), MaterialBox{});
        for (int j = row[0]; j < row[1]; ++j)
          for (int k = 0; k < nc; ++k) layer[k].unite(column[size_t(j) * nc + k]);
        cells_of->emplace_back();
        cells(layer, slab, s.bounds(1, row[0], row[1], layers), &cells_of->back());
      }
      return best[nb];
    }
    /// The fewest cells of a row, greedily: each as long as it fits (optimal along one axis:
    /// a shorter cell never holds more); with @p out, the cells, each cut moved to the middle
    /// of its slack (between the greedy from the row's low end and that from its high end):
    /// the greedy alone leaves a thin last cell, a cap a connector cannot hold.
    int cells(const std::vector<MaterialBox>& layer, const Bounds& slab, const Bounds& row,
              Pieces* out) const {
      Layers layers(nc);
      for (int k = 0; k < nc; ++k) layers.add(k, layer[k]);
      if (layers.solid[0] < 0) return kUnreachable;
      const int a = s.axes_[0], b = s.axes_[1], c = s.axes_[2];
      auto extent = [](const MaterialBox& m, int axis, const Bounds& lim) {
        return std::min<double>(m.hi[axis], lim.hi) - std::max<double>(m.lo[axis], lim.lo);
      };
      // Does the cell [k0, k1) fit (and hold interior samples)? The union of its layers in @p box.
      auto fits = [&](int k0, int k1, const MaterialBox& box) {
        const Bounds along = s.bounds(2, k0, k1, layers);
        return s.fit_(extent(box, a, slab), extent(box, b, row), extent(box, c, along));
      };
      // The furthest end, up to @p limit, of a cell from @p k0 that fits; its material in @p box.
      auto reach = [&](int k0, int limit, MaterialBox& box) {
        int k1 = k0;
        for (; k1 < limit; ++k1) {
          MaterialBox grown = box;
          grown.unite(layer[k1]);
          if (!fits(k0, k1 + 1, grown)) break;
          box = grown;
        }
        return k1;
      };
      Pieces forward;
      for (int k = 0; k < nc;) {
        if (layer[k].empty()) {
          ++k;
          continue;
        }
        const int k0 = k;
        MaterialBox box;
        const int k1 = reach(k0, nc, box);
        // One layer's material does not fit at all, or a cell holds no interior sample (no
        // cut parts it from the next).
        if (k1 == k0 || !box.solid) return kUnreachable;
        forward.push_back({k0, k1});
        k = k1;
      }
      const int count = int(forward.size());
      if (!out) return count;
      *out = forward;
      if (count < 2) return count;
      // The same from the high end: each cut's earliest place.
      Pieces backward;
      int end = nc;
      while (layer[end - 1].empty()) --end;
      for (int k = end; k > 0 && int(backward.size()) <= count;) {
        if (layer[k - 1].empty()) {
          --k;
          continue;
        }
        const int k1 = k;
        MaterialBox box;
        int k0 = k1;
        for (; k0 > 0; --k0) {
          MaterialBox grown = box;
          grown.unite(layer[k0 - 1]);
          if (!fits(k0 - 1, k1, grown)) break;
          box = grown;
        }
        if (k0 == k1) return count;
        backward.push_back({k0, k1});
        k = k0;
      }
      if (int(backward.size()) != count) return count;
      std::reverse(backward.begin(), backward.end());
      // Cut i lies in [backward[i + 1] start, forward[i] end], no further than the cell from
      // the previous cut reaches.
      Pieces balanced;
      int from = forward[0][0];
      for (int i = 0; i + 1 < count; ++i) {
        const int lo = backward[i + 1][0];
        MaterialBox box;
        const int hi = reach(from, forward[i][1], box);
        if (hi < lo || hi <= from) return count;  // not as the argument says: keep greedy
        const int cut = std::max(lo, (lo + hi + 1) / 2);
        balanced.push_back({from, cut});
        from = cut;
      }
      balanced.push_back({from, forward.back()[1]});
      MaterialBox last;
      for (int k = from; k < forward.back()[1]; ++k) last.unite(layer[k]);
      if (!fits(from, forward.back()[1], last)) return count;
      *out = std::move(balanced);
      return count;
    }
  };

  Layers layers_along_a() const {
    Layers l(L_.n[axes_[0]]);
    std::array<int, 3> c{};
    for (c[2] = 0; c[2] < L_.n[2]; ++c[2])
      for (c[1] = 0; c[1] < L_.n[1]; ++c[1])
        for (c[0] = 0; c[0] < L_.n[0]; ++c[0]) l.add(c[axes_[0]], L_.at(c));
    return l;
  }

  const Lattice& L_;
  std::array<int, 3> axes_;
  const FitTest& fit_;
  const std::vector<int>& widths_;
  const std::function<void()>& tick_;
};

/// @p tree's leaf @p node cut into @p pieces across @p axis, at both faces of every piece (a
/// face before a gap splits nothing off); the pieces' ids.
std::vector<int> cut_into(const SearchContext& ctx, const Lattice& L, BspTree& tree, int node,
                          int axis, const Pieces& pieces) {
  auto cut = [&](int rest, int face) -> std::array<int, 2> {
    vdbops::Plane plane;
    plane.normal = vdbops::Vec3(axis == 0, axis == 1, axis == 2);
    plane.offset = L.face(axis, face);
    const size_t before = tree.cuts.size();
    tree = with_cut_of_node(ctx, std::move(tree), plane, rest);
    if (tree.cuts.size() == before) return {rest, rest};
    return {tree.cuts.back().negative_child, tree.cuts.back().positive_child};
  };
  std::vector<int> ids;
  int rest = node;
  for (size_t p = 0; p < pieces.size(); ++p) {
    if (p > 0) rest = cut(rest, pieces[p][0])[1];
    if (p + 1 == pieces.size()) {
      ids.push_back(rest);
    } else {
      const std::array<int, 2> sides = cut(rest, pieces[p][1]);
      ids.push_back(sides[0]);
      rest = sides[1];
    }
  }
  return ids;
}

BspTree tree_of(const SearchContext& ctx, const Lattice& L, const BspTree& start,
                const Guillotine& g) {
  BspTree tree = start;
  const std::vector<int> slabs = cut_into(ctx, L, tree, start.leaves[0]->id, g.axes[0], g.slabs);
  for (size_t s = 0; s < slabs.size(); ++s) {
    const std::vector<int> rows = cut_into(ctx, L, tree, slabs[s], g.axes[1], g.rows[s]);
    for (size_t r = 0; r < rows.size(); ++r)
      cut_into(ctx, L, tree, rows[r], g.axes[2], g.cells[s][r]);
  }
  return tree;
}

}  // namespace

std::vector<BspTree> guillotine_partitions(const SearchContext& ctx, const BspTree& start,
                                           const std::function<void()>& tick) {
  // One printer box or two need no dynamic programme: the beam's one cut is as good.
  if (start.leaves.size() != 1 || start.leaves[0]->fits || start.leaves[0]->theta <= 2) return {};
  const Lattice L = lattice_of(ctx, *start.leaves[0]);
  if (L.cells.empty()) return {};
  const vdbops::Vec3& P = ctx.params.printer.size;
  std::array<double, 3> sorted_printer{P.x - kPrinterShort, P.y - kPrinterShort,
                                       P.z - kPrinterShort};
  std::sort(sorted_printer.begin(), sorted_printer.end());
  std::vector<int> widths;
  for (double side : sorted_printer) {
    const int w = int(std::floor(side / L.step));
    for (int m = 0; m <= kWidthSteps; ++m)
      if (w - m >= 1) widths.push_back(w - m);
  }
  std::sort(widths.begin(), widths.end());
  widths.erase(std::unique(widths.begin(), widths.end()), widths.end());
  // Every order of the axes (slabs across the first, cells along the last), in parallel.
  std::vector<FitTest> fits(kPermutations.size());
  std::vector<Guillotine> found(kPermutations.size());
  tbb::parallel_for(size_t(0), kPermutations.size(), [&](size_t k) {
    const std::array<int, 3> axes{kPermutations[k][0], kPermutations[k][1], kPermutations[k][2]};
    fits[k].rotate = ctx.params.rotate;
    fits[k].sorted_printer = sorted_printer;
    for (int a = 0; a < 3; ++a) fits[k].printer_along[a] = P[axes[a]] - kPrinterShort;
    found[k] = Solver(L, axes, fits[k], widths, tick).solve();
  });
  std::stable_sort(found.begin(), found.end(),
                   [](const Guillotine& a, const Guillotine& b) { return a.boxes < b.boxes; });
  std::vector<BspTree> out;
  for (const Guillotine& g : found) {
    if (g.boxes >= kUnreachable || g.boxes > found.front().boxes) break;
    out.push_back(tree_of(ctx, L, start, g));
    out.back().guillotine = true;
  }
  return out;
}

}  // namespace chopper
