#include "mesh_topology.h"

#include <algorithm>
#include <functional>
#include <numeric>
#include <unordered_map>

#include "sort_by_vertex.h"

namespace vdbops {
namespace {

struct PositionHash {
  size_t operator()(const Vec3& p) const {
    const std::hash<double> h;
    size_t s = h(p.x);
    s ^= h(p.y) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    s ^= h(p.z) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    return s;
  }
};

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

std::vector<uint32_t> weld_map(const TriangleMesh& mesh) {
  std::unordered_map<Vec3, uint32_t, PositionHash> first;
  first.reserve(mesh.vertices.size());
  std::vector<uint32_t> map(mesh.vertices.size());
  for (uint32_t i = 0; i < mesh.vertices.size(); ++i) {
    map[i] = first.emplace(mesh.vertices[i], i).first->second;
  }
  return map;
}

TriangleMesh weld_exact(const TriangleMesh& mesh) {
  const std::vector<uint32_t> map = weld_map(mesh);
  std::vector<uint32_t> compact(mesh.vertices.size(), UINT32_MAX);
  TriangleMesh out;
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    std::array<uint32_t, 3> w{map[t[0]], map[t[1]], map[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    for (uint32_t& v : w) {
      if (compact[v] == UINT32_MAX) {
        compact[v] = static_cast<uint32_t>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[v]);
      }
      v = compact[v];
    }
    out.triangles.push_back(w);
  }
  return out;
}

TriangleMesh collapse_short_edges(const TriangleMesh& mesh, double eps) {
  TriangleMesh w = weld_exact(mesh);
  UnionFind uf(w.vertices.size());
  bool any = false;
  for (const auto& t : w.triangles)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      if (norm(w.vertices[a] - w.vertices[b]) < eps) {
        uf.unite(a, b);
        any = true;
      }
    }
  if (!any) return w;
  TriangleMesh merged;
  merged.vertices = w.vertices;
  for (const auto& t : w.triangles) {
    merged.triangles.push_back({uf.find(t[0]), uf.find(t[1]), uf.find(t[2])});
  }
  // Representatives keep their position; weld_exact drops collapsed faces and unused vertices.
  return weld_exact(merged);
}

TriangleMesh remove_degenerate_faces(const TriangleMesh& mesh, double area_eps) {
  TriangleMesh w = weld_exact(mesh);
  for (int round = 0; round < 8; ++round) {
    UnionFind uf(w.vertices.size());
    bool any = false;
    for (const auto& t : w.triangles) {
      const Vec3 &a = w.vertices[t[0]], &b = w.vertices[t[1]], &c = w.vertices[t[2]];
      if (norm(cross(b - a, c - a)) > area_eps) continue;
      int shortest = 0;
      double len = 1e300;
      for (int i = 0; i < 3; ++i) {
        const double l = norm(w.vertices[t[i]] - w.vertices[t[(i + 1) % 3]]);
        if (l < len) {
          len = l;
          shortest = i;
        }
      }
      uf.unite(t[shortest], t[(shortest + 1) % 3]);
      any = true;
    }
    if (!any) break;
    TriangleMesh merged;
    merged.vertices = w.vertices;
    for (const auto& t : w.triangles)
      merged.triangles.push_back({uf.find(t[0]), uf.find(t[1]), uf.find(t[2])});
    w = weld_exact(merged);
  }
  return w;
}

double zero_area_limit(const TriangleMesh& mesh) {
  const double diag = bounds(mesh).diagonal();
  return 1e-14 * diag * diag;
}

MeshTopology analyze_topology(const TriangleMesh& mesh) {
  MeshTopology topo;
  topo.triangles = mesh.triangles.size();
  topo.signed_volume = signed_volume(mesh);
  const std::vector<uint32_t> map = weld_map(mesh);

  // Degenerate faces (repeated welded vertex, or zero area relative to the model size).
  const double area_eps = zero_area_limit(mesh);
  std::vector<std::array<uint32_t, 3>> faces;  // welded, non-repeating
  faces.reserve(mesh.triangles.size());
  std::vector<char> referenced(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    const std::array<uint32_t, 3> w{map[t[0]], map[t[1]], map[t[2]]};
    for (uint32_t v : w) referenced[v] = 1;
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++topo.degenerate_faces;
      continue;
    }
    const Vec3& a = mesh.vertices[w[0]];
    if (norm(cross(mesh.vertices[w[1]] - a, mesh.vertices[w[2]] - a)) <= area_eps)
      ++topo.degenerate_faces;
    faces.push_back(w);
  }
  topo.vertices = static_cast<size_t>(std::count(referenced.begin(), referenced.end(), 1));

