#include "snap_to_surface.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include <tbb/parallel_for.h>

#include "mesh_topology.h"
#include "sort_by_vertex.h"

namespace vdbops {
namespace {

using Mask = uint64_t;  ///< bit k: on the plane of cell[k]

struct Edges {
  std::vector<std::array<uint32_t, 2>> ends;
  std::vector<std::array<uint32_t, 2>> faces;    ///< the two faces (closed, manifold mesh)
  std::vector<std::array<uint32_t, 3>> of_face;  ///< edge k of a face runs from corner k to k + 1
};

Edges edges_of(const TriangleMesh& m) {
  struct Half {
    uint64_t key;
    uint32_t slot;  // 3 face + corner
  };
  std::vector<Half> half(3 * m.triangles.size());
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint64_t u = m.triangles[t][k], v = m.triangles[t][(k + 1) % 3];
      half[3 * t + k] = {std::min(u, v) << 32 | std::max(u, v), uint32_t(3 * t + k)};
    }
  sort_by_vertex(
      half, m.vertices.size(), [](const Half& h) { return uint32_t(h.key >> 32); },
      [](const Half& a, const Half& b) {
        return a.key != b.key ? a.key < b.key : a.slot < b.slot;
      });
  Edges e;
  e.of_face.resize(m.triangles.size());
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const uint32_t id = uint32_t(e.ends.size());
    e.ends.push_back({uint32_t(half[i].key >> 32), uint32_t(half[i].key & 0xffffffffu)});
    e.faces.push_back({half[i].slot / 3, half[j - 1].slot / 3});
    for (size_t k = i; k < j; ++k) e.of_face[half[k].slot / 3][half[k].slot % 3] = id;
    i = j;
  }
  return e;
}

/// A position as written (single precision; −0 as 0, as float comparison has it).
using FloatKey = std::array<float, 3>;
FloatKey float_key(const Vec3& p) {
  return {float(p.x) + 0.0f, float(p.y) + 0.0f, float(p.z) + 0.0f};
}
struct FloatKeyHash {
  size_t operator()(const FloatKey& k) const {
    uint32_t b[3];
    std::memcpy(b, k.data(), sizeof b);
    return size_t(b[0]) * 73856093u ^ size_t(b[1]) * 19349663u ^ size_t(b[2]) * 83492791u;
  }
};

Vec3 face_cross(const TriangleMesh& m, const std::array<uint32_t, 3>& t) {
  const Vec3& a = m.vertices[t[0]];
  return cross(m.vertices[t[1]] - a, m.vertices[t[2]] - a);
}

/// Did face @p t of @p m turn over against its normal @p before (its cross product), or
/// collapse to a sliver (height under a thousandth of its longest edge: single precision and
/// the rotation onto the bed could round it flat)?
bool spoiled(const TriangleMesh& m, const std::array<uint32_t, 3>& t, const Vec3& before) {
  const Vec3 after = face_cross(m, t);
  if (dot(after, before) <= 0) return true;
  double longest = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = m.vertices[t[(k + 1) % 3]] - m.vertices[t[k]];
    longest = std::max(longest, dot(e, e));
  }
  return norm(after) <= 1e-3 * longest;
}

/// The planes n_a·x = n_a·a and n_b·x = n_b·b (unit normals), if more than 20° apart: the point
/// of their line nearest @p p (the line's point nearest the origin, then @p p's projection).
bool nearest_on_planes_line(const Vec3& na, const Vec3& a, const Vec3& nb, const Vec3& b,
                            const Vec3& p, Vec3& out) {
  const Vec3 dir = cross(na, nb);
  const double s2 = dot(dir, dir);
  if (s2 < 0.117) return false;  // sin² 20° (and a zero normal)
  const Vec3 base = (cross(nb, dir) * dot(na, a) + cross(dir, na) * dot(nb, b)) * (1.0 / s2);
  out = base + dir * (dot(p - base, dir) / s2);
  return true;
}

class Snapper {
 public:
  Snapper(const TriangleMesh& mesh, const std::vector<HalfSpace>& cell, const TriangleIndex& input,
          const SnapParams& p)
      : m_(mesh), cell_(cell), input_(input), p_(p) {}

  TriangleMesh run(SnapStats& stats) {
    const size_t nv = m_.vertices.size();
    mask_.resize(nv);
    frozen_.resize(nv);
    tbb::parallel_for(size_t(0), nv, [&](size_t v) {
      mask_[v] = mask_of(m_.vertices[v]);
      frozen_[v] = p_.frozen && p_.frozen(m_.vertices[v]);
    });
    snap_vertices(stats);
    onto_creases(stats);
    if (p_.cover_tolerance > 0) gather_coverage();
    dirty_.assign(nv, 1);
    for (int round = 0; round < p_.refine_rounds; ++round)
      if (refine(stats) == 0) break;
    std::vector<char> weigh(m_.vertices.size(), 1);
    for (int round = 0; round < 4; ++round)
      if (flip_onto_input(weigh, stats) == 0) break;
    return m_;
  }

 private:
  Mask mask_of(const Vec3& v) const { return plane_mask(v, cell_, p_.plane_tolerance); }

