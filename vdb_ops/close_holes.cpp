#include "close_holes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "closest_point.h"
#include "mesh_topology.h"

namespace vdbops {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  return (uint64_t(a) << 32) | b;
}

/// Directed edge a → b to the face that runs along it.
using HalfEdges = std::unordered_map<uint64_t, uint32_t>;

HalfEdges half_edges(const TriangleMesh& m) {
  HalfEdges h;
  h.reserve(m.triangles.size() * 3);
  for (uint32_t f = 0; f < m.triangles.size(); ++f)
    for (int i = 0; i < 3; ++i)
      h.emplace(edge_key(m.triangles[f][i], m.triangles[f][(i + 1) % 3]), f);
  return h;
}

Vec3 face_normal(const TriangleMesh& m, uint32_t f) {
  const auto& t = m.triangles[f];
  return normalized(
      cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

int find(std::vector<int>& parent, int x) {
  while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
  return x;
}

/// Gives every fan of faces around a vertex beyond its first a vertex of its own, nudged a
/// micron into its fan (the census welds by position: two copies on one point would still be
/// one pinched vertex). @return the vertices split
size_t split_pinched_vertices(TriangleMesh& m) {
  // Fans are found on the faces as they were (the copies are written into m as found; the
  // old vertices keep their places, the copies go after them).
  const HalfEdges h = half_edges(m);
  const std::vector<std::array<uint32_t, 3>> was = m.triangles;
  const size_t nv = m.vertices.size();
  std::vector<uint32_t> start(nv + 1, 0), items;
  for (const auto& t : was)
    for (uint32_t v : t) ++start[v + 1];
  for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  items.resize(start[nv]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (uint32_t f = 0; f < was.size(); ++f)
    for (uint32_t v : was[f]) items[fill[v]++] = f;
  size_t split = 0;
  std::vector<int> parent;
  for (uint32_t v = 0; v < nv; ++v) {
    const uint32_t b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    parent.resize(e - b);
    for (uint32_t i = 0; i < e - b; ++i) parent[i] = int(i);
    auto local = [&](uint32_t f) {
      for (uint32_t i = b; i < e; ++i)
        if (items[i] == f) return int(i - b);
      return -1;
    };
    // Two faces at v are in one fan when they share an edge at v.
    for (uint32_t i = b; i < e; ++i) {
      const auto& t = was[items[i]];
      for (int k = 0; k < 3; ++k) {
        if (t[k] != v) continue;
        const uint32_t next = t[(k + 1) % 3];
        const auto across = h.find(edge_key(next, v));
        if (across == h.end()) continue;
        const int j = local(across->second);
        if (j >= 0) parent[size_t(find(parent, int(i - b)))] = find(parent, j);
      }
    }
    std::vector<int> fans;  // each fan's root, first seen first
    for (uint32_t i = 0; i < e - b; ++i) {
      const int r = find(parent, int(i));
      if (std::find(fans.begin(), fans.end(), r) == fans.end()) fans.push_back(r);
    }
    if (fans.size() < 2) continue;
    ++split;
    const Vec3 at = m.vertices[v];
    for (size_t k = 1; k < fans.size(); ++k) {
      Vec3 towards;
      double shortest = 1e300;
      int count = 0;
      for (uint32_t i = 0; i < e - b; ++i) {
        if (find(parent, int(i)) != fans[k]) continue;
        for (uint32_t w : was[items[b + i]]) {
          if (w == v) continue;
          towards += m.vertices[w];
          shortest = std::min(shortest, norm(m.vertices[w] - at));
          ++count;
        }
      }
      const Vec3 dir = normalized(towards / double(count) - at);
      const uint32_t copy = uint32_t(m.vertices.size());
      m.vertices.push_back(at + dir * std::min(1e-3, 0.01 * shortest));
      for (uint32_t i = 0; i < e - b; ++i) {
        if (find(parent, int(i)) != fans[k]) continue;
        const uint32_t f = items[b + i];
        for (int c = 0; c < 3; ++c)
          if (was[f][c] == v) m.triangles[f][c] = copy;
      }
    }
  }
  return split;
}

/// Merges each open-boundary vertex with every other within @p eps (a crack a file's rounding
/// left: two copies of one vertex a few microns apart), dropping the faces that collapse.
/// @return the vertices merged into another
size_t weld_near_on_boundary(TriangleMesh& m, double eps) {
  const HalfEdges h = half_edges(m);
  std::vector<uint32_t> rim;
  for (const auto& [key, face] : h)
    if (!h.count(edge_key(uint32_t(key), uint32_t(key >> 32)))) rim.push_back(uint32_t(key >> 32));
  std::sort(rim.begin(), rim.end());
  rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
  // Sorted along x, each vertex meets only those within eps of it along x.
  std::sort(rim.begin(), rim.end(),
            [&](uint32_t a, uint32_t b) { return m.vertices[a].x < m.vertices[b].x; });
  std::vector<uint32_t> to(m.vertices.size());
  for (uint32_t v = 0; v < to.size(); ++v) to[v] = v;
  size_t merged = 0;
  for (size_t i = 0; i < rim.size(); ++i)
    for (size_t j = i + 1; j < rim.size(); ++j) {
      const Vec3 &a = m.vertices[rim[i]], &b = m.vertices[rim[j]];
      if (b.x - a.x > eps) break;
      if (norm(b - a) > eps || to[rim[j]] != rim[j]) continue;
      to[rim[j]] = to[rim[i]];
      ++merged;
    }
  if (merged == 0) return 0;
  std::vector<std::array<uint32_t, 3>> kept;
  for (auto t : m.triangles) {
    for (uint32_t& v : t) v = to[v];
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) kept.push_back(t);
  }
  m.triangles = std::move(kept);
  return merged;
}

/// Drops the faces of no area (three corners on a line, by the census' measure): each leaves a
/// crack along its longest edge, which zip_crack closes by splitting the face across it.
/// @return the faces dropped
size_t drop_flat_faces(TriangleMesh& m) {
  const double area_eps = zero_area_limit(m);
  const size_t before = m.triangles.size();
  m.triangles.erase(
      std::remove_if(m.triangles.begin(), m.triangles.end(),
                     [&](const std::array<uint32_t, 3>& t) {
                       const Vec3& a = m.vertices[t[0]];
                       return norm(cross(m.vertices[t[1]] - a, m.vertices[t[2]] - a)) <= area_eps;
                     }),
      m.triangles.end());
  return before - m.triangles.size();
}

/// A patch's cost, compared worst fold first (in whole degrees, so that nearly flat
/// alternatives are told apart by area), then area.
struct Weight {
  double fold = 0;  ///< degrees, rounded up
  double area = 0;
  bool operator<(const Weight& o) const {
    return fold < o.fold || (fold == o.fold && area < o.area);
  }
};
const Weight kNoPatch{1e300, 1e300};

double fold_degrees(const Vec3& a, const Vec3& b) {
  return std::ceil(std::acos(std::clamp(dot(a, b), -1.0, 1.0)) * 180 / M_PI);
}

/// The polygon @p p (vertex indices, in the patch's winding) triangulated by Liepa's dynamic
/// programme; @p outside[k] is the normal of the mesh face across edge p[k] → p[k + 1].
/// Appends the triangles; returns the worst fold, or kNoPatch when every way has a flat face.
Weight fill_loop(const TriangleMesh& m, const std::vector<uint32_t>& p,
                 const std::vector<Vec3>& outside, std::vector<std::array<uint32_t, 3>>& out) {
  const size_t n = p.size();
  auto at = [&](size_t i) { return m.vertices[p[i]]; };
  std::vector<Weight> w(n * n);
  std::vector<uint32_t> apex(n * n, 0);
  auto W = [&](size_t i, size_t j) -> Weight& { return w[i * n + j]; };
  auto normal = [&](size_t i, size_t k, size_t j, double* area) {
    const Vec3 c = cross(at(k) - at(i), at(j) - at(i));
    const double len = norm(c);
    if (area) *area = 0.5 * len;
    return len > 0 ? c / len : Vec3();
  };
  // The normal of what lies across chord (i, j) inside the range: the mesh beyond an edge of
  // the loop, else the chord's triangle in the best sub-patch.
  auto inner = [&](size_t i, size_t j) {
    return j == i + 1 ? outside[i] : normal(i, apex[i * n + j], j, nullptr);
  };
  for (size_t len = 2; len < n; ++len)
    for (size_t i = 0; i + len < n; ++i) {
      const size_t j = i + len;
      Weight best = kNoPatch;
      for (size_t k = i + 1; k < j; ++k) {
        const Weight &a = W(i, k), &b = W(k, j);
        if (a.fold >= kNoPatch.fold || b.fold >= kNoPatch.fold) continue;
        double area = 0;
        const Vec3 nt = normal(i, k, j, &area);
        const double e = std::max({norm(at(k) - at(i)), norm(at(j) - at(k)), norm(at(i) - at(j))});
        if (area <= 1e-6 * e * e) continue;  // a sliver: rounds flat in single precision
        Weight c{std::max({a.fold, b.fold, fold_degrees(nt, inner(i, k)),
                           fold_degrees(nt, inner(k, j))}),
                 a.area + b.area + area};
        if (j == n - 1 && i == 0) c.fold = std::max(c.fold, fold_degrees(nt, outside[n - 1]));
        if (c < best) {
          best = c;
          apex[i * n + j] = uint32_t(k);
        }
      }
      W(i, j) = best;
    }
  const Weight total = W(0, n - 1);
  if (total.fold >= kNoPatch.fold) return kNoPatch;
  std::vector<std::pair<size_t, size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j < i + 2) continue;
    const size_t k = apex[i * n + j];
    out.push_back({p[i], p[k], p[j]});
    stack.push_back({i, k});
    stack.push_back({k, j});
  }
  return total;
}