  // Duplicate faces: same vertex set, either orientation.
  {
    std::vector<std::array<uint32_t, 3>> keys(faces);
    for (auto& k : keys) std::sort(k.begin(), k.end());
    sort_by_vertex(
        keys, mesh.vertices.size(), [](const std::array<uint32_t, 3>& k) { return k[0]; },
        std::less<std::array<uint32_t, 3>>());
    for (size_t i = 1; i < keys.size(); ++i) topo.duplicate_faces += keys[i] == keys[i - 1];
  }

  // Edges: key (lo, hi) with the direction each face runs along it.
  struct HalfEdge {
    uint64_t key;
    bool forward;  // runs lo -> hi
  };
  std::vector<HalfEdge> edges;
  edges.reserve(faces.size() * 3);
  for (const auto& f : faces) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = f[i], b = f[(i + 1) % 3];
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      edges.push_back({(uint64_t(lo) << 32) | hi, a == lo});
    }
  }
  sort_by_vertex(
      edges, mesh.vertices.size(), [](const HalfEdge& e) { return uint32_t(e.key >> 32); },
      [](const HalfEdge& p, const HalfEdge& q) {
        return p.key < q.key || (p.key == q.key && p.forward < q.forward);
      });
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const size_t n = j - i;
    if (n == 1)
      ++topo.boundary_edges;
    else if (n > 2)
      ++topo.nonmanifold_edges;
    else if (edges[i].forward == edges[i + 1].forward)
      ++topo.inconsistent_edges;
    i = j;
  }

  // Shells: components of the vertex-sharing graph.
  UnionFind uf(mesh.vertices.size());
  for (const auto& f : faces) {
    uf.unite(f[0], f[1]);
    uf.unite(f[1], f[2]);
  }
  for (uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    if (referenced[v] && map[v] == v && uf.find(v) == v) ++topo.shells;
  }
  // A shell made only of degenerate faces still counts once through its vertices above; a
  // vertex that only degenerate faces touch is its own root, which is the intended count.

  // Non-manifold vertices: the faces around a vertex must form a single fan, i.e. the link
  // edges (opposite edges of incident faces) must be connected.
  {
    std::vector<uint32_t> offset(mesh.vertices.size() + 1, 0);
    for (const auto& f : faces)
      for (uint32_t v : f) ++offset[v + 1];
    std::partial_sum(offset.begin(), offset.end(), offset.begin());
    std::vector<uint32_t> incident(offset.back());
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (uint32_t fi = 0; fi < faces.size(); ++fi)
      for (uint32_t v : faces[fi]) incident[fill[v]++] = fi;
    std::vector<uint32_t> link_vertices;
    std::vector<uint32_t> parent;
    for (uint32_t v = 0; v < mesh.vertices.size(); ++v) {
      const uint32_t begin = offset[v], end = offset[v + 1];
      if (end - begin < 2) continue;
      link_vertices.clear();
      for (uint32_t k = begin; k < end; ++k)
        for (uint32_t u : faces[incident[k]])
          if (u != v) link_vertices.push_back(u);
      std::sort(link_vertices.begin(), link_vertices.end());
      link_vertices.erase(std::unique(link_vertices.begin(), link_vertices.end()),
                          link_vertices.end());
      parent.resize(link_vertices.size());
      std::iota(parent.begin(), parent.end(), 0u);
      auto find = [&](uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
      };
      auto local = [&](uint32_t u) {
        return static_cast<uint32_t>(
            std::lower_bound(link_vertices.begin(), link_vertices.end(), u) -
            link_vertices.begin());
      };
      size_t components = link_vertices.size();
      for (uint32_t k = begin; k < end; ++k) {
        const auto& f = faces[incident[k]];
        uint32_t other[2], n = 0;
        for (uint32_t u : f)
          if (u != v) other[n++] = u;
        const uint32_t a = find(local(other[0])), b = find(local(other[1]));
        if (a != b) {
          parent[a] = b;
          --components;
        }
      }
      if (components > 1) ++topo.nonmanifold_vertices;
    }
  }
  return topo;
}

}  // namespace vdbops

