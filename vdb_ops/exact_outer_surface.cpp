#include "exact_outer_surface.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "mesh_topology.h"
#include "polygon_triangulation.h"

namespace vdbops {
namespace {

/// mm: an input point this close to a cut plane is on it (double rounding, not geometry).
constexpr double kOnPlane = 1e-7;

int side_of(double d) {
  return d < -kOnPlane ? -1 : (d > kOnPlane ? 1 : 0);
}

/// A corner of a clipped input polygon and what the edge from it to the next corner lies on:
/// edge j of the input triangle (j ≥ 0) or cut plane −1 − carrier.
struct Corner {
  uint32_t point;
  int carrier;
};

/// The input ∩ cell as polygons over one table of points, every point made once by what it
/// is (an input vertex, an input edge across a plane, a triangle across two planes) so that
/// neighbouring polygons share it exactly.
class CellClip {
 public:
  CellClip(const TriangleMesh& input, const std::vector<HalfSpace>& cell)
      : in_(input), cell_(cell), vertex_point_(input.vertices.size(), UINT32_MAX) {}

  /// False (with @p why) where the input has an edge on a cut plane.
  bool run(std::string& why) {
    const size_t nk = cell_.size();
    std::vector<Corner> poly, next;
    for (uint32_t t = 0; t < in_.triangles.size(); ++t) {
      const auto& tri = in_.triangles[t];
      bool outside = false, inside = true, degenerate = false;
      for (size_t k = 0; k < nk && !outside; ++k) {
        int s[3], zeros = 0, out = 0;
        for (int j = 0; j < 3; ++j) {
          s[j] = side_of(cell_[k].distance(in_.vertices[tri[j]]));
          zeros += s[j] == 0;
          out += s[j] > 0;
        }
        if (out == 3) outside = true;
        if (zeros >= 2) degenerate = true;
        if (out + zeros > 0) inside = false;
      }
      if (outside) continue;
      if (degenerate) {
        why = "an edge of the input lies on a cut plane";
        return false;
      }
      poly.clear();
      for (int j = 0; j < 3; ++j) poly.push_back({vertex_point(tri[j]), j});
      if (!inside)
        for (size_t k = 0; k < nk && poly.size() >= 3; ++k) {
          if (!clip(t, int(k), poly, next)) {
            why = "a clipped input edge runs along two cut planes";
            return false;
          }
          poly.swap(next);
        }
      if (poly.size() < 3) continue;
      polygons.push_back(poly);
      polygon_triangle.push_back(t);
    }
    return true;
  }

  std::vector<Vec3> points;
  std::vector<uint64_t> on;  ///< per point, the planes it lies on
  std::vector<std::vector<Corner>> polygons;
  std::vector<uint32_t> polygon_triangle;

  /// A point made here for the caller (on the planes of @p on_mask and whatever else it is on).
  uint32_t add_point(const Vec3& p, uint64_t on_mask) {
    for (size_t k = 0; k < cell_.size() && k < 64; ++k)
      if (std::abs(cell_[k].distance(p)) <= kOnPlane) on_mask |= uint64_t(1) << k;
    points.push_back(p);
    on.push_back(on_mask);
    return uint32_t(points.size() - 1);
  }
  /// The corner of the cell on planes a, b, c, computed in one order whichever face asks;
  /// UINT32_MAX if they meet in no single point.
  uint32_t cell_vertex(int a, int b, int c) {
    int q[3] = {a, b, c};
    std::sort(q, q + 3);
    const PairKey key{(uint64_t(q[0]) << 32) | uint64_t(q[1]), uint32_t(q[2])};
    auto found = cell_vertices_.find(key);
    if (found != cell_vertices_.end()) return found->second;
    const Plane &p0 = cell_[q[0]].plane, &p1 = cell_[q[1]].plane, &p2 = cell_[q[2]].plane;
    const Vec3 c12 = cross(p1.normal, p2.normal), c20 = cross(p2.normal, p0.normal),
               c01 = cross(p0.normal, p1.normal);
    const double det = dot(p0.normal, c12);
    uint32_t id = UINT32_MAX;
    if (std::abs(det) > 1e-12)
      id = add_point((c12 * p0.offset + c20 * p1.offset + c01 * p2.offset) / det,
                     (uint64_t(1) << a) | (uint64_t(1) << b) | (uint64_t(1) << c));
    cell_vertices_.emplace(key, id);
    return id;
  }

