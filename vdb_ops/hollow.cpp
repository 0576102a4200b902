#include "hollow.h"

#include <atomic>
#include <cmath>
#include <stdexcept>

#include <openvdb/tools/Prune.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"

namespace vdbops {

double SolidCylinder::distance(const Vec3& p) const {
  const Vec3 d = p - centre;
  const double along = dot(d, axis);
  const double radial = norm(d - axis * along) - radius, axial = std::abs(along) - half_length;
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) +
         std::min(std::max(radial, axial), 0.0);
}

SdfGrid hollow(const SdfGrid& part, const HollowSpec& spec, double* removed_mm3) {
  const double h = part.voxel_size();
  if (part.interior_band() < spec.wall + 2 * h)
    throw std::invalid_argument("hollow: the interior band is thinner than the wall + 2 voxels");
  openvdb::FloatGrid::Ptr grid = vdb_grid(part).deepCopy();
  const float bg = grid->background();
  const double interior = part.interior_band();
  const auto& xf = grid->transform();
  // The cavity's bound from the cut faces and the kept cylinders (negative where they allow it).
  auto faces_and_keep = [&](const Vec3& p) {
    double c = -1e30;
    for (const HalfSpace& f : spec.faces) c = std::max(c, f.distance(p) + spec.cap);
    for (const SolidCylinder& k : spec.keep) c = std::max(c, -k.distance(p));
    return c;
  };
  auto world = [&](const openvdb::Coord& c) {
    const openvdb::Vec3d p = xf.indexToWorld(c);
    return Vec3(p.x(), p.y(), p.z());
  };
  // Deep inside, φ is a constant tile: the cavity's faces there come from the planes and
  // cylinders alone, which are 1-Lipschitz, so a block whose centre is farther from their zero
  // set than its half-diagonal (plus a voxel) has none.
  const double block_reach = 4 * std::sqrt(3.0) * h + h;
  touch_inside_blocks(
      *grid, [&](const Vec3& centre) { return std::abs(faces_and_keep(centre)) < block_reach; });
  std::vector<openvdb::FloatGrid::TreeType::LeafNodeType*> leaves;
  grid->tree().getNodes(leaves);
  std::atomic<size_t> emptied{0};  // voxels
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
    size_t n = 0;
    for (auto it = leaves[i]->beginValueAll(); it; ++it) {
      const double phi = band_value(it, interior);
      const double cavity = std::max(phi + spec.wall, faces_and_keep(world(it.getCoord())));
      n += phi < 0 && cavity < 0;
      set_band_value(it, std::max(phi, -cavity), bg, interior);
    }
    emptied += n;
  });
  size_t emptied_tiles = 0;
  // Inside tiles untouched above lie wholly in the cavity or wholly in the kept material.
  for (auto it = grid->tree().beginValueAll(); it; ++it) {
    if (!it.isTileValue() || *it > 0) continue;
    const openvdb::CoordBBox b = it.getBoundingBox();
    const openvdb::Vec3d c = xf.indexToWorld(0.5 * (b.min().asVec3d() + b.max().asVec3d()));
    if (faces_and_keep(Vec3(c.x(), c.y(), c.z())) < 0) {
      it.setValue(bg);
      emptied_tiles += b.volume();
    }
  }
  if (removed_mm3) *removed_mm3 = double(emptied + emptied_tiles) * h * h * h;
  openvdb::tools::pruneLevelSet(grid->tree());
  return wrap_grid(grid, part.exterior_band(), part.interior_band());
}

}  // namespace vdbops
