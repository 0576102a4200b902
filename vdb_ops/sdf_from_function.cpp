#include "sdf_from_function.h"

#include <stdexcept>

#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"

namespace vdbops {

SdfGrid sdf_from_function(const std::function<double(const Vec3&)>& f, const Box3& box,
                          double voxel_size, double band_voxels) {
  if (!(voxel_size > 0) || box.empty()) throw std::invalid_argument("bad box or voxel size");
  ensure_openvdb_initialized();
  const double h = voxel_size;
  auto xform = make_transform(h, box.lo);
  const float bg = float(band_voxels * h);
  auto grid = openvdb::FloatGrid::create(bg);
  grid->setTransform(xform);
  const openvdb::Vec3d ilo = xform->worldToIndex(openvdb::Vec3d(box.lo.x, box.lo.y, box.lo.z));
  const openvdb::Vec3d ihi = xform->worldToIndex(openvdb::Vec3d(box.hi.x, box.hi.y, box.hi.z));
  const openvdb::Coord lo = openvdb::Coord::floor(ilo) - openvdb::Coord(2);
  const openvdb::Coord hi = openvdb::Coord::ceil(ihi) + openvdb::Coord(2);
  // Fill leaf by leaf in parallel: each task owns whole x-slabs of leaves.
  const int x0 = lo.x() & ~7, x1 = hi.x();
  std::vector<int> slabs;
  for (int x = x0; x <= x1; x += 8) slabs.push_back(x);
  std::vector<openvdb::FloatGrid::Ptr> parts(slabs.size());
  tbb::parallel_for(size_t(0), slabs.size(), [&](size_t s) {
    auto part = openvdb::FloatGrid::create(bg);
    auto acc = part->getAccessor();
    for (int x = slabs[s]; x < slabs[s] + 8 && x <= x1; ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const openvdb::Coord c(x, y, z);
          const openvdb::Vec3d p = xform->indexToWorld(c);
          const double v = f(Vec3(p.x(), p.y(), p.z()));
          // Interior away from the band is left to signedFloodFill.
          if (std::abs(v) < bg) acc.setValue(c, float(v));
        }
    parts[s] = part;
  });
  for (auto& p : parts) grid->tree().merge(p->tree());
  openvdb::tools::pruneInactive(grid->tree());
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto rebuilt =
      openvdb::tools::levelSetRebuild(*grid, 0.0f, float(band_voxels), float(band_voxels));
  return wrap_grid(rebuilt, band_voxels * h, band_voxels * h);
}

}  // namespace vdbops