 private:
  struct PairKey {
    uint64_t a;
    uint32_t b;
    bool operator==(const PairKey& o) const { return a == o.a && b == o.b; }
  };
  struct PairKeyHash {
    size_t operator()(const PairKey& k) const {
      return std::hash<uint64_t>()(k.a * 0x9e3779b97f4a7c15ULL + k.b);
    }
  };

  uint32_t vertex_point(uint32_t v) {
    if (vertex_point_[v] == UINT32_MAX) vertex_point_[v] = add_point(in_.vertices[v], 0);
    return vertex_point_[v];
  }
  /// Input edge (u, v) across plane k, computed from its ends in one order whichever
  /// triangle asks.
  uint32_t edge_point(uint32_t u, uint32_t v, int k) {
    if (u > v) std::swap(u, v);
    const PairKey key{(uint64_t(u) << 32) | v, uint32_t(k)};
    auto found = edge_points_.find(key);
    if (found != edge_points_.end()) return found->second;
    const uint32_t id = add_point(across(in_.vertices[u], in_.vertices[v], k), uint64_t(1) << k);
    edge_points_.emplace(key, id);
    return id;
  }
  Vec3 across(const Vec3& a, const Vec3& b, int k) const {
    const double da = cell_[k].distance(a), db = cell_[k].distance(b);
    return a + (b - a) * (da / (da - db));
  }
  int side(uint32_t p, int k) const {
    if (on[p] >> k & 1) return 0;
    return cell_[k].distance(points[p]) < 0 ? -1 : 1;
  }

  /// Sutherland–Hodgman against plane k; a new edge along the plane carries it.
  bool clip(uint32_t t, int k, const std::vector<Corner>& poly, std::vector<Corner>& out) {
    out.clear();
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
      const Corner& a = poly[i];
      const Corner& b = poly[(i + 1) % n];
      const int sa = side(a.point, k), sb = side(b.point, k);
      if (sa == 0 && sb == 0 && a.carrier < 0) return false;
      if (sa <= 0) out.push_back({a.point, sa == 0 && sb > 0 ? -1 - k : a.carrier});
      if (sa * sb >= 0) continue;
      uint32_t x;
      if (a.carrier >= 0) {
        const auto& tri = in_.triangles[t];
        x = edge_point(tri[a.carrier], tri[(a.carrier + 1) % 3], k);
      } else {
        // Along plane j inside this triangle: the point is this triangle's alone.
        const int j = -1 - a.carrier;
        x = add_point(across(points[a.point], points[b.point], k),
                      (uint64_t(1) << k) | (uint64_t(1) << j));
      }
      out.push_back({x, sa < 0 ? -1 - k : a.carrier});
    }
    return true;
  }