  bool in_cell(const Vec3& p) const {
    return std::all_of(cell_.begin(), cell_.end(),
                       [&](const HalfSpace& h) { return h.distance(p) <= p_.plane_tolerance; });
  }

  double side(uint32_t t) const { return p_.trust ? p_.trust->side[t] : p_.input_orientation; }
  /// May the snap use the closest point @p h: always on a closed input; on an open one when
  /// its triangle is trusted and the point is not beyond a rim?
  bool usable(const TriangleIndex::Hit& h) const {
    return !p_.trust || (side(h.triangle) != 0 && p_.trust->on_sheet(h.triangle, h.feature));
  }
  /// ... by a vertex facing @p normal: usable, and the input faces that way too (not the far
  /// side of a thin wall)?
  bool agrees(const TriangleIndex::Hit& h, const Vec3& normal) const {
    return usable(h) && dot(input_.face_normal(h.triangle), normal) * side(h.triangle) > 0;
  }

  /// The input's closest point to @p p whose face agrees with @p normal (not the far side of a
  /// thin wall), in the cell; false when none is within reach.
  bool on_surface(const Vec3& p, const Vec3& normal, Vec3& out,
                  uint32_t* triangle = nullptr) const {
    return on_surface(input_.closest(p, p_.reach), normal, out, triangle);
  }
  /// ... given the closest point within reach, @p h.
  bool on_surface(const TriangleIndex::Hit& h, const Vec3& normal, Vec3& out,
                  uint32_t* triangle = nullptr) const {
    if (!std::isfinite(h.distance)) return false;
    if (!agrees(h, normal)) return false;
    if (!in_cell(h.point)) return false;
    out = h.point;
    if (triangle) *triangle = h.triangle;
    return true;
  }

  /// The point of the input's line across plane @p k nearest @p p (alternating projections).
  bool on_rim(const Vec3& p, size_t k, const Vec3& normal, Vec3& out) const {
    const Plane& plane = cell_[k].plane;
    Vec3 q = p;
    for (int it = 0; it < 8; ++it) {
      const TriangleIndex::Hit h = input_.closest(q, p_.reach);
      if (!std::isfinite(h.distance)) return false;
      if (!agrees(h, normal)) return false;
      const Vec3 next = h.point - plane.normal * plane.signed_distance(h.point);
      const bool still = norm(next - q) < 1e-3 * p_.tolerance;
      q = next;
      if (still) break;
    }
    if (norm(q - p) > p_.reach || input_.closest(q, p_.reach).distance > p_.tolerance) return false;
    if (!in_cell(q)) return false;
    out = q;
    return true;
  }

  /// An edge whose ends lie on two faces of the input meeting at a crease (more than 20°
  /// apart) crosses that crease: @p out is the point of the two planes' line nearest its
  /// midpoint, when that point is on the input. One split then puts the chord on the crease,
  /// where midpoints would only halve its sag.
  bool on_crease(const Vec3& pa, const Vec3& pb, Vec3& out) const {
    // The faces under the chord just inside its ends: an end on a corner or a crease is on
    // several faces, and its own closest one may be any of them.
    const TriangleIndex::Hit ha = input_.closest(pa + (pb - pa) * 0.05, p_.reach);
    const TriangleIndex::Hit hb = input_.closest(pb + (pa - pb) * 0.05, p_.reach);
    if (!std::isfinite(ha.distance) || !std::isfinite(hb.distance)) return false;
    if (!usable(ha) || !usable(hb)) return false;
    const Vec3 mid = (pa + pb) * 0.5;
    Vec3 q;
    if (!nearest_on_planes_line(input_.face_normal(ha.triangle), ha.point,
                                input_.face_normal(hb.triangle), hb.point, mid, q))
      return false;
    // The crease sees the chord at its own angle: at 90° it lies on the circle over the chord,
    // half a chord from the midpoint; sharper creases farther.
    if (norm(q - mid) > norm(pb - pa)) return false;
    if (input_.closest(q, p_.reach).distance > 0.1 * p_.tolerance) return false;
    if (!in_cell(q)) return false;
    out = q;
    return true;
  }

  /// Where vertex @p v (or an edge's midpoint with its ends' masks) goes: false to stay.
  /// (On the surface, @p triangle, when given, gets the input triangle it went to.)
  bool target(const Vec3& p, Mask mask, const Vec3& normal, Vec3& out,
              uint32_t* triangle = nullptr) const {
    if (mask == 0) return on_surface(p, normal, out, triangle);
    if ((mask & (mask - 1)) != 0) return false;  // on two planes: a corner of the cut faces
    size_t k = 0;
    while (!(mask >> k & 1)) ++k;
    return on_rim(p, k, normal, out);
  }

  std::vector<Vec3> vertex_normals() const {
    std::vector<Vec3> n(m_.vertices.size());
    for (const auto& t : m_.triangles) {
      const Vec3 c = face_cross(m_, t);
      for (uint32_t v : t) n[v] += c;
    }
    return n;
  }

