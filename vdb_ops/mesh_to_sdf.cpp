#include "mesh_to_sdf.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <unordered_set>

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"
#include "detail/triangle_band.h"
#include "mesh_topology.h"
#include "winding_number.h"

namespace vdbops {
namespace {

using openvdb::Coord;
using openvdb::FloatGrid;

struct IndexSpaceMesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
};

IndexSpaceMesh to_index_space(const TriangleMesh& mesh, const openvdb::math::Transform& xform) {
  IndexSpaceMesh out;
  out.points.resize(mesh.vertices.size());
  tbb::parallel_for(size_t(0), mesh.vertices.size(), [&](size_t i) {
    const Vec3& p = mesh.vertices[i];
    const openvdb::Vec3d q = xform.worldToIndex(openvdb::Vec3d(p.x, p.y, p.z));
    out.points[i] = openvdb::Vec3s(float(q.x()), float(q.y()), float(q.z()));
  });
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.triangles.emplace_back(t[0], t[1], t[2]);
  return out;
}

bool inside(double w) {
  return std::abs(w) >= 0.5;
}

using LeafT = FloatGrid::TreeType::LeafNodeType;

/// Sign the unsigned band and classify everything around it by the winding number, so that
/// every sign change of the result lies inside leaf nodes (where volumeToMesh sees it):
///  1. band voxels: one query each, value ±(unsigned distance); in leaves near open edges
///     every voxel is queried, the ones off the band getting a value whose zero crossing is
///     w = 0.5 (the cap of a hole); elsewhere the band's signs are flood-filled;
///  2. other 8³ blocks: classified from a lattice of block-corner queries; uniform → tile,
///     mixed → a leaf queried per voxel;
///  3. any tile whose sign disagrees with a touching leaf voxel becomes a queried leaf, until
///     none does;
///  4. every leaf voxel is made active, so volumeToMesh meshes every one of those changes.
/// Nothing outside the mesh's box is inside (w_at is 0 there), so no cap reaches the lattice's
/// edge, where an inside tile would meet the outside tiles beyond unmeshed.
class WindingSigner {
 public:
  /// @param open_points  world points along the mesh's open edges
  /// @param enclosed     level set of what the mesh encloses by flood fill (same transform);
  ///                     points it calls inside need no query
  /// @param mesh_box     index box of the mesh's vertices: nothing beyond it is inside. The cap
  ///                     w = 0.5 of a large hole bulges out of the model (a scanned statue's
  ///                     open base would grow a dome); this cuts it flat at the box instead.
  WindingSigner(FloatGrid& grid, const WindingNumber& wn, const MeshToSdfParams& params,
                const std::vector<Vec3>& open_points, const FloatGrid& enclosed,
                const openvdb::CoordBBox& mesh_box)
      : grid_(grid),
        wn_(wn),
        params_(params),
        bg_(grid.background()),
        enclosed_(enclosed),
        mesh_box_(mesh_box) {
    for (const Vec3& p : open_points) {
      const Coord c = grid.transform().worldToIndexCellCentered(openvdb::Vec3d(p.x, p.y, p.z));
      const Coord leaf = c & ~7;
      for (int dx = -8; dx <= 8; dx += 8)
        for (int dy = -8; dy <= 8; dy += 8)
          for (int dz = -8; dz <= 8; dz += 8) near_open_.insert(leaf + Coord(dx, dy, dz));
    }
  }

  size_t run() {
    std::vector<LeafT*> band, band_near_open;
    grid_.tree().getNodes(band);
    band.erase(std::remove_if(band.begin(), band.end(),
                              [&](LeafT* leaf) {
                                if (!near_open_.count(leaf->origin())) return false;
                                band_near_open.push_back(leaf);
                                return true;
                              }),
               band.end());
    sign_band(band, 0.0, 0.5);
    fill_leaves(band_near_open, /*band=*/true, 0.5, 0.7);
    // Inactive voxels of the other band leaves take the sign of the band next to them. The
    // tiles it signs are not trusted (a soup can make it call most of space inside): all are
    // reset to outside, and those near the model are classified by the winding number.
    openvdb::tools::signedFloodFill(grid_.tree());
    for (auto it = grid_.tree().beginValueAll(); it; ++it)
      if (it.isTileValue()) it.setValue(bg_);
    classify_blocks();
    if (params_.progress) params_.progress(0.85);
    grow_until_consistent();
    // Every sign change is now inside or between leaves; volumeToMesh meshes only those at an
    // active voxel, so a flood-filled one next to another would leave a hole.
    for (auto it = grid_.tree().beginLeaf(); it; ++it) it->setValuesOn();
    return queries_;
  }