/// Does segment [a, b] pass through the inside of triangle (p, q, r)? Touching at an end or
/// along an edge is not a crossing (neighbours of a patch meet it so).
bool crosses(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 d = b - a, e1 = q - p, e2 = r - p;
  const Vec3 s = cross(d, e2);
  const double det = dot(e1, s);
  const double scale = norm(d) * norm(e1) * norm(e2);
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel (coplanar: not a fold here)
  const Vec3 o = a - p;
  const double u = dot(o, s) / det;
  const Vec3 qv = cross(o, e1);
  const double v = dot(d, qv) / det, t = dot(e2, qv) / det;
  constexpr double eps = 1e-9;
  return t > eps && t < 1 - eps && u > eps && v > eps && u + v < 1 - eps;
}

bool triangles_cross(const std::array<Vec3, 3>& x, const std::array<Vec3, 3>& y) {
  for (int k = 0; k < 3; ++k) {
    if (crosses(x[k], x[(k + 1) % 3], y[0], y[1], y[2])) return true;
    if (crosses(y[k], y[(k + 1) % 3], x[0], x[1], x[2])) return true;
  }
  return false;
}

/// A loop that lies on a line (a T-junction crack: one face's edge with the other side's
/// vertices along it) closed by splitting that face into a fan through them; its plane and
/// winding stay. @p faces[k] owns half-edge loop[k] → loop[k + 1]. False (nothing changed)
/// unless every vertex of the loop is on its longest edge, in order, and no new face is a sliver.
bool zip_crack(TriangleMesh& m, const std::vector<uint32_t>& loop,
               const std::vector<uint32_t>& faces) {
  const size_t n = loop.size();
  size_t k = 0;
  auto length = [&](size_t i) { return norm(m.vertices[loop[(i + 1) % n]] - m.vertices[loop[i]]); };
  for (size_t i = 1; i < n; ++i)
    if (length(i) > length(k)) k = i;
  const uint32_t a = loop[k], b = loop[(k + 1) % n];
  const auto& f = m.triangles[faces[k]];
  int at = 0;  // f = (a, b, w) up to rotation (an earlier zip may have split it already)
  while (at < 3 && f[size_t(at)] != a) ++at;
  if (at == 3 || f[size_t((at + 1) % 3)] != b) return false;
  const uint32_t w = f[size_t((at + 2) % 3)];
  // The chain b → … → a, each vertex on segment [a, b] and farther from b than the last.
  std::vector<uint32_t> chain;
  for (size_t i = 1; i <= n; ++i) chain.push_back(loop[(k + i) % n]);
  const Vec3 pa = m.vertices[a], pb = m.vertices[b];
  const double len = norm(pa - pb);
  double last = 0;
  for (const uint32_t v : chain) {
    if (v == w) return false;
    const Vec3 q = m.vertices[v];
    const double along = dot(q - pb, pa - pb) / len;
    if (along < last || norm(cross(q - pb, pa - pb)) / len > 1e-4 * len) return false;
    last = along;
  }
  std::vector<std::array<uint32_t, 3>> fan;
  for (size_t j = 0; j + 1 < chain.size(); ++j) {
    const std::array<uint32_t, 3> t{chain[j + 1], chain[j], w};
    const Vec3 e1 = m.vertices[t[1]] - m.vertices[t[0]], e2 = m.vertices[w] - m.vertices[t[0]];
    const double e = std::max({norm(e1), norm(e2), norm(m.vertices[w] - m.vertices[t[1]])});
    if (0.5 * norm(cross(e1, e2)) <= 1e-6 * e * e) return false;
    fan.push_back(t);
  }
  m.triangles[faces[k]] = fan[0];
  m.triangles.insert(m.triangles.end(), fan.begin() + 1, fan.end());
  return true;
}

}  // namespace