  /// A vertex on a cut face only (every face around it on one plane) belongs to the face.
  std::vector<bool> outer_vertices() const {
    std::vector<bool> outer(m_.vertices.size(), false);
    const std::vector<Mask> face_mask = face_plane_masks(m_, mask_);
    for (size_t t = 0; t < m_.triangles.size(); ++t)
      if (face_mask[t] == 0)
        for (uint32_t v : m_.triangles[t]) outer[v] = true;
    return outer;
  }

  void snap_vertices(SnapStats& stats) {
    const std::vector<Vec3> normal = vertex_normals();
    const std::vector<bool> outer = outer_vertices();
    const std::vector<Vec3> before = m_.vertices;
    std::atomic<size_t> moved{0}, rim{0};
    on_triangle_.assign(before.size(), kNoTriangle);
    tbb::parallel_for(size_t(0), before.size(), [&](size_t v) {
      if (frozen_[v] || !outer[v]) return;
      Vec3 q;
      if (!target(before[v], mask_[v], normal[v], q, &on_triangle_[v])) return;
      m_.vertices[v] = q;
      ++moved;
      if (mask_[v] != 0) ++rim;
    });
    const std::vector<Vec3> snapped = m_.vertices;
    if (p_.corners) snap_corners(normal, outer, stats);
    const size_t reverted = settle(before);
    // (A vertex sent back, or moved onto a corner, is off its triangle.)
    for (size_t v = 0; v < before.size(); ++v)
      if (!(m_.vertices[v] == snapped[v])) on_triangle_[v] = kNoTriangle;
    stats.moved += moved - std::min<size_t>(moved, reverted);
    stats.rim_moved += rim;
    stats.reverted += reverted;
  }

  /// After moves from @p before: vertices that landed on one point (a corner, a crease: the
  /// closest point of a whole neighbourhood) keep one, and faces that turned over get their
  /// farthest-moved vertex back. @return vertices sent back for a face
  size_t settle(const std::vector<Vec3>& before) {
    // (In single precision, as written, two on one point would be one vertex with too many
    // faces. One that did not move keeps it, else the one that moved least, the lower index
    // on a tie: the same with any thread count.)
    {
      struct Keeper {
        double moved;
        uint32_t vertex;
      };
      std::vector<std::pair<uint32_t, FloatKey>> moved;  // (keys taken before any goes back)
      for (uint32_t v = 0; v < before.size(); ++v)
        if (!(before[v] == m_.vertices[v])) moved.push_back({v, float_key(m_.vertices[v])});
      std::unordered_map<FloatKey, Keeper, FloatKeyHash> spot;
      spot.reserve(2 * moved.size());
      for (const auto& [v, k] : moved) {
        const Keeper mine{norm(m_.vertices[v] - before[v]), v};
        const auto [it, fresh] = spot.try_emplace(k, mine);
        Keeper& best = it->second;
        if (!fresh && (mine.moved < best.moved || (mine.moved == best.moved && v < best.vertex)))
          best = mine;
      }
      for (uint32_t v = 0; v < before.size(); ++v)
        if (before[v] == m_.vertices[v]) {
          const auto it = spot.find(float_key(m_.vertices[v]));
          if (it != spot.end()) it->second = {0, v};
        }
      for (const auto& [v, k] : moved)
        if (spot.at(k).vertex != v) m_.vertices[v] = before[v];
    }
    // A face that would turn over or vanish (a thin fold, three vertices landing on one edge
    // of the input) gets back the original position of its vertex that moved farthest.
    std::vector<Vec3> cross_before(m_.triangles.size());
    for (size_t t = 0; t < m_.triangles.size(); ++t) {
      const auto& tri = m_.triangles[t];
      cross_before[t] = cross(before[tri[1]] - before[tri[0]], before[tri[2]] - before[tri[0]]);
    }
    size_t reverted = 0;
    for (int pass = 0; pass < 20; ++pass) {
      size_t undone = 0;
      for (size_t t = 0; t < m_.triangles.size(); ++t) {
        const auto& tri = m_.triangles[t];
        if (!spoiled(m_, tri, cross_before[t])) continue;
        uint32_t far = tri[0];
        double dmax = -1;
        for (uint32_t v : tri) {
          const double d = norm(m_.vertices[v] - before[v]);
          if (d > dmax) dmax = d, far = v;
        }
        if (dmax <= 0) continue;  // spoiled as meshed: not this step's doing
        m_.vertices[far] = before[far];
        ++undone;
      }
      reverted += undone;
      if (undone == 0) break;
    }
    return reverted;
  }