 private:
  double w_at(const Coord& c) const {
    if (!mesh_box_.isInside(c)) return 0.0;
    if (enclosed_.tree().getValue(c) < 0) return 1.0;
    const openvdb::Vec3d p = grid_.transform().indexToWorld(c);
    return std::abs(wn_(Vec3(p.x(), p.y(), p.z())));
  }
  /// Negative even where the unsigned distance is 0 (a voxel centre on an internal sheet of
  /// overlapping shells), so no spurious surface appears inside the solid.
  float inside_value(float u) const {
    return -std::max(std::abs(u), float(1e-3 * params_.voxel_size));
  }
  float cap_value(double w) const {
    // Not a distance, but zero where w = 0.5; the rebuild redistances it.
    return float(std::clamp((0.5 - w) * 4.0 * params_.voxel_size, -double(bg_), double(bg_)));
  }

  struct CoordHash {
    size_t operator()(const Coord& c) const {
      return size_t(c.x()) * 73856093u ^ size_t(c.y()) * 19349663u ^ size_t(c.z()) * 83492791u;
    }
  };

  void sign_band(const std::vector<LeafT*>& leaves, double p0, double p1) {
    std::atomic<size_t> done{0}, queries{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 16), [&](const auto& range) {
      size_t q = 0;
      for (size_t i = range.begin(); i < range.end(); ++i)
        for (auto it = leaves[i]->beginValueOn(); it; ++it, ++q)
          if (inside(w_at(it.getCoord()))) it.setValue(inside_value(*it));
      queries += q;
      const size_t d = done.fetch_add(range.size()) + range.size();
      if (params_.progress) params_.progress(p0 + (p1 - p0) * double(d) / double(leaves.size()));
    });
    queries_ += queries;
  }

