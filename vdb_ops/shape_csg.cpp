#include "shape_csg.h"

#include <algorithm>

#include <openvdb/tools/Prune.h>

#include "detail/openvdb_grid.h"

namespace vdbops {

namespace {

void apply_one(openvdb::FloatGrid& grid, const ShapeEdit& e) {
  const auto& xf = grid.transform();
  const float bg = grid.background();
  const double pad = bg;  // the band around the shape that must carry distances
  const openvdb::Vec3d lo =
      xf.worldToIndex(openvdb::Vec3d(e.box.lo.x - pad, e.box.lo.y - pad, e.box.lo.z - pad));
  const openvdb::Vec3d hi =
      xf.worldToIndex(openvdb::Vec3d(e.box.hi.x + pad, e.box.hi.y + pad, e.box.hi.z + pad));
  const openvdb::Coord c0 = openvdb::Coord::floor(lo), c1 = openvdb::Coord::ceil(hi);
  auto acc = grid.getAccessor();
  for (int x = c0.x(); x <= c1.x(); ++x)
    for (int y = c0.y(); y <= c1.y(); ++y)
      for (int z = c0.z(); z <= c1.z(); ++z) {
        const openvdb::Coord c(x, y, z);
        const openvdb::Vec3d p = xf.indexToWorld(c);
        const double s = e.sdf(Vec3(p.x(), p.y(), p.z()));
        const float old = acc.getValue(c);
        const float v = e.add ? std::min(old, float(s)) : std::max(old, float(-s));
        if (v == old) continue;
        // Every changed voxel stays active, clamped to the band: a shape whose function is not
        // a distance everywhere (a profile that ends abruptly) can step from inside to outside
        // between two voxels, and the mesher sees a sign change only where a voxel is active.
        acc.setValueOn(c, std::clamp(v, -bg, bg));
      }
}

}  // namespace

SdfGrid apply_shapes(const SdfGrid& sdf, const std::vector<ShapeEdit>& edits) {
  openvdb::FloatGrid::Ptr grid = vdb_grid(sdf).deepCopy();
  for (bool add : {true, false})
    for (const ShapeEdit& e : edits)
      if (e.add == add && !e.box.empty()) apply_one(*grid, e);
  openvdb::tools::pruneLevelSet(grid->tree());
  return wrap_grid(grid, sdf.exterior_band(), sdf.interior_band());
}

}  // namespace vdbops