  /// A vertex beside a crease of the input goes onto it: within half a voxel of the line where
  /// the plane of its own input face meets a neighbour's across more than 20°, where that point
  /// is on an input edge between triangles of both planes, it moves there — in its own face's
  /// plane, so its faces there stay on the input, and the faces to the neighbour stop cutting the
  /// crease off. Marching cubes leaves vertices on the side of a convex edge, and a face from one
  /// of them to the other side chamfers the edge (a board of the pychop3d shoe rack came out 0.15
  /// mm inside along its edge); the split on the crease that refine would make there turns a face
  /// over and is cancelled.
  void onto_creases(SnapStats& stats) {
    const size_t nv = m_.vertices.size();
    // Each outer vertex's input face normal, from the snap (zero: none).
    std::vector<Vec3> face_normal(nv);
    for (size_t v = 0; v < nv; ++v)
      if (on_triangle_[v] != kNoTriangle) face_normal[v] = input_.face_normal(on_triangle_[v]);
    const Edges e = edges_of(m_);
    std::vector<Vec3> to(nv), across(nv);  // the point on the crease, the other face's normal
    std::vector<double> how_far(nv, std::numeric_limits<double>::infinity());
    const double limit = 0.5 * p_.reach;
    for (size_t k = 0; k < e.ends.size(); ++k) {
      const uint32_t a = e.ends[k][0], b = e.ends[k][1];
      const Vec3 &na = face_normal[a], &nb = face_normal[b];
      const Vec3 &pa = m_.vertices[a], &pb = m_.vertices[b];
      for (const uint32_t v : {a, b}) {
        const Vec3& p = m_.vertices[v];
        Vec3 q;
        if (!nearest_on_planes_line(na, pa, nb, pb, p, q)) break;  // (a vertex without a face)
        const double d = norm(q - p);
        if (d < 1e-6 || d > limit || d >= how_far[v]) continue;
        // Toward the neighbour: the crease lies between them.
        const Vec3& other = v == a ? pb : pa;
        if (dot(q - p, other - p) <= 0) continue;
        how_far[v] = d;
        to[v] = q;
        across[v] = v == a ? nb : na;
      }
    }
    // The point is on an edge of the input between a triangle of each plane: a real crease
    // (near a vertex where several faces meet, two of them that do not share an edge have a
    // line that runs off the input, or onto a third face).
    std::vector<char> move(nv, 0);
    tbb::parallel_for(size_t(0), nv, [&](size_t v) {
      if (!std::isfinite(how_far[v]) || !in_cell(to[v])) return;
      if (!usable(input_.closest(to[v], p_.reach))) return;
      std::vector<uint32_t> near;
      input_.touching(to[v], 1e-4, near);
      bool own = false, other = false;
      for (uint32_t t : near) {
        const Vec3& n = input_.face_normal(t);
        own |= dot(n, face_normal[v]) > 1 - 1e-6;
        other |= dot(n, across[v]) > 1 - 1e-6;
      }
      move[v] = own && other;
    });
    const std::vector<Vec3> before = m_.vertices;
    size_t moved = 0;
    for (size_t v = 0; v < nv; ++v)
      if (move[v]) m_.vertices[v] = to[v], ++moved;
    if (moved == 0) return;
    const size_t reverted = settle(before);
    stats.onto_creases += moved - std::min(moved, reverted);
    stats.reverted += reverted;
  }