  /// Query whole leaves. Band voxels (|distance| < 2 voxels) are queried exactly; every other
  /// voxel is at least 2 voxels from the surface, so w is smooth around it and is interpolated
  /// from a stride-2 lattice of queries (125 per leaf instead of 512).
  void fill_leaves(const std::vector<LeafT*>& leaves, bool band, double p0, double p1) {
    std::atomic<size_t> done{0}, queries{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 8), [&](const auto& range) {
      size_t q = 0;
      float sub[5][5][5];
      for (size_t i = range.begin(); i < range.end(); ++i) {
        LeafT& leaf = *leaves[i];
        const Coord o = leaf.origin();
        for (int a = 0; a < 5; ++a)
          for (int b = 0; b < 5; ++b)
            for (int c = 0; c < 5; ++c) sub[a][b][c] = float(w_at(o + Coord(2 * a, 2 * b, 2 * c)));
        q += 125;
        for (auto it = leaf.beginValueAll(); it; ++it) {
          if (band && it.isValueOn()) {
            ++q;
            if (inside(w_at(it.getCoord())))
              it.setValue(inside_value(*it));
            else
              it.setValue(std::abs(*it));
            continue;
          }
          const Coord l = it.getCoord() - o;
          const int a = l.x() >> 1, b = l.y() >> 1, c = l.z() >> 1;
          const float fx = 0.5f * float(l.x() & 1), fy = 0.5f * float(l.y() & 1),
                      fz = 0.5f * float(l.z() & 1);
          auto lerp = [](float u, float v, float t) { return u + (v - u) * t; };
          const float w = lerp(lerp(lerp(sub[a][b][c], sub[a][b][c + 1], fz),
                                    lerp(sub[a][b + 1][c], sub[a][b + 1][c + 1], fz), fy),
                               lerp(lerp(sub[a + 1][b][c], sub[a + 1][b][c + 1], fz),
                                    lerp(sub[a + 1][b + 1][c], sub[a + 1][b + 1][c + 1], fz), fy),
                               fx);
          // Active: volumeToMesh only looks for crossings at active voxels.
          it.setValue(cap_value(w));
          it.setValueOn();
        }
      }
      queries += q;
      const size_t d = done.fetch_add(range.size()) + range.size();
      if (params_.progress) params_.progress(p0 + (p1 - p0) * double(d) / double(leaves.size()));
    });
    queries_ += queries;
  }

  void classify_blocks() {
    const openvdb::CoordBBox box = grid_.evalActiveVoxelBoundingBox();
    lo_ = Coord((box.min().x() >> 3) - 1, (box.min().y() >> 3) - 1, (box.min().z() >> 3) - 1);
    const Coord hi((box.max().x() >> 3) + 1, (box.max().y() >> 3) + 1, (box.max().z() >> 3) + 1);
    n_ = hi - lo_ + Coord(1);
    lattice_ =
        openvdb::CoordBBox(block_origin(0, 0, 0), block_origin(n_.x(), n_.y(), n_.z()) - Coord(1));
    std::vector<float> corner(size_t(n_.x() + 1) * (n_.y() + 1) * (n_.z() + 1));
    auto at = [&](int i, int j, int k) {
      return (size_t(i) * (n_.y() + 1) + size_t(j)) * (n_.z() + 1) + size_t(k);
    };
    tbb::parallel_for(0, n_.x() + 1, [&](int i) {
      for (int j = 0; j <= n_.y(); ++j)
        for (int k = 0; k <= n_.z(); ++k) corner[at(i, j, k)] = float(w_at(block_origin(i, j, k)));
    });
    queries_ += corner.size();
    std::vector<LeafT*> mixed;
    auto acc = grid_.getAccessor();
    for (int i = 0; i < n_.x(); ++i)
      for (int j = 0; j < n_.y(); ++j)
        for (int k = 0; k < n_.z(); ++k) {
          const Coord origin = block_origin(i, j, k);
          if (acc.probeConstLeaf(origin)) continue;
          int in = 0;
          for (int c = 0; c < 8; ++c)
            in += inside(corner[at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))]);
          if (in == 0 || in == 8)
            acc.addTile(1, origin, in == 8 ? -bg_ : bg_, false);
          else
            mixed.push_back(acc.touchLeaf(origin));
        }
    fill_leaves(mixed, false, 0.7, 0.8);
  }

  Coord block_origin(int i, int j, int k) const {
    return Coord((lo_.x() + i) * 8, (lo_.y() + j) * 8, (lo_.z() + k) * 8);
  }

  /// Does some voxel of @p leaf that touches the neighbour block at offset @p d differ in
  /// sign from @p tile_value?
  static bool disagrees(const LeafT& leaf, const Coord& d, float tile_value) {
    const bool tile_inside = tile_value < 0;
    auto range = [](int dd, int& a, int& b) {
      a = dd > 0 ? 7 : 0;
      b = dd < 0 ? 0 : 7;
    };
    int x0, x1, y0, y1, z0, z1;
    range(d.x(), x0, x1);
    range(d.y(), y0, y1);
    range(d.z(), z0, z1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (int z = z0; z <= z1; ++z)
          if ((leaf.getValue(LeafT::coordToOffset(Coord(x, y, z))) < 0) != tile_inside) return true;
    return false;
  }

  void grow_until_consistent() {
    std::vector<LeafT*> frontier;
    grid_.tree().getNodes(frontier);
    auto acc = grid_.getAccessor();
    while (!frontier.empty()) {
      std::vector<Coord> grow;
      for (const LeafT* leaf : frontier) {
        const Coord o = leaf->origin();
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              const Coord d(dx, dy, dz);
              const Coord n = o + Coord(dx * 8, dy * 8, dz * 8);
              // Beyond the lattice everything is outside (w_at is 0 off the mesh's box).
              if (!lattice_.isInside(n) || acc.probeConstLeaf(n)) continue;
              if (disagrees(*leaf, d, acc.getValue(n))) grow.push_back(n);
            }
      }
      std::sort(grow.begin(), grow.end());
      grow.erase(std::unique(grow.begin(), grow.end()), grow.end());
      frontier.clear();
      for (const Coord& c : grow) frontier.push_back(acc.touchLeaf(c));
      fill_leaves(frontier, false, 0.85, 0.95);
    }
  }

  FloatGrid& grid_;
  const WindingNumber& wn_;
  const MeshToSdfParams& params_;
  const float bg_;
  const FloatGrid& enclosed_;
  const openvdb::CoordBBox mesh_box_;
  Coord lo_, n_;
  openvdb::CoordBBox lattice_;                      // index box of the classified blocks
  std::unordered_set<Coord, CoordHash> near_open_;  // leaf origins
  size_t queries_ = 0;
};

