#include "clip_by_planes.h"

#include <functional>

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/Prune.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"
#include "mesh_topology.h"

namespace vdbops {

using openvdb::Coord;
using openvdb::FloatGrid;

namespace {

/// The tree level whose tiles span @p dim voxels (FloatTree: 8³ at level 1, 128³ at 2).
openvdb::Index tile_level(int dim) {
  return dim <= 8 ? 1 : dim <= 128 ? 2 : 3;
}

}  // namespace

SdfGrid clip_by_planes(const SdfGrid& model, const std::vector<HalfSpace>& keep) {
  FloatGrid::Ptr grid = vdb_grid(model).deepCopy();
  if (keep.empty()) return wrap_grid(grid, model.exterior_band(), model.interior_band());
  const auto& xf = grid->transform();
  const float bg = grid->background();
  const double h = model.voxel_size();
  auto cut = [&](const Vec3& p) {
    double f = -1e30;
    for (const HalfSpace& hs : keep) f = std::max(f, hs.distance(p));
    return f;
  };
  auto world = [&](const Coord& c) {
    const openvdb::Vec3d p = xf.indexToWorld(c);
    return Vec3(p.x(), p.y(), p.z());
  };
  // 1. Voxelise the inside blocks that a cut face passes through (or comes within the band of).
  const double interior = model.interior_band();
  const double reach = std::max(double(bg), interior) + 8 * h;  // band + a block diagonal
  touch_inside_blocks(*grid, [&](const Vec3& centre) {
    bool near = false;
    for (const HalfSpace& hs : keep) near |= std::abs(hs.distance(centre)) < reach;
    return near && cut(centre) <= reach;
  });
  // 2. Inside tiles: beyond a cut they become outside; across a cut they are split into
  // blocks, each decided the same way, and the blocks that straddle a face become leaves.
  std::vector<openvdb::CoordBBox> tiles;
  for (auto it = grid->tree().cbeginValueOff(); it; ++it)
    if (it.isTileValue() && *it < 0) tiles.push_back(it.getBoundingBox());
  auto acc = grid->getAccessor();
  std::function<void(const openvdb::CoordBBox&)> settle = [&](const openvdb::CoordBBox& b) {
    // Outside the kept region when all 8 corners are beyond one cut (half-spaces are convex);
    // inside it when all are inside every one.
    bool inside = true;
    for (const HalfSpace& hs : keep) {
      int beyond = 0;
      for (int k = 0; k < 8; ++k) {
        const Coord c(k & 1 ? b.max().x() : b.min().x(), k & 2 ? b.max().y() : b.min().y(),
                      k & 4 ? b.max().z() : b.min().z());
        beyond += hs.distance(world(c)) > 0;
      }
      if (beyond == 8) {
        acc.addTile(tile_level(b.dim().x()), b.min(), bg, false);
        return;
      }
      inside &= beyond == 0;
    }
    if (inside) return;
    // Across a cut, and not wholly beyond any single one: a wedge between two cuts can miss
    // the kept region without one cut separating it, so it is decided block by block (an
    // inside tile left there would be a solid without a surface, which the next edit that
    // touches it would open).
    const int d = b.dim().x();
    if (d <= 8) {
      acc.touchLeaf(b.min());
      return;
    }
    const int child = d > 128 ? 128 : 8;
    for (int x = b.min().x(); x <= b.max().x(); x += child)
      for (int y = b.min().y(); y <= b.max().y(); y += child)
        for (int z = b.min().z(); z <= b.max().z(); z += child)
          settle(openvdb::CoordBBox::createCube(Coord(x, y, z), child));
  };
  for (const openvdb::CoordBBox& b : tiles) settle(b);
  // 3. Every leaf voxel: max with the half-spaces, clamped to the bands.
  std::vector<FloatGrid::TreeType::LeafNodeType*> leaves;
  grid->tree().getNodes(leaves);
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
    for (auto it = leaves[i]->beginValueAll(); it; ++it)
      set_band_value(it, std::max(band_value(it, interior), cut(world(it.getCoord()))), bg,
                     interior);
  });
  openvdb::tools::pruneLevelSet(grid->tree());
  return wrap_grid(grid, model.exterior_band(), model.interior_band());
}

size_t snap_to_planes(TriangleMesh& mesh, const SdfGrid& model, const std::vector<HalfSpace>& keep,
                      double tolerance) {
  const auto& grid = vdb_grid(model);
  openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> phi(grid);
  const std::vector<Vec3> original = mesh.vertices;
  std::vector<char> snapped(mesh.vertices.size(), 0);
  // A marching-cubes vertex lies on a lattice edge with one end inside every half-space.
  const double rim_overshoot = 1.001 * model.voxel_size();
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    Vec3& v = mesh.vertices[i];
    // On the model's surface only vertices beyond a cut move (marching cubes can put a rim vertex
    // up to a voxel outside, where the surface grazes the plane; it would stand proud of the
    // face, e.g. lift a part off the bed); inside, every vertex near a cut face. Anything farther
    // beyond is a connector grown out of the face (a peg), whose shape is its own; there the
    // model grid may not even reach (a part rebuilt around its cell).
    const bool surface = phi.wsSample(openvdb::Vec3d(v.x, v.y, v.z)) > -tolerance;
    for (const HalfSpace& hs : keep) {
      const double f = hs.plane.signed_distance(v), beyond = hs.distance(v);
      if (surface ? beyond > 0 && beyond <= rim_overshoot : std::abs(f) < tolerance) {
        v -= hs.plane.normal * f;
        snapped[i] = 1;
      }
    }
  }
  // A snap that flattens a triangle (three corners onto one line) is undone, so the mesh gains
  // no degenerate faces, and so is one that lands on another vertex (two sheets of a thin wedge
  // between nearly parallel planes): welded, they would join four faces at an edge. Those few
  // vertices stay within the tolerance of their plane.
  const double eps = 1e-10 * tolerance * tolerance;
  auto undo = [&](uint32_t k) {
    if (!snapped[k]) return false;
    mesh.vertices[k] = original[k];
    snapped[k] = 0;
    return true;
  };
  for (int round = 0; round < 4; ++round) {
    bool changed = false;
    for (const auto& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      if (norm(cross(b - a, c - a)) > eps) continue;
      for (uint32_t k : t) changed |= undo(k);
    }
    const std::vector<uint32_t> same = weld_map(mesh);
    for (uint32_t i = 0; i < same.size(); ++i)
      if (same[i] != i && (snapped[i] || snapped[same[i]])) {
        changed |= undo(i);
        changed |= undo(same[i]);
      }
    if (!changed) break;
  }
  size_t moved = 0;
  for (char s : snapped) moved += s;
  return moved;
}

}  // namespace vdbops