  const TriangleMesh& in_;
  const std::vector<HalfSpace>& cell_;
  std::vector<uint32_t> vertex_point_;
  std::unordered_map<PairKey, uint32_t, PairKeyHash> edge_points_;
  std::unordered_map<PairKey, uint32_t, PairKeyHash> cell_vertices_;
};

/// Orthonormal axes (u, w) of the plane with unit normal @p n, u × w = n: counter-clockwise in
/// (u, w) is counter-clockwise seen from the side n points to.
std::pair<Vec3, Vec3> plane_axes(const Vec3& n) {
  const Vec3 u =
      normalized(std::abs(n.x) < 0.6 ? cross(n, Vec3(1, 0, 0)) : cross(n, Vec3(0, 1, 0)));
  return {u, cross(n, u)};
}

/// A face of the cell: its corners counter-clockwise seen from outside (ids in the clip's
/// table) and the plane of the edge from each corner to the next (−1: the bounding square's).
struct CellFace {
  std::vector<uint32_t> corners;
  std::vector<int> edge_plane;
};

/// The face of the cell on plane @p k: a square on the plane larger than @p box, clipped by
/// the other planes. False when two of its corners' planes meet in no point.
bool cell_face(CellClip& clip, const std::vector<HalfSpace>& cell, int k, const Box3& box,
               CellFace& face) {
  const Vec3 n = cell[k].outward();
  const auto [u, w] = plane_axes(n);
  const Vec3 mid = (box.lo + box.hi) * 0.5;
  const Vec3 c = mid - n * cell[k].distance(mid);
  const double r = box.diagonal() + 1;
  struct Corner3 {
    Vec3 p;
    uint32_t id;
    int plane;  // of the edge to the next corner
  };
  std::vector<Corner3> poly, next;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    poly.push_back({c + u * (a * r) + w * (b * r), UINT32_MAX, -1});
  for (int j = 0; j < int(cell.size()) && !poly.empty(); ++j) {
    if (j == k) continue;
    auto side = [&](const Corner3& q) {
      if (q.id != UINT32_MAX && (clip.on[q.id] >> j & 1)) return 0;
      return side_of(cell[j].distance(q.p));
    };
    next.clear();
    for (size_t i = 0, m = poly.size(); i < m; ++i) {
      const Corner3& a = poly[i];
      const Corner3& b = poly[(i + 1) % m];
      const int sa = side(a), sb = side(b);
      if (sa <= 0) next.push_back({a.p, a.id, sa == 0 && sb > 0 ? j : a.plane});
      if (sa * sb >= 0) continue;
      Corner3 x{Vec3(), UINT32_MAX, sa < 0 ? j : a.plane};
      if (a.plane >= 0) {
        x.id = clip.cell_vertex(k, a.plane, j);
        if (x.id == UINT32_MAX) return false;
        x.p = clip.points[x.id];
      } else {
        const double da = cell[j].distance(a.p), db = cell[j].distance(b.p);
        x.p = a.p + (b.p - a.p) * (da / (da - db));
      }
      next.push_back(x);
    }
    poly.swap(next);
  }
  face = {};
  for (const Corner3& q : poly) {
    face.corners.push_back(q.id != UINT32_MAX ? q.id : clip.add_point(q.p, uint64_t(1) << k));
    face.edge_plane.push_back(q.plane);
  }
  return true;
}

}  // namespace

TriangleMesh welded_outward(const TriangleMesh& mesh, double orientation) {
  TriangleMesh w = weld_exact(mesh);
  if (orientation < 0)
    for (auto& t : w.triangles) std::swap(t[1], t[2]);
  return w;
}