/// How far from the mesh (voxels) the zero crossing of the signs is a cap, and how far off a
/// triangle its sides are probed.
constexpr double kCapVoxels = 0.75;

/// Which way triangle (a, b, c) (index space) faces across the zero crossing of @p signs: +1
/// when its winding's normal points to the outside, −1 to the inside, 0 when signs do not
/// differ a little way off its two sides at any point probed (every voxel over it).
int crossing_side(const BoxSampled& sign, const openvdb::Vec3d& a, const openvdb::Vec3d& b,
                  const openvdb::Vec3d& c) {
  openvdb::Vec3d n = (b - a).cross(c - a);
  const double len = n.length();
  if (!(len > 1e-12)) return 0;
  n *= kCapVoxels / len;
  const int m = 1 + int(std::max({(b - a).length(), (c - b).length(), (a - c).length()}));
  for (int j = 0; j <= m; ++j)
    for (int k = 0; j + k <= m; ++k) {
      const openvdb::Vec3d q = a + (b - a) * (double(j) / m) + (c - a) * (double(k) / m);
      const bool front_in = sign.index(q + n) < 0, back_in = sign.index(q - n) < 0;
      if (front_in != back_in) return front_in ? -1 : 1;
    }
  return 0;
}

/// Which of the mesh's triangles (index space) the zero crossing of @p signs runs along, and
/// which way each faces (crossing_side; a triangle of no area is kept, as 2). The others (a
/// scan's sheets inside the solid it wraps, flaps outside) would bring distances to ~0 inside
/// the solid or out of it.
std::vector<int8_t> crossing_triangles(const FloatGrid& signs, const IndexSpaceMesh& mesh) {
  std::vector<int8_t> on(mesh.triangles.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, on.size(), 256), [&](const auto& range) {
    const BoxSampled sign(signs);
    for (size_t i = range.begin(); i < range.end(); ++i) {
      const auto& t = mesh.triangles[i];
      const openvdb::Vec3d a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
      on[i] = int8_t((b - a).cross(c - a).length() > 1e-12 ? crossing_side(sign, a, b, c) : 2);
    }
  });
  return on;
}

