/// @file fragility_rays.h
/// @brief The rays of the fragility test (eq. 6), cast once per search: for each surface sample
/// and each candidate normal n within T_n of the sample's own (|n·n_s| > T_n), how far the solid
/// runs from the sample along −sign(n·n_s)·n, up to τ. A ray depends on the sample and the
/// normal alone, and the candidate pass of every part holding the sample asked for it again.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

/// How far the solid of @p grid runs from surface point @p p along unit @p dir, up to @p tau
/// (the first half voxel counted as solid: the sample sits on the surface).
double fragility_run(const vdbops::SdfGrid& grid, const vdbops::Vec3& p, const vdbops::Vec3& dir,
                     double tau);

class FragilityRays {
 public:
  FragilityRays(const vdbops::SdfGrid& grid, const vdbops::SurfaceSamples& surface,
                const std::vector<vdbops::Vec3>& normals, double tn, double tau);
  /// fragility_run of surface sample @p sample along normal @p normal (its index in the normals
  /// given), or nothing when that normal is not within T_n of the sample's.
  std::optional<double> run(uint32_t sample, int normal) const {
    for (uint32_t e = first_[sample]; e < first_[sample + 1]; ++e)
      if (normal_[e] == normal) return run_[e];
    return std::nullopt;
  }

 private:
  std::vector<uint32_t> first_;  // per sample, its first entry (CSR)
  std::vector<int> normal_;
  std::vector<double> run_;
};

}  // namespace chopper
