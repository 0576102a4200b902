/// @file detail/openvdb_grid.h
/// @brief What SdfGrid holds; included only by vdb_ops/*.cpp.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include "../sdf_grid.h"

namespace vdbops {

/// Every value of a grid over a box (x-major), with the index map of its uniform transform.
struct DenseValues {
  openvdb::Coord origin;  // index coordinate of values[0]
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> values;
  openvdb::Vec3d translation, inv_scale;  // index = (world − translation) · inv_scale
};

struct SdfGrid::Impl {
  openvdb::FloatGrid::Ptr grid;
  double exterior_band = 0;                  // mm
  double interior_band = 0;                  // mm
  std::shared_ptr<const DenseValues> dense;  // with_dense_copy; null for most grids
};

/// OpenVDB's trilinear samples of a FloatGrid for one thread, with the accessor its GridSampler
/// keeps a reference to (a sampler built over a temporary accessor dangles).
class BoxSampled {
 public:
  explicit BoxSampled(const openvdb::FloatGrid& grid)
      : acc_(grid.getConstAccessor()), sampler_(acc_, grid.transform()) {}
  BoxSampled(const BoxSampled&) = delete;
  BoxSampled& operator=(const BoxSampled&) = delete;
  float world(const openvdb::Vec3d& p) const { return sampler_.wsSample(p); }
  float index(const openvdb::Vec3d& p) const { return sampler_.isSample(p); }

 private:
  openvdb::FloatGrid::ConstAccessor acc_;
  openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>
      sampler_;
};

/// Trilinear samples for one thread: from the grid's dense copy where the 8 voxels lie in it,
/// with OpenVDB's BoxSampler arithmetic (so the same doubles), else through an accessor. A copy
/// builds its own accessor (the sampler keeps a reference to it).
class PointSampler {
 public:
  explicit PointSampler(const SdfGrid::Impl& impl) : impl_(&impl), sampler_(*impl.grid) {}
  PointSampler(const PointSampler& o) : PointSampler(*o.impl_) {}
  PointSampler& operator=(const PointSampler&) = delete;

  double operator()(const Vec3& p) const {
    double v;
    if (impl_->dense && dense_sample(*impl_->dense, p, v)) return v;
    return sampler_.world(openvdb::Vec3d(p.x, p.y, p.z));
  }

  /// The sample at @p p from @p d; false where its 8 voxels are not all in the copy.
  static bool dense_sample(const DenseValues& d, const Vec3& p, double& out) {
    const double x = (p.x - d.translation.x()) * d.inv_scale.x(),
                 y = (p.y - d.translation.y()) * d.inv_scale.y(),
                 z = (p.z - d.translation.z()) * d.inv_scale.z();
    const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    // (Also false for NaN.)
    if (!(fx >= d.origin.x() && fx + 1 < d.origin.x() + d.nx && fy >= d.origin.y() &&
          fy + 1 < d.origin.y() + d.ny && fz >= d.origin.z() && fz + 1 < d.origin.z() + d.nz))
      return false;
    const int i = int(fx), j = int(fy), k = int(fz);
    const size_t sy = size_t(d.nz), sx = size_t(d.ny) * d.nz;
    const float* v = d.values.data() + size_t(i - d.origin.x()) * sx +
                     size_t(j - d.origin.y()) * sy + size_t(k - d.origin.z());
    // As BoxSampler::trilinearInterpolation: float values, double weights.
    auto lerp = [](float a, float b, double w) { return float(a + float((b - a) * w)); };
    const double u = x - i, t = y - j, w = z - k;
    out = lerp(lerp(lerp(v[0], v[1], w), lerp(v[sy], v[sy + 1], w), t),
               lerp(lerp(v[sx], v[sx + 1], w), lerp(v[sx + sy], v[sx + sy + 1], w), t), u);
    return true;
  }

 private:
  const SdfGrid::Impl* impl_;
  BoxSampled sampler_;
};

/// Wrap a finished level set; the bands are read from the grid's background and its most
/// negative active value.
SdfGrid wrap_grid(openvdb::FloatGrid::Ptr grid, double exterior_band_mm, double interior_band_mm);

inline const openvdb::FloatGrid& vdb_grid(const SdfGrid& sdf) {
  return *sdf.impl().grid;
}

/// A uniform transform with voxel size @p h whose index origin sits at @p origin (world), so
/// that models far from the world origin keep full float precision in index space.
openvdb::math::Transform::Ptr make_transform(double h, const Vec3& origin);

/// Turns into leaves the inside tiles under every 8³ block of the box of the grid's active voxels
/// and inside tiles whose centre
/// (world) @p near accepts: an edit is about to put a zero crossing there, and volumeToMesh only
/// sees crossings inside leaves.
void touch_inside_blocks(openvdb::FloatGrid& grid, const std::function<bool(const Vec3&)>& near);

/// The distance a voxel stands for: inactive inside voxels (and tiles) are at least the interior
/// band @p interior deep, whatever value they hold (OpenVDB keeps −background there).
template <typename Iter>
double band_value(const Iter& it, double interior) {
  return it.isValueOn() || *it > 0 ? double(*it) : -interior;
}

/// Store @p v clamped to the bands: active inside (−interior, background), else an inactive
/// ±background.
template <typename Iter>
void set_band_value(Iter& it, double v, float background, double interior) {
  if (v >= background) {
    it.setValue(background);
    it.setValueOff();
  } else if (v <= -interior) {
    it.setValue(-background);
    it.setValueOff();
  } else {
    it.setValue(float(v));
    it.setValueOn();
  }
}

/// Registers OpenVDB's grid types once; cheap to call repeatedly.
void ensure_openvdb_initialized();

}  // namespace vdbops