/// The unsigned distance to triangles @p faces of @p points (index space of @p xform) within
/// @p band voxels.
FloatGrid::Ptr unsigned_distances(const std::vector<openvdb::Vec3s>& points,
                                  const std::vector<openvdb::Vec3I>& faces,
                                  const openvdb::math::Transform& xform, double band) {
  std::vector<Vec3> at(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    at[i] = Vec3(points[i].x(), points[i].y(), points[i].z());
  return triangle_band(at, faces, xform.copy(), band, /*with_nearest=*/false).distance;
}

/// ... to @p polygons: a quad is its two triangles across the diagonal from corner 0, as
/// meshToVolume takes it.
FloatGrid::Ptr unsigned_distances(const std::vector<openvdb::Vec3s>& points,
                                  const std::vector<openvdb::Vec4I>& polygons,
                                  const openvdb::math::Transform& xform, double band) {
  std::vector<openvdb::Vec3I> faces;
  faces.reserve(polygons.size());
  for (const auto& q : polygons) {
    faces.emplace_back(q[0], q[1], q[2]);
    if (q[3] != openvdb::util::INVALID_IDX) faces.emplace_back(q[0], q[2], q[3]);
  }
  return unsigned_distances(points, faces, xform, band);
}

/// Distances to @p polygons (index space) within the bands, signed by @p signs.
FloatGrid::Ptr signed_distances(const FloatGrid& signs, const std::vector<openvdb::Vec3s>& points,
                                const std::vector<openvdb::Vec4I>& polygons, float ex, float in) {
  FloatGrid::Ptr grid = unsigned_distances(points, polygons, signs.transform(), std::max(ex, in));
  const float h = float(signs.voxelSize()[0]), out_w = ex * h, in_w = in * h;
  // Every value takes its sign from @p signs; a scanline flood fill (signedFloodFill) would
  // trust each node's corner voxel to speak for the empty space beside it. Inside stays
  // negative where a triangle passes through a voxel centre (distance 0).
  const float least = 1e-3f * h;
  std::vector<LeafT*> leaves;
  grid->tree().getNodes(leaves);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 16), [&](const auto& range) {
    auto acc = signs.getConstAccessor();
    for (size_t i = range.begin(); i < range.end(); ++i)
      for (auto it = leaves[i]->beginValueAll(); it; ++it) {
        const bool inside = acc.getValue(it.getCoord()) < 0;
        const float d = inside ? -std::max(*it, least) : *it;
        const bool beyond = !it.isValueOn() || d > out_w || d < -in_w;
        it.setValue(beyond ? (inside ? -in_w : out_w) : d);
        if (beyond) it.setValueOff();
      }
  });
  grid->tree().root().setBackground(out_w, /*updateChildNodes=*/false);
  auto acc = signs.getConstAccessor();
  for (auto it = grid->tree().beginValueAll(); it; ++it)
    if (it.isTileValue()) it.setValue(acc.getValue(it.getCoord()) < 0 ? -in_w : out_w);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::tools::pruneLevelSet(grid->tree());
  return grid;
}

/// The leaves (origins) of @p signs with a sign change between face neighbours that @p grid
/// has no active values on both sides of. volumeToMesh meshes only those: one without would be
/// a hole in a part.
std::vector<Coord> missing_crossings(const FloatGrid& signs, const FloatGrid& grid) {
  std::vector<const LeafT*> leaves;
  signs.tree().getNodes(leaves);
  std::vector<char> missing(leaves.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 16), [&](const auto& range) {
    auto s = signs.getConstAccessor();
    auto g = grid.getConstAccessor();
    for (size_t i = range.begin(); i < range.end(); ++i)
      for (auto it = leaves[i]->cbeginValueAll(); it && !missing[i]; ++it) {
        const Coord c = it.getCoord();
        const bool in = *it < 0;
        for (int axis = 0; axis < 3; ++axis) {
          Coord n = c;
          n[axis] += 1;
          if ((s.getValue(n) < 0) != in && !(g.isValueOn(c) && g.isValueOn(n))) missing[i] = 1;
        }
      }
  });
  std::vector<Coord> out;
  for (size_t i = 0; i < leaves.size(); ++i)
    if (missing[i]) out.push_back(leaves[i]->origin());
  return out;
}

/// @p grid with the distances to the quads of @p points near @p leaves (and their neighbours)
/// where those are nearer: the crossing's own remesh fills in where the triangles left a
/// crossing without distances, at the cost of those few leaves instead of the whole remesh.
/// Returns the quads it took.
std::vector<openvdb::Vec4I> fill_from_remesh(FloatGrid& grid, const FloatGrid& signs,
                                             const std::vector<Coord>& leaves,
                                             const std::vector<openvdb::Vec3s>& points,
                                             const std::vector<openvdb::Vec4I>& quads, float ex,
                                             float in) {
  const int side = int(LeafT::DIM);
  std::unordered_set<uint64_t> near;
  auto key = [](const Coord& c) {
    return (uint64_t(uint32_t(c.x()) & 0x1fffff) << 42) |
           (uint64_t(uint32_t(c.y()) & 0x1fffff) << 21) | uint64_t(uint32_t(c.z()) & 0x1fffff);
  };
  for (const Coord& o : leaves)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          near.insert(key(o.offsetBy(dx * side, dy * side, dz * side)));
  std::vector<openvdb::Vec4I> selected;
  for (const auto& q : quads) {
    const Coord c = Coord::floor(points[q[0]]) & ~(side - 1);
    if (near.count(key(c))) selected.push_back(q);
  }
  if (selected.empty()) return selected;
  const FloatGrid::Ptr patch = signed_distances(signs, points, selected, ex, in);
  auto acc = grid.getAccessor();
  for (auto it = patch->tree().cbeginValueOn(); it; ++it) {
    const Coord c = it.getCoord();
    if (!acc.isValueOn(c) || std::abs(*it) < std::abs(acc.getValue(c))) acc.setValueOn(c, *it);
  }
  return selected;
}