  /// Edge flips that put faces onto the input: two faces whose shared edge misses the input
  /// (a chamfer across a crease) while the edge between their other corners lies on it, and
  /// both faces it would make do too, become those two. A split there would have turned a face
  /// over (a corner where the chord from a wall to the other face passes the crease's end).
  /// Only edges with an end in @p weigh, which comes back holding the flipped faces' corners.
  /// @return edges flipped
  size_t flip_onto_input(std::vector<char>& weigh, SnapStats& stats) {
    const Edges e = edges_of(m_);
    const std::vector<Vec3> normal = vertex_normals();
    const size_t ne = e.ends.size();
    const std::vector<Mask> face_mask = face_plane_masks(m_, mask_);
    auto opposite = [&](uint32_t f, uint32_t a, uint32_t b) {
      for (uint32_t v : m_.triangles[f])
        if (v != a && v != b) return v;
      return a;
    };
    // The two faces a flip of edge k makes: f0 runs a → b → c in some rotation, and the new
    // faces (c, a, d) and (d, b, c) keep its facing.
    auto flipped_pair = [&](size_t k, uint32_t c, uint32_t d) {
      const uint32_t a = e.ends[k][0], b = e.ends[k][1];
      const auto& t0 = m_.triangles[e.faces[k][0]];
      int i = 0;
      while (t0[i] != a) ++i;
      using Tri = std::array<uint32_t, 3>;
      return t0[(i + 1) % 3] == b ? std::array<Tri, 2>{Tri{c, a, d}, Tri{d, b, c}}
                                  : std::array<Tri, 2>{Tri{c, d, a}, Tri{d, c, b}};
    };
    const double on = 0.1 * p_.tolerance;
    std::vector<char> flip(ne, 0);
    tbb::parallel_for(size_t(0), ne, [&](size_t k) {
      const uint32_t a = e.ends[k][0], b = e.ends[k][1];
      if (!weigh[a] && !weigh[b]) return;
      // (Ends facing alike: no crease between them to cut off.)
      if (dot(normalized(normal[a]), normalized(normal[b])) >= 0.985) return;
      const uint32_t f0 = e.faces[k][0], f1 = e.faces[k][1];
      if (f0 == f1 || face_mask[f0] != 0 || face_mask[f1] != 0) return;
      const uint32_t c = opposite(f0, a, b), d = opposite(f1, a, b);
      if (c == d) return;
      for (uint32_t v : {a, b, c, d})
        if (frozen_[v] || mask_[v] != 0) return;
      const Vec3 &pa = m_.vertices[a], &pb = m_.vertices[b], &pc = m_.vertices[c],
                 &pd = m_.vertices[d];
      if (input_.closest((pa + pb) * 0.5, p_.reach).distance <= p_.tolerance) return;
      const TriangleIndex::Hit mid = input_.closest((pc + pd) * 0.5, p_.reach);
      if (!(mid.distance <= on) || !usable(mid)) return;
      // Each new face on the input, facing as the input does there (no fold).
      for (const auto& t : flipped_pair(k, c, d)) {
        const Vec3& p0 = m_.vertices[t[0]];
        const TriangleIndex::Hit h =
            input_.closest((p0 + m_.vertices[t[1]] + m_.vertices[t[2]]) * (1.0 / 3), p_.reach);
        if (!(h.distance <= on) || !agrees(h, face_cross(m_, t))) return;
      }
      flip[k] = 1;
    });
    // Each face flips once a round.
    std::vector<char> taken(m_.triangles.size(), 0);
    const auto key = [](uint32_t u, uint32_t v) {
      return uint64_t(std::min(u, v)) << 32 | std::max(u, v);
    };
    std::unordered_set<uint64_t> edges;  // a flip onto an existing edge would pinch the mesh
    edges.reserve(2 * ne);
    for (const auto& ends : e.ends) edges.insert(key(ends[0], ends[1]));
    size_t flipped = 0;
    std::fill(weigh.begin(), weigh.end(), 0);
    for (size_t k = 0; k < ne; ++k) {
      if (!flip[k]) continue;
      const uint32_t f0 = e.faces[k][0], f1 = e.faces[k][1];
      if (taken[f0] || taken[f1]) continue;
      const uint32_t a = e.ends[k][0], b = e.ends[k][1];
      const uint32_t c = opposite(f0, a, b), d = opposite(f1, a, b);
      if (edges.count(key(c, d))) continue;
      const auto [n0, n1] = flipped_pair(k, c, d);
      const Vec3 before = face_cross(m_, m_.triangles[f0]) + face_cross(m_, m_.triangles[f1]);
      if (spoiled(m_, n0, before) || spoiled(m_, n1, before)) continue;
      m_.triangles[f0] = n0;
      m_.triangles[f1] = n1;
      taken[f0] = taken[f1] = 1;
      edges.erase(key(a, b));
      edges.insert(key(c, d));
      for (uint32_t v : {a, b, c, d}) weigh[v] = 1;
      ++flipped;
    }
    stats.flipped += flipped;
    return flipped;
  }

  /// Each sharp corner of the input within reach gets its nearest outer vertex (not on a cut
  /// face, not frozen).
  void snap_corners(const std::vector<Vec3>& normal, const std::vector<bool>& outer,
                    SnapStats& stats) {
    const Box3 box = bounds(m_).grown(p_.reach);
    for (const Vec3& c : *p_.corners) {
      if (!box.contains(c) || !in_cell(c)) continue;
      size_t best = SIZE_MAX;
      double best_d = 2 * p_.reach;  // the vertex may have moved off toward a face already
      for (size_t v = 0; v < m_.vertices.size(); ++v) {
        if (frozen_[v] || !outer[v] || mask_[v] != 0) continue;
        const double d = norm(m_.vertices[v] - c);
        if (d < best_d) best_d = d, best = v;
      }
      if (best == SIZE_MAX || dot(normal[best], normal[best]) <= 0) continue;
      m_.vertices[best] = c;
      ++stats.corners;
    }
  }

  /// The input's points the outer surface must come near: its vertices and, every half voxel,
  /// its creases, inside the part's box, a voxel inside every cut plane and off the frozen
  /// geometry.
  void gather_coverage() {
    const double h = p_.reach;
    const Box3 box = bounds(m_).grown(h);
    const auto take = [&](const Vec3& q) {
      if (box.contains(q) &&
          std::all_of(cell_.begin(), cell_.end(),
                      [&](const HalfSpace& hs) { return hs.distance(q) <= -h; }) &&
          !(p_.frozen && p_.frozen(q)))
        cover_.push_back(q);
    };
    for (const Vec3& v : input_.mesh().vertices) take(v);
    if (!p_.creases) return;
    for (const auto& [a, b] : *p_.creases) {
      if (!box.contains(a) && !box.contains(b) && !box.contains((a + b) * 0.5)) continue;
      const int n = int(std::ceil(norm(b - a) / (0.5 * h)));
      for (int i = 1; i < n; ++i) take(a + (b - a) * (double(i) / n));
    }
  }