namespace vdbops {

TriangleMesh orient_consistently(const TriangleMesh& welded) {
  TriangleMesh out = welded;
  const size_t nf = out.triangles.size();
  // Two-face edges: neighbour lists through a sorted edge table.
  struct Entry {
    uint64_t key;
    uint32_t face;
  };
  std::vector<Entry> entries;
  entries.reserve(nf * 3);
  for (uint32_t f = 0; f < nf; ++f) {
    const auto& t = out.triangles[f];
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      entries.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), f});
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& p, const Entry& q) { return p.key < q.key; });
  std::vector<std::vector<uint32_t>> neighbours(nf);
  for (size_t i = 0; i < entries.size();) {
    size_t j = i;
    while (j < entries.size() && entries[j].key == entries[i].key) ++j;
    if (j - i == 2) {
      neighbours[entries[i].face].push_back(entries[i + 1].face);
      neighbours[entries[i + 1].face].push_back(entries[i].face);
    }
    i = j;
  }
  auto runs_forward = [&](uint32_t f, uint32_t a, uint32_t b) {
    const auto& t = out.triangles[f];
    for (int i = 0; i < 3; ++i)
      if (t[i] == a && t[(i + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int> patch(nf, -1);
  std::vector<uint32_t> queue;
  int patches = 0;
  for (uint32_t seed = 0; seed < nf; ++seed) {
    if (patch[seed] >= 0) continue;
    const int id = patches++;
    queue.assign(1, seed);
    patch[seed] = id;
    double volume = 0;
    std::vector<uint32_t> members;
    while (!queue.empty()) {
      const uint32_t f = queue.back();
      queue.pop_back();
      members.push_back(f);
      const auto& t = out.triangles[f];
      volume += dot(out.vertices[t[0]], cross(out.vertices[t[1]], out.vertices[t[2]]));
      for (uint32_t g : neighbours[f]) {
        if (patch[g] >= 0) continue;
        // Shared edge (a, b) as f runs it; g must run it b -> a.
        const auto& tf = out.triangles[f];
        for (int i = 0; i < 3; ++i) {
          const uint32_t a = tf[i], b = tf[(i + 1) % 3];
          const auto& tg = out.triangles[g];
          if (std::find(tg.begin(), tg.end(), a) == tg.end() ||
              std::find(tg.begin(), tg.end(), b) == tg.end())
            continue;
          if (runs_forward(g, a, b)) std::swap(out.triangles[g][1], out.triangles[g][2]);
          break;
        }
        patch[g] = id;
        queue.push_back(g);
      }
    }
    if (volume < 0)
      for (uint32_t f : members) std::swap(out.triangles[f][1], out.triangles[f][2]);
  }
  return out;
}

}  // namespace vdbops

namespace vdbops {

namespace {

/// @p fn(a, b, faces) for every edge of @p mesh (its ends by index, a < b) with the number of
/// its faces, in edge order; a face's edge between two equal indices is no edge.
template <typename Fn>
void for_each_edge(const TriangleMesh& mesh, Fn&& fn) {
  std::vector<uint64_t> keys;
  keys.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      if (a != b) keys.push_back((uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    fn(uint32_t(keys[i] >> 32), uint32_t(keys[i] & 0xffffffffu), j - i);
    i = j;
  }
}

}  // namespace

std::vector<std::array<uint32_t, 2>> open_edges(const TriangleMesh& welded) {
  std::vector<std::array<uint32_t, 2>> out;
  for_each_edge(welded, [&](uint32_t a, uint32_t b, size_t faces) {
    if (faces % 2 == 1) out.push_back({a, b});
  });
  return out;
}

std::vector<std::array<uint32_t, 2>> rough_edges(const TriangleMesh& mesh) {
  std::vector<std::array<uint32_t, 2>> out;
  for_each_edge(mesh, [&](uint32_t a, uint32_t b, size_t faces) {
    if (faces != 2) out.push_back({a, b});
  });
  return out;
}

}  // namespace vdbops