/// The surface a level set's distances were taken to (mesh_to_sdf's @p surface): @p world's
/// triangles marked by @p on (crossing_triangles; none when empty) and @p quads of @p points
/// (index space), each wound outward by @p signs (a quad that faces neither way as
/// volumeToMesh wound it).
TriangleMesh outward_surface(const FloatGrid& signs, const TriangleMesh& world,
                             const std::vector<int8_t>& on,
                             const std::vector<openvdb::Vec3s>& points,
                             const std::vector<openvdb::Vec4I>& quads) {
  TriangleMesh out;
  out.vertices = world.vertices;
  for (size_t i = 0; i < on.size(); ++i) {
    auto t = world.triangles[i];
    if (on[i] == -1) std::swap(t[1], t[2]);
    if (on[i] == 1 || on[i] == -1) out.triangles.push_back(t);
  }
  std::vector<uint32_t> index(points.size(), openvdb::util::INVALID_IDX);
  for (const auto& q : quads)
    for (int c = 0; c < 4; ++c)
      if (index[q[c]] == openvdb::util::INVALID_IDX) {
        index[q[c]] = uint32_t(out.vertices.size());
        const openvdb::Vec3d w = signs.transform().indexToWorld(points[q[c]]);
        out.vertices.emplace_back(w.x(), w.y(), w.z());
      }
  std::vector<int8_t> side(quads.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, quads.size(), 1024), [&](const auto& range) {
    const BoxSampled sign(signs);
    for (size_t i = range.begin(); i < range.end(); ++i) {
      const openvdb::Vec3d a = points[quads[i][0]], b = points[quads[i][1]],
                           c = points[quads[i][2]], d = points[quads[i][3]];
      int s = crossing_side(sign, a, b, c);
      if (s == 0) s = crossing_side(sign, a, c, d);
      side[i] = int8_t(s);
    }
  });
  // (A face of no area would give meshToVolume distances of no meaning: dropped.)
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    const Vec3 &p = out.vertices[a], &q = out.vertices[b], &r = out.vertices[c];
    const double l = std::max({norm(q - p), norm(r - q), norm(p - r)});
    if (norm(cross(q - p, r - p)) > 1e-6 * l * l) out.triangles.push_back({a, b, c});
  };
  for (size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    const uint32_t a = index[q[0]], b = index[q[1]], c = index[q[2]], d = index[q[3]];
    if (side[i] < 0) {
      add(a, c, b);
      add(a, d, c);
    } else {
      add(a, b, c);
      add(a, c, d);
    }
  }
  return out;
}