  /// Coverage: each outer face (or edge) that is the nearest of the surface to an input point
  /// it misses by more than cover_tolerance gets a new vertex there, the farthest such point:
  /// a ridge or a tip that no vertex came near (a chord only sees the input below itself).
  /// Points reached are dropped; the others are looked at again next round.
  void add_coverage(const Edges& e, const std::vector<Mask>& face_mask, std::vector<char>& split,
                    std::vector<Vec3>& at, std::vector<char>& cap, std::vector<Vec3>& cap_at) {
    if (cover_.empty()) return;
    const TriangleIndex surface(m_);
    std::vector<TriangleIndex::Hit> hit(cover_.size());
    tbb::parallel_for(size_t(0), cover_.size(),
                      [&](size_t i) { hit[i] = surface.closest(cover_[i], p_.reach); });
    std::vector<double> worst_edge(split.size(), 0), worst_face(cap.size(), 0);
    std::vector<Vec3> kept;
    for (size_t i = 0; i < cover_.size(); ++i) {
      const TriangleIndex::Hit& h = hit[i];
      if (!(h.distance > p_.cover_tolerance) || !std::isfinite(h.distance)) continue;
      kept.push_back(cover_[i]);
      const uint32_t t = h.triangle;
      const auto& tri = m_.triangles[t];
      if (face_mask[t] != 0 || frozen_[tri[0]] || frozen_[tri[1]] || frozen_[tri[2]]) continue;
      // Not the far side of a thin wall: the input faces the way the surface does.
      const TriangleIndex::Hit on = input_.closest(cover_[i], p_.reach);
      if (!agrees(on, face_cross(m_, tri))) continue;
      const auto& eid = e.of_face[t];
      if (h.feature >= 4) {
        const uint32_t k = eid[size_t(h.feature - 4)];
        const uint32_t f0 = e.faces[k][0], f1 = e.faces[k][1];
        if (face_mask[f0] || face_mask[f1] || cap[f0] || cap[f1]) continue;
        if (split[k] && worst_edge[k] == 0) continue;  // split for its chord already
        if (h.distance > worst_edge[k]) worst_edge[k] = h.distance, at[k] = cover_[i], split[k] = 1;
      } else {
        if (split[eid[0]] || split[eid[1]] || split[eid[2]]) continue;
        if (cap[t] && worst_face[t] == 0) continue;
        if (h.distance > worst_face[t])
          worst_face[t] = h.distance, cap_at[t] = cover_[i], cap[t] = 1;
      }
    }
    // A face that takes a coverage vertex keeps no split edge of its own (as caps).
    for (size_t t = 0; t < cap.size(); ++t)
      if (cap[t] && worst_face[t] > 0) {
        const auto& eid = e.of_face[t];
        if (split[eid[0]] || split[eid[1]] || split[eid[2]]) cap[t] = 0;
      }
    cover_ = std::move(kept);
  }

