#include "polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace vdbops {
namespace {

/// Twice the signed area of abc: > 0 counter-clockwise.
double turn(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double signed_area(const std::vector<Point2>& p, const std::vector<uint32_t>& loop) {
  double s = 0;
  for (size_t i = 0, n = loop.size(); i < n; ++i) {
    const Point2& a = p[loop[i]];
    const Point2& b = p[loop[(i + 1) % n]];
    s += a.x * b.y - a.y * b.x;
  }
  return 0.5 * s;
}

bool inside(const Point2& q, const std::vector<Point2>& p, const std::vector<uint32_t>& loop) {
  bool in = false;
  for (size_t i = 0, n = loop.size(); i < n; ++i) {
    const Point2& a = p[loop[i]];
    const Point2& b = p[loop[(i + 1) % n]];
    if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

bool same(const Point2& a, const Point2& b) {
  return a.x == b.x && a.y == b.y;
}

/// Is @p m inside the corner at @p p of a counter-clockwise ring (from @p a, on to @p b)?
bool in_corner(const Point2& a, const Point2& p, const Point2& b, const Point2& m) {
  if (turn(a, p, b) >= 0) return turn(a, p, m) > 0 && turn(p, b, m) > 0;
  return turn(a, p, m) > 0 || turn(p, b, m) > 0;
}

/// @p hole (clockwise) joined into @p ring (counter-clockwise) by a two-way bridge from the
/// hole's rightmost point to a ring point it sees (Eberly, "Triangulation by ear clipping").
bool bridge(const std::vector<Point2>& p, std::vector<uint32_t>& ring,
            const std::vector<uint32_t>& hole) {
  size_t mi = 0;
  for (size_t i = 1; i < hole.size(); ++i)
    if (p[hole[i]].x > p[hole[mi]].x) mi = i;
  const Point2 m = p[hole[mi]];
  // The nearest ring edge the ray from m along +x meets, and the point of it to aim at.
  double best_x = std::numeric_limits<double>::infinity();
  size_t aim = ring.size();
  for (size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point2& a = p[ring[i]];
    const Point2& b = p[ring[(i + 1) % n]];
    if ((a.y > m.y) == (b.y > m.y)) continue;
    const double x = a.x + (m.y - a.y) * (b.x - a.x) / (b.y - a.y);
    if (x < m.x || x >= best_x) continue;
    best_x = x;
    aim = a.x > b.x ? i : (i + 1) % n;
  }
  if (aim == ring.size()) return false;
  // A ring point inside the triangle (m, hit, aim) would block the view: take the one at the
  // smallest angle from the ray instead.
  const Point2 hit{best_x, m.y};
  Point2 target = p[ring[aim]];
  const double o = turn(m, hit, target);
  double best_cos = -2, best_d = std::numeric_limits<double>::infinity();
  bool blocked = false;
  for (size_t i = 0, n = ring.size(); i < n && o != 0; ++i) {
    const Point2& q = p[ring[i]];
    if (same(q, target) || q.x < m.x) continue;
    if (turn(p[ring[(i + n - 1) % n]], q, p[ring[(i + 1) % n]]) > 0) continue;  // convex
    const double s1 = turn(m, hit, q), s2 = turn(hit, target, q), s3 = turn(target, m, q);
    if (o > 0 ? (s1 < 0 || s2 < 0 || s3 < 0) : (s1 > 0 || s2 > 0 || s3 > 0)) continue;
    const double dx = q.x - m.x, dy = q.y - m.y, d = std::hypot(dx, dy);
    if (d == 0) continue;
    const double c = dx / d;
    if (c > best_cos || (c == best_cos && d < best_d)) {
      best_cos = c;
      best_d = d;
      aim = i;
      blocked = true;
    }
  }
  if (blocked) target = p[ring[aim]];
  // Of several ring points on that spot (earlier bridges), the one whose corner m lies in.
  size_t pick = ring.size();
  for (size_t i = 0, n = ring.size(); i < n && pick == n; ++i)
    if (same(p[ring[i]], target) &&
        in_corner(p[ring[(i + n - 1) % n]], p[ring[i]], p[ring[(i + 1) % n]], m))
      pick = i;
  if (pick == ring.size()) pick = aim;
  std::vector<uint32_t> joined(ring.begin(), ring.begin() + long(pick) + 1);
  for (size_t k = 0; k <= hole.size(); ++k) joined.push_back(hole[(mi + k) % hole.size()]);
  joined.insert(joined.end(), ring.begin() + long(pick), ring.end());
  ring = std::move(joined);
  return true;
}

/// Ear clipping of one ring: a doubly linked list, the corners that are not strictly convex
/// kept in a grid so that an ear's emptiness test reads only those near it.
class EarClipper {
 public:
  EarClipper(const std::vector<Point2>& p, const std::vector<uint32_t>& ring) : p_(p) {
    const size_t n = ring.size();
    id_ = ring;
    prev_.resize(n);
    next_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      prev_[i] = int((i + n - 1) % n);
      next_[i] = int((i + 1) % n);
    }
    lo_ = hi_ = at(0);
    for (size_t i = 0; i < n; ++i) {
      lo_ = {std::min(lo_.x, at(int(i)).x), std::min(lo_.y, at(int(i)).y)};
      hi_ = {std::max(hi_.x, at(int(i)).x), std::max(hi_.y, at(int(i)).y)};
    }
    const double area = std::max((hi_.x - lo_.x) * (hi_.y - lo_.y), 1e-300);
    cell_ = std::max(std::sqrt(area / double(n)) * 2, 1e-12);
    for (size_t i = 0; i < n; ++i)
      if (corner_turn(int(i)) <= 0) cells_[key(at(int(i)))].push_back(int(i));
    removed_.assign(n, 0);
  }

  bool run(std::vector<std::array<uint32_t, 3>>& out) {
    size_t left = id_.size();
    int cur = 0;
    size_t idle = 0;
    while (left > 3) {
      const bool flat_ok = idle > left;  // a full round without an ear: flat ones may go
      if (ear(cur, flat_ok)) {
        out.push_back({id_[prev_[cur]], id_[cur], id_[next_[cur]]});
        const int nx = next_[cur];
        next_[prev_[cur]] = nx;
        prev_[nx] = prev_[cur];
        removed_[cur] = 1;
        --left;
        cur = nx;
        idle = 0;
        continue;
      }
      cur = next_[cur];
      if (++idle > 2 * left + 2) return false;
    }
    if (corner_turn(cur) < 0) return false;
    out.push_back({id_[prev_[cur]], id_[cur], id_[next_[cur]]});
    return true;
  }

 private:
  const Point2& at(int i) const { return p_[id_[i]]; }
  double corner_turn(int i) const { return turn(at(prev_[i]), at(i), at(next_[i])); }
  uint64_t key(const Point2& q) const {
    const auto i = uint64_t(int64_t(std::floor((q.x - lo_.x) / cell_)) & 0xffffffff);
    const auto j = uint64_t(int64_t(std::floor((q.y - lo_.y) / cell_)) & 0xffffffff);
    return (i << 32) | j;
  }

  /// Is the corner at @p i an ear: convex (or, with @p flat_ok, flat between its neighbours)
  /// with no corner that is not convex inside it or on its edges?
  bool ear(int i, bool flat_ok) const {
    const int ia = prev_[i], ic = next_[i];
    const Point2 &a = at(ia), &b = at(i), &c = at(ic);
    const double t = turn(a, b, c);
    if (t < 0 || (t == 0 && !flat_ok)) return false;
    if (t == 0) return (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) >= 0;
    const double x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
    const double y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
    const int64_t i0 = int64_t(std::floor((x0 - lo_.x) / cell_));
    const int64_t i1 = int64_t(std::floor((x1 - lo_.x) / cell_));
    const int64_t j0 = int64_t(std::floor((y0 - lo_.y) / cell_));
    const int64_t j1 = int64_t(std::floor((y1 - lo_.y) / cell_));
    for (int64_t gi = i0; gi <= i1; ++gi)
      for (int64_t gj = j0; gj <= j1; ++gj) {
        auto found = cells_.find((uint64_t(gi & 0xffffffff) << 32) | uint64_t(gj & 0xffffffff));
        if (found == cells_.end()) continue;
        for (int r : found->second) {
          if (removed_[r] || r == ia || r == i || r == ic) continue;
          const Point2& q = at(r);
          if (same(q, a) || same(q, b) || same(q, c)) continue;
          if (turn(a, b, q) >= 0 && turn(b, c, q) >= 0 && turn(c, a, q) >= 0) return false;
        }
      }
    return true;
  }

  const std::vector<Point2>& p_;
  std::vector<uint32_t> id_;
  std::vector<int> prev_, next_;
  std::vector<char> removed_;
  Point2 lo_, hi_;
  double cell_ = 1;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

}  // namespace

bool triangulate_loops(const std::vector<Point2>& points,
                       const std::vector<std::vector<uint32_t>>& loops,
                       std::vector<std::array<uint32_t, 3>>& out) {
  const size_t before = out.size();
  std::vector<double> area(loops.size());
  std::vector<size_t> outers;
  for (size_t l = 0; l < loops.size(); ++l) {
    if (loops[l].size() < 3) return false;
    area[l] = signed_area(points, loops[l]);
    if (area[l] > 0) outers.push_back(l);
  }
  // Each hole into the smallest outer boundary around its rightmost point.
  std::vector<std::vector<size_t>> holes(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    if (area[l] > 0) continue;
    const auto& h = loops[l];
    const uint32_t m = *std::max_element(
        h.begin(), h.end(), [&](uint32_t a, uint32_t b) { return points[a].x < points[b].x; });
    size_t around = loops.size();
    for (size_t o : outers)
      if (inside(points[m], points, loops[o]) && (around == loops.size() || area[o] < area[around]))
        around = o;
    if (around == loops.size()) {
      out.resize(before);
      return false;
    }
    holes[around].push_back(l);
  }
  for (size_t o : outers) {
    std::vector<uint32_t> ring = loops[o];
    auto& hs = holes[o];
    auto right = [&](size_t l) {
      double x = -std::numeric_limits<double>::infinity();
      for (uint32_t q : loops[l]) x = std::max(x, points[q].x);
      return x;
    };
    std::sort(hs.begin(), hs.end(), [&](size_t a, size_t b) { return right(a) > right(b); });
    for (size_t h : hs)
      if (!bridge(points, ring, loops[h])) {
        out.resize(before);
        return false;
      }
    if (!EarClipper(points, ring).run(out)) {
      out.resize(before);
      return false;
    }
  }
  return true;
}

}  // namespace vdbops