/// True distances (ex voxels outside, in voxels inside) around the zero crossing of
/// @p signs, keeping its signs. levelSetRebuild re-derives inside by a flood fill of its own
/// remesh: one gap in that remesh and the whole inside comes back outside (the merged bunny
/// scans did: a one-voxel shell). Copied signs keep a flaw where it is.
///
/// The distances are to the mesh's own triangles along the crossing (@p mesh, index space)
/// and to its caps: the pieces of the crossing's remesh farther than kCapVoxels from the mesh
/// by @p near_mesh (a narrow band whose magnitude is the distance to the mesh). Remeshing all
/// of the crossing gave ~20× the mesh's primitives to redistance (a 28k-triangle scan: 627k
/// quads, 6 of its 20 s). Where leaving triangles out leaves a crossing without distances (a
/// wall thinner than the probes), the remesh's quads near those leaves fill in (a range scan:
/// 150 leaves, a third of its level-set time saved); the whole remesh is the last resort.
/// The result is united with @p near_mesh, what the mesh encloses (taken: it is left empty).
///
/// With @p surface given, also the surface the distances were taken to (outward_surface;
/// @p world is @p mesh in world space).
FloatGrid::Ptr redistance_keeping_signs(const FloatGrid& signs, FloatGrid& near_mesh,
                                        const IndexSpaceMesh& mesh, const TriangleMesh& world,
                                        float ex, float in, std::string& redistanced_to,
                                        TriangleMesh* surface) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(signs, points, quads, 0.0);
  const double h = signs.voxelSize()[0];
  std::vector<char> off_mesh(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 4096), [&](const auto& range) {
    const BoxSampled distance(near_mesh);
    for (size_t i = range.begin(); i < range.end(); ++i) {
      off_mesh[i] = std::abs(distance.world(points[i])) > kCapVoxels * h;
      // volumeToMesh gives world-space points; meshToVolume takes index-space ones.
      points[i] = openvdb::Vec3s(signs.transform().worldToIndex(points[i]));
    }
  });
  const std::vector<int8_t> on_crossing = crossing_triangles(signs, mesh);
  std::vector<openvdb::Vec3s> all_points = mesh.points;
  std::vector<openvdb::Vec4I> caps, cap_quads;  // (indices into all_points, into points)
  std::vector<uint32_t> index(points.size(), openvdb::util::INVALID_IDX);
  for (const auto& q : quads) {
    if (!(off_mesh[q[0]] || off_mesh[q[1]] || off_mesh[q[2]] || off_mesh[q[3]])) continue;
    openvdb::Vec4I p;
    for (int c = 0; c < 4; ++c) {
      if (index[q[c]] == openvdb::util::INVALID_IDX) {
        index[q[c]] = uint32_t(all_points.size());
        all_points.push_back(points[q[c]]);
      }
      p[c] = index[q[c]];
    }
    caps.push_back(p);
    cap_quads.push_back(q);
  }
  // (The quads' surfaces are made only for the distances the result keeps.)
  auto keep_surface = [&](const std::vector<int8_t>& on, const std::vector<openvdb::Vec4I>& qs) {
    if (surface) *surface = outward_surface(signs, world, on, points, qs);
  };
  auto with_triangles = [&](bool all) {
    std::vector<openvdb::Vec4I> polygons = caps;
    for (size_t i = 0; i < mesh.triangles.size(); ++i)
      if (all || on_crossing[i]) {
        const auto& t = mesh.triangles[i];
        polygons.emplace_back(t[0], t[1], t[2], openvdb::util::INVALID_IDX);
      }
    return polygons;
  };
  const bool all_on = std::all_of(on_crossing.begin(), on_crossing.end(), [](char c) { return c; });
  // United with what the mesh encloses; a candidate that can still be rejected takes a copy.
  auto united = [&](FloatGrid::Ptr g, bool candidate = false) {
    openvdb::tools::csgUnion(*g, candidate ? *near_mesh.deepCopy() : near_mesh);
    return g;
  };
  FloatGrid::Ptr grid = signed_distances(signs, all_points, with_triangles(all_on), ex, in);
  redistanced_to = "triangles";
  const std::vector<Coord> missing =
      all_on ? std::vector<Coord>() : missing_crossings(signs, *grid);
  if (missing.empty()) {
    keep_surface(on_crossing, cap_quads);
    return united(grid);
  }
  // The union can still leave a crossing without distances (an open terrain's caps did):
  // then the whole remesh, as before.
  std::vector<openvdb::Vec4I> filled =
      fill_from_remesh(*grid, signs, missing, points, quads, ex, in);
  redistanced_to = "triangles + remesh";
  if (missing_crossings(signs, *grid).empty()) {
    grid = united(grid, /*candidate=*/true);
    if (missing_crossings(*grid, *grid).empty()) {
      // (A cap near a filled leaf is among both: once, or its edges would read as seams.)
      filled.insert(filled.end(), cap_quads.begin(), cap_quads.end());
      auto key = [](const openvdb::Vec4I& q) {
        return std::array<uint32_t, 4>{q[0], q[1], q[2], q[3]};
      };
      std::sort(filled.begin(), filled.end(),
                [&](const openvdb::Vec4I& a, const openvdb::Vec4I& b) { return key(a) < key(b); });
      filled.erase(std::unique(filled.begin(), filled.end(),
                               [&](const openvdb::Vec4I& a, const openvdb::Vec4I& b) {
                                 return key(a) == key(b);
                               }),
                   filled.end());
      keep_surface(on_crossing, filled);
      return grid;
    }
  }
  redistanced_to = "remesh";
  keep_surface({}, quads);
  return united(signed_distances(signs, points, quads, ex, in));
}

}  // namespace