  /// One round: split every edge whose midpoint misses the input by more than the tolerance.
  /// @return edges split
  size_t refine(SnapStats& stats) {
    const Edges e = edges_of(m_);
    const size_t ne = e.ends.size();
    const std::vector<Mask> face_mask = face_plane_masks(m_, mask_);
    const std::vector<Vec3> normal = vertex_normals();
    std::vector<Vec3> at(ne);
    std::vector<char> split(ne, 0);
    tbb::parallel_for(size_t(0), ne, [&](size_t k) {
      const uint32_t a = e.ends[k][0], b = e.ends[k][1];
      if (frozen_[a] || frozen_[b]) return;
      if (!dirty_[a] && !dirty_[b]) return;  // weighed in the last round already
      const Mask f0 = face_mask[e.faces[k][0]], f1 = face_mask[e.faces[k][1]];
      if (f0 & f1) return;  // inside a cut face
      const Vec3 &pa = m_.vertices[a], &pb = m_.vertices[b];
      const double len = norm(pb - pa);
      if (len < 4 * p_.tolerance) return;
      const Vec3 mid = (pa + pb) * 0.5;
      Vec3 q;
      // Ends whose normals differ may lie on two faces of a crease: the chord misses the input
      // most where it passes the crease, not at its midpoint.
      const Vec3 na = normalized(normal[a]), nb = normalized(normal[b]);
      if (!(f0 | f1) && dot(na, nb) < 0.985 && on_crease(pa, pb, q)) {
        const double t = std::clamp(dot(q - pa, pb - pa) / (len * len), 0.0, 1.0);
        if (norm(pa + (pb - pa) * t - q) <= p_.tolerance) return;
      } else {
        // A chord between nearly parallel normals sags about len · angle / 8 (a circular arc):
        // well under the tolerance, no need to measure it.
        if (len * std::acos(std::min(1.0, dot(na, nb))) < 2 * p_.tolerance) return;
        const TriangleIndex::Hit h = input_.closest(mid, p_.reach);
        if (h.distance <= p_.tolerance) return;
        // (Farther than half the chord: a jump across, not the chord's sag.)
        const Vec3 n = normal[a] + normal[b];
        if (!((f0 | f1) == 0 ? on_surface(h, n, q) : target(mid, f0 | f1, n, q)) ||
            norm(q - mid) > 0.5 * len)
          return;
      }
      at[k] = q;
      split[k] = 1;
    });
    // A face none of whose edges is split can still miss the input inside: three vertices on
    // three creases around a corner make a cap over it whose edges all lie on faces. Its
    // centroid goes to the input; the creases then split towards the corner.
    const size_t nt = m_.triangles.size();
    std::vector<Vec3> cap_at(nt);
    std::vector<char> cap(nt, 0);
    tbb::parallel_for(size_t(0), nt, [&](size_t t) {
      const auto& tri = m_.triangles[t];
      const auto& eid = e.of_face[t];
      if (face_mask[t] != 0 || split[eid[0]] || split[eid[1]] || split[eid[2]]) return;
      if (frozen_[tri[0]] || frozen_[tri[1]] || frozen_[tri[2]]) return;
      if (!dirty_[tri[0]] && !dirty_[tri[1]] && !dirty_[tri[2]]) return;
      const Vec3 n0 = normalized(normal[tri[0]]), n1 = normalized(normal[tri[1]]),
                 n2 = normalized(normal[tri[2]]);
      if (std::min({dot(n0, n1), dot(n1, n2), dot(n2, n0)}) >= 0.985) return;
      const Vec3 &a = m_.vertices[tri[0]], &b = m_.vertices[tri[1]], &c = m_.vertices[tri[2]];
      const Vec3 mid = (a + b + c) * (1.0 / 3);
      const TriangleIndex::Hit h = input_.closest(mid, p_.reach);
      if (h.distance <= p_.tolerance) return;
      Vec3 q;
      const double span = std::max({norm(b - a), norm(c - b), norm(a - c)});
      if (!on_surface(h, face_cross(m_, tri), q) || norm(q - mid) > 0.5 * span) return;
      cap_at[t] = q;
      cap[t] = 1;
    });
    add_coverage(e, face_mask, split, at, cap, cap_at);
    // Faces with a split edge are cut into two, three or four, capped ones into three; a child
    // that turns over against its parent cancels the splits of the parent, and the round is
    // redone.
    for (int attempt = 0; attempt < 4; ++attempt) {
      TriangleMesh out;
      out.vertices = m_.vertices;
      std::vector<uint32_t> vid(ne, 0);
      std::vector<Mask> masks = mask_;
      std::vector<char> frozen = frozen_;
      size_t n_split = 0;
      const auto add_vertex = [&](const Vec3& p) {
        out.vertices.push_back(p);
        masks.push_back(mask_of(p));
        frozen.push_back(0);
        ++n_split;
        return uint32_t(out.vertices.size() - 1);
      };
      for (size_t k = 0; k < ne; ++k)
        if (split[k]) vid[k] = add_vertex(at[k]);
      std::vector<uint32_t> cap_vid(nt, 0);
      for (size_t t = 0; t < nt; ++t)
        if (cap[t]) cap_vid[t] = add_vertex(cap_at[t]);
      if (n_split == 0) return 0;
      bool cancelled = false;
      // A new vertex on the spot of another (in single precision) would weld to it. (Counted
      // in a hash of the new vertices' spots: a spot that only old vertices share cancels
      // nothing.)
      {
        std::unordered_map<FloatKey, uint32_t, FloatKeyHash> on_spot;
        on_spot.reserve(2 * n_split);
        for (size_t v = m_.vertices.size(); v < out.vertices.size(); ++v)
          ++on_spot[float_key(out.vertices[v])];
        for (size_t v = 0; v < m_.vertices.size(); ++v) {
          const auto it = on_spot.find(float_key(out.vertices[v]));
          if (it != on_spot.end()) ++it->second;
        }
        const auto shared = [&](uint32_t v) { return on_spot.at(float_key(out.vertices[v])) > 1; };
        for (size_t k = 0; k < ne; ++k)
          if (split[k] && shared(vid[k])) split[k] = 0, cancelled = true;
        for (size_t t = 0; t < nt; ++t)
          if (cap[t] && shared(cap_vid[t])) cap[t] = 0, cancelled = true;
        if (cancelled) continue;
      }
      for (size_t t = 0; t < m_.triangles.size(); ++t) {
        const auto& tri = m_.triangles[t];
        const auto& eid = e.of_face[t];
        const size_t first = out.triangles.size();
        if (cap[t]) {
          const uint32_t m = cap_vid[t];
          out.triangles.push_back({tri[0], tri[1], m});
          out.triangles.push_back({tri[1], tri[2], m});
          out.triangles.push_back({tri[2], tri[0], m});
        } else {
          subdivide(
              tri,
              {split[eid[0]] ? vid[eid[0]] : UINT32_MAX, split[eid[1]] ? vid[eid[1]] : UINT32_MAX,
               split[eid[2]] ? vid[eid[2]] : UINT32_MAX},
              out);
        }
        const Vec3 parent = face_cross(m_, tri);
        for (size_t c = first; c < out.triangles.size(); ++c)
          if (out.triangles.size() - first > 1 && spoiled(out, out.triangles[c], parent)) {
            for (uint32_t k : eid) split[k] = 0;
            cap[t] = 0;
            cancelled = true;
            break;
          }
      }
      if (cancelled) continue;
      dirty_.assign(out.vertices.size(), 0);
      std::fill(dirty_.begin() + long(m_.vertices.size()), dirty_.end(), 1);
      m_ = std::move(out);
      mask_ = std::move(masks);
      frozen_ = std::move(frozen);
      stats.split_edges += n_split;
      return n_split;
    }
    return 0;
  }

