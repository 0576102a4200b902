#include "sdf_grid.h"

#include <mutex>

#include <openvdb/tools/LevelSetMeasure.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "detail/openvdb_grid.h"

namespace vdbops {

void ensure_openvdb_initialized() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

void touch_inside_blocks(openvdb::FloatGrid& grid, const std::function<bool(const Vec3&)>& near) {
  // Inside tiles can reach beyond the band (a part rebuilt around its cell can be all inside
  // at one end), so the blocks to visit span the inside tiles too.
  openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  for (auto it = grid.tree().cbeginValueOff(); it; ++it)
    if (it.isTileValue() && *it < 0) box.expand(it.getBoundingBox());
  auto acc = grid.getAccessor();
  for (int x = box.min().x() & ~7; x <= box.max().x(); x += 8)
    for (int y = box.min().y() & ~7; y <= box.max().y(); y += 8)
      for (int z = box.min().z() & ~7; z <= box.max().z(); z += 8) {
        const openvdb::Coord o(x, y, z);
        if (acc.probeConstLeaf(o) || !(acc.getValue(o) < 0)) continue;
        const openvdb::Vec3d c = grid.transform().indexToWorld(o.offsetBy(4, 4, 4));
        if (near(Vec3(c.x(), c.y(), c.z()))) acc.touchLeaf(o);
      }
}

openvdb::math::Transform::Ptr make_transform(double h, const Vec3& origin) {
  auto xform = openvdb::math::Transform::createLinearTransform(h);
  // Snap the origin to the voxel lattice so grids of the same voxel size line up, offset by an
  // odd fraction of a voxel so that faces at round coordinates (CAD, generated models) do not
  // pass exactly through voxel centres, where their sign would be a coin toss.
  const openvdb::Vec3d offset(0.1273 * h, 0.2719 * h, 0.3141 * h);
  xform->postTranslate(openvdb::Vec3d(std::floor(origin.x / h) * h, std::floor(origin.y / h) * h,
                                      std::floor(origin.z / h) * h) +
                       offset);
  return xform;
}

SdfGrid wrap_grid(openvdb::FloatGrid::Ptr grid, double exterior_band_mm, double interior_band_mm) {
  auto impl = std::make_shared<SdfGrid::Impl>();
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  impl->grid = std::move(grid);
  impl->exterior_band = exterior_band_mm;
  impl->interior_band = interior_band_mm;
  return SdfGrid(std::move(impl));
}

SdfGrid::SdfGrid() = default;
SdfGrid::SdfGrid(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

bool SdfGrid::empty() const {
  if (!impl_) return true;
  if (impl_->grid->activeVoxelCount() > 0) return false;
  // No band, but possibly inside tiles: a part's grid around a cell deep inside the model.
  for (auto it = impl_->grid->tree().cbeginValueOff(); it; ++it)
    if (*it < 0) return false;
  return true;
}
double SdfGrid::voxel_size() const {
  return impl_ ? impl_->grid->voxelSize()[0] : 0.0;
}
double SdfGrid::exterior_band() const {
  return impl_ ? impl_->exterior_band : 0.0;
}
double SdfGrid::interior_band() const {
  return impl_ ? impl_->interior_band : 0.0;
}
size_t SdfGrid::active_voxels() const {
  return impl_ ? impl_->grid->activeVoxelCount() : 0;
}
size_t SdfGrid::memory_bytes() const {
  if (!impl_) return 0;
  return impl_->grid->memUsage() + (impl_->dense ? impl_->dense->values.size() * sizeof(float) : 0);
}

Box3 SdfGrid::active_bounds() const {
  Box3 box;
  if (empty()) return box;
  const openvdb::CoordBBox ib = impl_->grid->evalActiveVoxelBoundingBox();
  const openvdb::BBoxd wb = impl_->grid->transform().indexToWorld(ib);
  box.add(Vec3(wb.min().x(), wb.min().y(), wb.min().z()));
  box.add(Vec3(wb.max().x(), wb.max().y(), wb.max().z()));
  return box;
}

double SdfGrid::volume() const {
  return empty() ? 0.0 : openvdb::tools::levelSetVolume(*impl_->grid, true);
}
double SdfGrid::area() const {
  return empty() ? 0.0 : openvdb::tools::levelSetArea(*impl_->grid, true);
}

double SdfGrid::sample(const Vec3& world) const {
  if (!impl_) return 0.0;
  double v;
  if (impl_->dense && PointSampler::dense_sample(*impl_->dense, world, v)) return v;
  // One query: no accessor (registering one with the tree costs more than the query).
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*impl_->grid);
  return sampler.wsSample(openvdb::Vec3d(world.x, world.y, world.z));
}

std::vector<double> SdfGrid::sample(const std::vector<Vec3>& world) const {
  std::vector<double> out(world.size(), 0.0);
  if (!impl_) return out;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, world.size(), 1024), [&](const auto& r) {
    const PointSampler phi(*impl_);
    for (size_t i = r.begin(); i < r.end(); ++i) out[i] = phi(world[i]);
  });
  return out;
}

SdfGrid with_dense_copy(const SdfGrid& sdf, size_t max_voxels) {
  if (sdf.empty()) return sdf;
  const openvdb::FloatGrid& grid = vdb_grid(sdf);
  const auto map = grid.transform().constMap<openvdb::math::UniformScaleTranslateMap>();
  if (!map) return sdf;
  // Beyond the band and the inside tiles every value is the background: the box holds the rest,
  // and one voxel more, so a query whose 8 voxels leave it sees only background beyond.
  openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  for (auto it = grid.tree().cbeginValueOff(); it; ++it)
    if (*it != grid.background()) box.expand(it.getBoundingBox());
  box.expand(1);
  const openvdb::Coord dim = box.dim();
  if (double(dim.x()) * dim.y() * dim.z() > double(max_voxels)) return sdf;
  auto dense = std::make_shared<DenseValues>();
  dense->origin = box.min();
  dense->nx = dim.x();
  dense->ny = dim.y();
  dense->nz = dim.z();
  dense->translation = map->getTranslation();
  dense->inv_scale = map->getInvScale();
  dense->values.resize(size_t(dim.x()) * dim.y() * dim.z());
  tbb::parallel_for(0, dim.x(), [&](int i) {
    auto acc = grid.getConstAccessor();
    float* row = dense->values.data() + size_t(i) * dim.y() * dim.z();
    for (int j = 0; j < dim.y(); ++j)
      for (int k = 0; k < dim.z(); ++k) *row++ = acc.getValue(box.min().offsetBy(i, j, k));
  });
  auto impl = std::make_shared<SdfGrid::Impl>(sdf.impl());
  impl->dense = std::move(dense);
  return SdfGrid(std::move(impl));
}

size_t estimate_active_voxels(double area_mm2, double voxel_mm, double band_voxels_total) {
  if (voxel_mm <= 0) return SIZE_MAX;
  const double n = area_mm2 / (voxel_mm * voxel_mm) * band_voxels_total;
  return n >= double(SIZE_MAX) ? SIZE_MAX : static_cast<size_t>(n);
}

}  // namespace vdbops