SdfGrid mesh_to_sdf(const TriangleMesh& mesh, const MeshToSdfParams& params, MeshToSdfStats* stats,
                    TriangleMesh* surface, std::shared_ptr<const WindingNumber>* winding) {
  if (!(params.voxel_size > 0) || !std::isfinite(params.voxel_size))
    throw std::invalid_argument("voxel size must be positive");
  if (mesh.triangles.empty()) throw std::invalid_argument("mesh has no triangles");
  ensure_openvdb_initialized();
  const auto t0 = std::chrono::steady_clock::now();
  const double h = params.voxel_size;
  const float ex = float(std::max(2.0, params.exterior_band_voxels));
  const float in = float(std::max(3.0, params.interior_band_mm / h));
  auto xform = make_transform(h, bounds(mesh).center());

  MeshToSdfStats local;
  FloatGrid::Ptr grid;
  if (!params.winding_number_sign) {
    local.method = "meshToLevelSet";
    const IndexSpaceMesh im = to_index_space(mesh, *xform);
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(
        im.points, im.triangles);
    grid = openvdb::tools::meshToVolume<FloatGrid>(adapter, *xform, ex, in);
  } else {
    local.method = "winding-number";
    const TriangleMesh oriented = orient_consistently(weld_exact(mesh));
    const auto wn = std::make_shared<const WindingNumber>(oriented, 2.0, 8 * h);
    if (winding) *winding = wn;
    const IndexSpaceMesh im = to_index_space(oriented, *xform);
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(
        im.points, im.triangles);
    // Two voxels of unsigned distance are enough to place the zero crossing.
    FloatGrid::Ptr unsigned_band = unsigned_distances(im.points, im.triangles, *xform, 2.0);
    // Points every half leaf along the open edges mark where holes need capping.
    std::vector<Vec3> open_points;
    for (const auto& e : open_edges(oriented)) {
      const Vec3 a = oriented.vertices[e[0]], b = oriented.vertices[e[1]];
      const int n = 1 + int(norm(b - a) / (4 * h));
      for (int k = 0; k <= n; ++k) open_points.push_back(a + (b - a) * (double(k) / n));
    }
    // Whatever the surface encloses (flood fill from outside, as for closed meshes) is inside
    // too: that keeps cells walled off by single-sided internal faces, which cancel in w, and
    // spares the winding-number queries there. Where the surface leaks it encloses nothing.
    // Built once in the final bands: it also gives the redistancing its distance to the mesh
    // and is united with the result.
    FloatGrid::Ptr enclosed = openvdb::tools::meshToVolume<FloatGrid>(adapter, *xform, ex, in);
    openvdb::CoordBBox mesh_box;
    for (const auto& p : im.points) mesh_box.expand(Coord::round(p));
    local.winding_queries =
        WindingSigner(*unsigned_band, *wn, params, open_points, *enclosed, mesh_box).run();
    unsigned_band->setGridClass(openvdb::GRID_LEVEL_SET);
    const auto t1 = std::chrono::steady_clock::now();
    local.sign_seconds = std::chrono::duration<double>(t1 - t0).count();
    grid = redistance_keeping_signs(*unsigned_band, *enclosed, im, oriented, ex, in,
                                    local.redistanced_to, surface);
    local.rebuild_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  if (params.progress) params.progress(1.0);
  local.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = local;
  return wrap_grid(grid, ex * h, in * h);
}

}  // namespace vdbops