  /// Triangle @p t with new vertices @p mid on its edges (UINT32_MAX: edge not split), same
  /// winding; two split edges make a quad cut along its shorter diagonal.
  static void subdivide(const std::array<uint32_t, 3>& t, const std::array<uint32_t, 3>& mid,
                        TriangleMesh& out) {
    const int n = (mid[0] != UINT32_MAX) + (mid[1] != UINT32_MAX) + (mid[2] != UINT32_MAX);
    if (n == 0) {
      out.triangles.push_back(t);
      return;
    }
    if (n == 3) {
      out.triangles.push_back({t[0], mid[0], mid[2]});
      out.triangles.push_back({mid[0], t[1], mid[1]});
      out.triangles.push_back({mid[2], mid[1], t[2]});
      out.triangles.push_back({mid[0], mid[1], mid[2]});
      return;
    }
    // Rotate so that edge 0 (corner 0 → 1) is split and, with two, edge 1 is the other.
    int r = 0;
    if (n == 1) {
      while (mid[r] == UINT32_MAX) ++r;
    } else {
      while (mid[r] == UINT32_MAX || mid[(r + 1) % 3] == UINT32_MAX) ++r;
    }
    const uint32_t a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
    const uint32_t m0 = mid[r];
    if (n == 1) {
      out.triangles.push_back({a, m0, c});
      out.triangles.push_back({m0, b, c});
      return;
    }
    const uint32_t m1 = mid[(r + 1) % 3];
    out.triangles.push_back({m0, b, m1});
    // The quad a, m0, m1, c: along the shorter diagonal.
    const double d0 = norm(out.vertices[a] - out.vertices[m1]);
    const double d1 = norm(out.vertices[m0] - out.vertices[c]);
    if (d0 <= d1) {
      out.triangles.push_back({a, m0, m1});
      out.triangles.push_back({a, m1, c});
    } else {
      out.triangles.push_back({a, m0, c});
      out.triangles.push_back({m0, m1, c});
    }
  }

  TriangleMesh m_;
  const std::vector<HalfSpace>& cell_;
  const TriangleIndex& input_;
  const SnapParams& p_;
  std::vector<Mask> mask_;
  std::vector<char> frozen_;
  static constexpr uint32_t kNoTriangle = UINT32_MAX;
  std::vector<uint32_t> on_triangle_;  ///< the input triangle each outer vertex was snapped onto
  std::vector<char> dirty_;            ///< new in the last round: its edges are weighed in the next
  std::vector<Vec3> cover_;            ///< input points not yet reached (gather_coverage)
};

}  // namespace

std::vector<Vec3> sharp_corners(const TriangleMesh& input) {
  const TriangleMesh mesh = weld_exact(input);
  std::vector<std::vector<Vec3>> normals(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    const Vec3 n = normalized(face_cross(mesh, t));
    if (!is_finite(n) || norm(n) == 0) continue;
    for (uint32_t v : t) normals[v].push_back(n);
  }
  std::vector<Vec3> out;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const std::vector<Vec3>& ns = normals[v];
    if (ns.size() < 3) continue;
    // Greedy: the normal farthest from the first, then the one farthest off their plane.
    const Vec3& a = ns[0];
    const Vec3* b = &ns[0];
    for (const Vec3& n : ns)
      if (norm(cross(a, n)) > norm(cross(a, *b))) b = &n;
    const Vec3 ab = cross(a, *b);
    double det = 0;
    for (const Vec3& n : ns) det = std::max(det, std::abs(dot(ab, n)));
    if (det > 0.25) out.push_back(mesh.vertices[v]);
  }
  return out;
}

std::vector<std::array<Vec3, 2>> sharp_creases(const TriangleMesh& input, double min_angle_deg) {
  const TriangleMesh mesh = weld_exact(input);
  const Edges e = edges_of(mesh);
  const double min_cos = std::cos(min_angle_deg * M_PI / 180);
  std::vector<std::array<Vec3, 2>> out;
  for (size_t k = 0; k < e.ends.size(); ++k) {
    const Vec3 n0 = normalized(face_cross(mesh, mesh.triangles[e.faces[k][0]]));
    const Vec3 n1 = normalized(face_cross(mesh, mesh.triangles[e.faces[k][1]]));
    if (is_finite(n0) && is_finite(n1) && dot(n0, n1) < min_cos)
      out.push_back({mesh.vertices[e.ends[k][0]], mesh.vertices[e.ends[k][1]]});
  }
  return out;
}

TriangleMesh snap_to_surface(const TriangleMesh& mesh, const std::vector<HalfSpace>& cell,
                             const TriangleIndex& input, const SnapParams& params,
                             SnapStats* stats) {
  SnapStats local;
  if (cell.size() > 64 || mesh.triangles.empty()) return mesh;
  return Snapper(mesh, cell, input, params).run(stats ? *stats : local);
}

}  // namespace vdbops