ExactSurface exact_outer_surface(const TriangleMesh& remeshed, const std::vector<HalfSpace>& cell,
                                 const TriangleMesh& input, const SdfGrid& level_set,
                                 const ExactSurfaceParams& params) {
  ExactSurface result;
  auto fail = [&](std::string why) {
    result = {};
    result.failure = std::move(why);
    return result;
  };
  if (cell.size() > 64) return fail("more than 64 cut planes");
  const int nk = int(cell.size());

  // 1. What stays as remeshed: the faces with a vertex off the planes that params.keep marks
  // (connectors, labels, a hollow's cavity). Its rim on the cut faces: kept half-edges whose
  // twin is not kept, each on one plane.
  const size_t nv = remeshed.vertices.size();
  std::vector<uint64_t> vmask(nv);
  std::vector<char> keep(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    vmask[v] = plane_mask(remeshed.vertices[v], cell, params.plane_tolerance);
    // (Beyond a plane is a peg's: nothing of the clipped input is there.)
    bool beyond = false;
    for (const HalfSpace& c : cell)
      beyond |= c.distance(remeshed.vertices[v]) > params.plane_tolerance;
    keep[v] = vmask[v] == 0 && (beyond || (params.keep && params.keep(remeshed.vertices[v])));
  }
  std::vector<char> kept(remeshed.triangles.size(), 0);
  std::unordered_map<uint64_t, uint32_t> kept_edges;
  auto edge_key = [](uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; };
  for (size_t f = 0; f < remeshed.triangles.size(); ++f) {
    const auto& t = remeshed.triangles[f];
    kept[f] = keep[t[0]] || keep[t[1]] || keep[t[2]];
    if (kept[f])
      for (int j = 0; j < 3; ++j) kept_edges.emplace(edge_key(t[j], t[(j + 1) % 3]), uint32_t(f));
  }
  // A kept face's other corners are on a cut face's rim: one that marching cubes left just off
  // its plane (within params.rim_reach of that plane alone) goes onto it.
  std::vector<Vec3> position = remeshed.vertices;
  for (size_t f = 0; f < remeshed.triangles.size(); ++f) {
    if (!kept[f]) continue;
    for (uint32_t v : remeshed.triangles[f]) {
      if (keep[v] || vmask[v]) continue;
      int near = -1, count = 0;
      for (int k = 0; k < nk; ++k)
        if (std::abs(cell[k].distance(position[v])) <= params.rim_reach) {
          near = k;
          ++count;
        }
      if (count != 1) continue;
      position[v] -= cell[near].outward() * cell[near].distance(position[v]);
      vmask[v] = uint64_t(1) << near;
    }
  }
  struct Edge {
    uint32_t a, b;  // vertex ids in the output
  };
  std::vector<std::vector<Edge>> cap_edges(nk);  // per plane, the cut face's boundary, directed
  TriangleMesh& out = result.mesh;
  std::vector<uint32_t> vertex_out(nv, UINT32_MAX);
  auto kept_vertex = [&](uint32_t v) {
    if (vertex_out[v] == UINT32_MAX) {
      vertex_out[v] = uint32_t(out.vertices.size());
      out.vertices.push_back(position[v]);
    }
    return vertex_out[v];
  };
  for (const auto& [key, f] : kept_edges) {
    (void)f;
    const uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xffffffffu);
    if (kept_edges.count(edge_key(b, a))) continue;
    const uint64_t common = vmask[a] & vmask[b];
    if (common == 0) return fail("a connector or label reaches the outer surface");
    if ((common & (common - 1)) != 0) return fail("a connector or label reaches a cut face's edge");
    int k = 0;
    while (!(common >> k & 1)) ++k;
    cap_edges[k].push_back({kept_vertex(b), kept_vertex(a)});  // the cut face runs against it
  }
  for (size_t f = 0; f < remeshed.triangles.size(); ++f)
    if (kept[f]) {
      const auto& t = remeshed.triangles[f];
      out.triangles.push_back({kept_vertex(t[0]), kept_vertex(t[1]), kept_vertex(t[2])});
      result.source.push_back(FaceSource::remeshed);
    }

  // 2. The input clipped to the cell; its outline: polygon edges along a cut plane.
  CellClip clip(input, cell);
  std::string why;
  if (!clip.run(why)) return fail(why);
  {
    std::vector<Vec3> centroids;
    centroids.reserve(clip.polygons.size());
    for (const auto& poly : clip.polygons) {
      Vec3 c;
      for (const Corner& k : poly) c += clip.points[k.point];
      centroids.push_back(c / double(poly.size()));
    }
    for (double d : level_set.sample(centroids))
      if (d < -params.inside_limit)
        return fail("input surface inside the solid (it intersects itself)");
  }
  std::vector<uint32_t> point_out(clip.points.size(), UINT32_MAX);
  auto input_point = [&](uint32_t q) {
    if (q >= point_out.size()) point_out.resize(clip.points.size(), UINT32_MAX);
    if (point_out[q] == UINT32_MAX) {
      point_out[q] = uint32_t(out.vertices.size());
      out.vertices.push_back(clip.points[q]);
    }
    return point_out[q];
  };
  std::unordered_map<uint32_t, int> in_plane, out_plane;  // outline point → plane of its edges
  for (const auto& poly : clip.polygons)
    for (size_t i = 0; i < poly.size(); ++i) {
      if (poly[i].carrier >= 0) continue;
      const int k = -1 - poly[i].carrier;
      const uint32_t x = poly[i].point, y = poly[(i + 1) % poly.size()].point;
      if (!out_plane.emplace(x, k).second || !in_plane.emplace(y, k).second)
        return fail("the input's outline on a cut plane is pinched");
      cap_edges[k].push_back({input_point(y), input_point(x)});
    }
  for (const auto& [q, k] : out_plane) {
    (void)k;
    if (!in_plane.count(q)) return fail("the input's outline is open");
  }
  for (const auto& poly : clip.polygons)
    for (size_t i = 1; i + 1 < poly.size(); ++i)
      out.triangles.push_back(
          {input_point(poly[0].point), input_point(poly[i].point), input_point(poly[i + 1].point)});
  result.source.resize(out.triangles.size(), FaceSource::input);

  // 3. Each cut face: the outline's corners on its edges (where the outline passes from this
  // plane to a neighbour's) joined along the face's edges, the loops triangulated in its plane.
  const Box3 box = bounds(input);
  for (int k = 0; k < nk; ++k) {
    CellFace face;
    if (!cell_face(clip, cell, k, box, face)) return fail("three cut planes meet in a line");
    const size_t m = face.corners.size();
    if (m < 3) {
      if (!cap_edges[k].empty()) return fail("a cut face lies outside its cell");
      continue;
    }
    // Corners on the face's edges, by edge and position along it; arriving: the cut face's
    // boundary comes in along the outline and goes on along the face's edge.
    struct OnEdge {
      size_t edge;
      double t;
      uint32_t point;
      bool arriving;
    };
    std::vector<OnEdge> corners;
    for (const auto& [q, kin] : in_plane) {
      const int kout = out_plane.at(q);
      if (kin == kout || (kin != k && kout != k)) continue;
      const int other = kin == k ? kout : kin;
      size_t e = m;
      for (size_t i = 0; i < m; ++i)
        if (face.edge_plane[i] == other) e = i;
      if (e == m) return fail("the outline turns onto a plane that bounds no edge of the face");
      const Vec3& a = clip.points[face.corners[e]];
      const Vec3 ab = clip.points[face.corners[(e + 1) % m]] - a;
      corners.push_back({e, dot(clip.points[q] - a, ab) / dot(ab, ab), q, kout == k});
    }
    std::sort(corners.begin(), corners.end(), [](const OnEdge& x, const OnEdge& y) {
      return x.edge != y.edge ? x.edge < y.edge : x.t < y.t;
    });
    for (size_t c = 0; c < corners.size(); ++c) {
      if (!corners[c].arriving) continue;
      const OnEdge& to = corners[(c + 1) % corners.size()];
      if (to.arriving) return fail("the outline's corners on a cut face do not alternate");
      // Along the face's edges from this corner to the next, through the face's own corners.
      uint32_t from = input_point(corners[c].point);
      size_t e = corners[c].edge;
      const bool wraps = to.edge < e || (to.edge == e && to.t <= corners[c].t);
      for (size_t steps = 0; wraps ? (e != to.edge || steps == 0) : e != to.edge; ++steps) {
        const uint32_t v = input_point(face.corners[(e + 1) % m]);
        cap_edges[k].push_back({from, v});
        from = v;
        e = (e + 1) % m;
        if (steps > m) return fail("the outline's corners on a cut face do not alternate");
      }
      cap_edges[k].push_back({from, input_point(to.point)});
    }
    if (corners.empty() && cap_edges[k].empty()) continue;
    if (corners.empty()) {
      // No outline reaches the face's edges: they are all inside the solid or all outside.
      if (level_set.sample(clip.points[face.corners[0]]) < 0)
        for (size_t i = 0; i < m; ++i)
          cap_edges[k].push_back(
              {input_point(face.corners[i]), input_point(face.corners[(i + 1) % m])});
    }
    // The loops, in the plane's coordinates (counter-clockwise seen from outside). Where the
    // boundary touches itself (a pocket's rim pinched at a vertex), each way in is paired with
    // the way out that keeps the face on its left: the first clockwise from the way back.
    const Vec3 n = cell[k].outward();
    const auto [u, w] = plane_axes(n);
    std::vector<Point2> flat;
    std::vector<uint32_t> flat_id;
    std::unordered_map<uint32_t, uint32_t> flat_of;
    auto flat_point = [&](uint32_t v) {
      auto [it, fresh] = flat_of.emplace(v, uint32_t(flat.size()));
      if (fresh) {
        const Vec3& p = out.vertices[v];
        flat.push_back({dot(p, u), dot(p, w)});
        flat_id.push_back(v);
      }
      return it->second;
    };
    const auto& edges = cap_edges[k];
    std::unordered_map<uint32_t, std::vector<uint32_t>> leaving;
    for (uint32_t e = 0; e < edges.size(); ++e) {
      flat_point(edges[e].a);
      flat_point(edges[e].b);
      leaving[edges[e].a].push_back(e);
    }
    auto clockwise = [&](uint32_t from, uint32_t at, uint32_t to) {
      const Point2 &p = flat[flat_of[from]], &v = flat[flat_of[at]], &q = flat[flat_of[to]];
      const double bx = p.x - v.x, by = p.y - v.y, ox = q.x - v.x, oy = q.y - v.y;
      double a = -std::atan2(bx * oy - by * ox, bx * ox + by * oy);
      if (a <= 0) a += 2 * M_PI;
      return a;
    };
    std::vector<char> used(edges.size(), 0);
    std::vector<std::vector<uint32_t>> loops;
    for (uint32_t e0 = 0; e0 < edges.size(); ++e0) {
      if (used[e0]) continue;
      std::vector<uint32_t> loop;
      for (uint32_t e = e0;;) {
        used[e] = 1;
        loop.push_back(flat_of[edges[e].a]);
        const uint32_t v = edges[e].b;
        int best = -1;
        double best_angle = 0;
        for (uint32_t g : leaving[v]) {
          if (used[g] && g != e0) continue;
          const double a = clockwise(edges[e].a, v, edges[g].b);
          if (best < 0 || a < best_angle) {
            best = int(g);
            best_angle = a;
          }
        }
        if (best < 0) return fail("a cut face's boundary is open");
        if (uint32_t(best) == e0) break;
        if (loop.size() > edges.size()) return fail("a cut face's boundary is pinched");
        e = uint32_t(best);
      }
      loops.push_back(std::move(loop));
    }
    std::vector<std::array<uint32_t, 3>> tris;
    if (!triangulate_loops(flat, loops, tris)) return fail("a cut face's boundary crosses itself");
    for (const auto& t : tris)
      out.triangles.push_back({flat_id[t[0]], flat_id[t[1]], flat_id[t[2]]});
    result.source.resize(out.triangles.size(), FaceSource::cut_face);
  }

  // A volume far from the level set's is an input that is not what the level set made of it.
  const double volume = signed_volume(out), meshed = signed_volume(remeshed);
  if (std::abs(volume - meshed) > params.volume_slack * surface_area(remeshed))
    return fail("the clipped input's volume is not the level set's");
  return result;
}

}  // namespace vdbops