ClosedHoles close_holes(const TriangleMesh& input, const HoleClosingParams& params) {
  ClosedHoles r;
  TriangleMesh m = weld_exact(input);  // (drops the faces that repeat a vertex)
  r.dropped = input.triangles.size() - m.triangles.size();
  r.welded = weld_near_on_boundary(m, params.weld);
  r.dropped += drop_flat_faces(m);
  MeshTopology topo = analyze_topology(m);
  if (topo.nonmanifold_edges > 0) {
    r.why_not = std::to_string(topo.nonmanifold_edges) + " edges have three or more faces";
    return r;
  }
  if (topo.degenerate_faces > 0 || topo.duplicate_faces > 0) {
    r.why_not = "duplicated faces";
    return r;
  }
  if (topo.inconsistent_edges > 0) {
    const TriangleMesh turned = orient_consistently(m);
    for (size_t f = 0; f < m.triangles.size(); ++f)
      r.flipped_faces += turned.triangles[f] != m.triangles[f];
    m = turned;
    topo = analyze_topology(m);
    if (topo.inconsistent_edges > 0) {
      r.why_not = "faces that no turning makes agree (a one-sided surface)";
      return r;
    }
  }
  r.split_vertices = split_pinched_vertices(m);

  // Boundary loops: from each boundary half-edge's end, its one outgoing boundary half-edge.
  const HalfEdges h = half_edges(m);
  std::unordered_map<uint32_t, std::pair<uint32_t, uint32_t>> next;  // from → (to, face)
  for (const auto& [key, face] : h) {
    const uint32_t a = uint32_t(key >> 32), b = uint32_t(key);
    if (h.count(edge_key(b, a))) continue;
    if (!next.emplace(a, std::make_pair(b, face)).second) {
      r.why_not = "a boundary that passes a vertex twice";
      return r;
    }
  }
  const double mesh_area = surface_area(m);
  std::vector<bool> used(m.vertices.size(), false);
  std::vector<std::array<uint32_t, 3>> patches;
  std::vector<uint32_t> starts;  // sorted, so the loops (and patch order) do not depend on hashing
  for (const auto& [a, to] : next) starts.push_back(a);
  std::sort(starts.begin(), starts.end());
  for (const uint32_t s : starts) {
    if (used[s]) continue;
    std::vector<uint32_t> loop, faces;  // faces[k]: the face along loop[k] → loop[k + 1]
    uint32_t v = s;
    do {
      used[v] = true;
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) {
        r.why_not = "an open boundary chain";
        return r;
      }
      faces.push_back(it->second.second);
      v = it->second.first;
    } while (v != s && !used[v]);
    if (v != s || loop.size() < 3) {
      r.why_not = "a boundary loop that does not close";
      return r;
    }
    if (loop.size() > params.max_loop) {
      r.why_not = "a hole of " + std::to_string(loop.size()) + " boundary edges";
      return r;
    }
    // The patch runs against the boundary: reversed, so edge p[k] → p[k + 1] is mesh half-edge
    // p[k + 1] → p[k] (face faces[n − 2 − k]).
    const size_t n = loop.size();
    std::vector<uint32_t> p(loop.rbegin(), loop.rend());
    std::vector<Vec3> outside(n);
    for (size_t k = 0; k < n; ++k) outside[k] = face_normal(m, faces[(2 * n - 2 - k) % n]);
    const Weight wgt = fill_loop(m, p, outside, patches);
    if (wgt.fold >= kNoPatch.fold && zip_crack(m, loop, faces)) {
      ++r.zipped;
      continue;
    }
    // Its mean width: a crack or a pinhole is narrower than the printer resolves.
    double perimeter = 0;
    for (size_t k = 0; k < n; ++k) perimeter += norm(m.vertices[p[(k + 1) % n]] - m.vertices[p[k]]);
    const bool pinhole = 2 * wgt.area / perimeter < params.pinhole;
    if (wgt.fold >= kNoPatch.fold || (wgt.fold > params.max_fold_degrees && !pinhole)) {
      char text[160];
      if (wgt.fold >= kNoPatch.fold)
        std::snprintf(text, sizeof text, "a hole of %zu edges that lies on a line", n);
      else
        std::snprintf(text, sizeof text,
                      "a hole of %zu edges (%.2g mm wide) whose patch would fold %.0f°", n,
                      2 * wgt.area / perimeter, wgt.fold);
      r.why_not = text;
      return r;
    }
    r.patch_area_mm2 += wgt.area;
    r.largest_loop = std::max(r.largest_loop, n);
    ++r.holes;
  }
  if (r.patch_area_mm2 > params.max_patch_share * mesh_area) {
    char text[120];
    std::snprintf(text, sizeof text, "the holes' patches would be %.1f %% of the surface",
                  100 * r.patch_area_mm2 / std::max(mesh_area, 1e-300));
    r.why_not = text;
    return r;
  }
  // A patch through the mesh (a hole beside a fold of the surface) is a guess, not a repair.
  if (!patches.empty()) {
    const TriangleIndex index(m);
    std::vector<uint32_t> near;
    for (const auto& t : patches) {
      const std::array<Vec3, 3> x{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
      const Vec3 c = (x[0] + x[1] + x[2]) / 3.0;
      const double reach = std::max({norm(x[0] - c), norm(x[1] - c), norm(x[2] - c)}) * (1 + 1e-9);
      index.touching(c, reach, near);
      for (const uint32_t f : near) {
        const auto& s = m.triangles[f];
        if (std::find_first_of(s.begin(), s.end(), t.begin(), t.end()) != s.end()) continue;
        if (triangles_cross(x, {m.vertices[s[0]], m.vertices[s[1]], m.vertices[s[2]]})) {
          r.why_not = "a hole's patch would pass through the surface";
          return r;
        }
      }
    }
  }
  r.patch_triangles = patches.size();
  m.triangles.insert(m.triangles.end(), patches.begin(), patches.end());
  r.topology = analyze_topology(m);
  if (!r.topology.closed_manifold_oriented() || r.topology.signed_volume == 0) {
    r.why_not = "the patched mesh is not closed and manifold";
    return r;
  }
  r.mesh = std::move(m);
  return r;
}

}  // namespace vdbops
