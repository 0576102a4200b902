/// @file symmetry.h
/// @brief Reflective symmetry (Section 3.2.4): the model's dominant mirror plane, and f_symmetry
/// of a tree's cuts (eq. 9).
#pragma once

#include <optional>
#include <vector>

#include "vdb_ops/geometry.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct SymmetryPlane {
  vdbops::Plane plane;
  double score = 0;  ///< fraction of reflected surface samples that land on the surface
};

/// Tries @p directions planes through the centre of mass; a reflected surface sample "lands"
/// when |φ| there is below 1.5 voxels. The best plane is kept when at least @p accept of the
/// samples land (the paper's Hausdorff test, made robust to the band-limited distance field).
std::optional<SymmetryPlane> detect_symmetry(const vdbops::SdfGrid& grid,
                                             const vdbops::SolidSamples& samples,
                                             int directions = 500, size_t max_samples = 10000,
                                             double accept = 0.85);

/// A cut as f_symmetry sees it: its plane and a few points spread over its cross-section.
struct CutPoints {
  std::vector<vdbops::Vec3> points;
};

/// Eq. 9: RMS over the cuts' points p of min_q |p − reflect(q)|, divided by @p d0.
double objective_symmetry(const std::vector<CutPoints>& cuts, const vdbops::Plane& mirror,
                          double d0);

/// Eq. 9 for a tree's cuts plus one more, as the search scores its candidates: the tree's
/// points are matched to each other once (pairs of them, quadratic in the cuts: on a 900 mm
/// sculpture, ~30 cuts, matching them anew for every candidate took nine tenths of the run),
/// each candidate then matches only its own points.
class MirrorMatch {
 public:
  MirrorMatch(const std::vector<CutPoints>& cuts, const vdbops::Plane& mirror, double d0);
  /// objective_symmetry of the cuts and one more with points @p extra.
  double with(const std::vector<vdbops::Vec3>& extra) const;

 private:
  std::vector<vdbops::Vec3> points_, reflected_;
  std::vector<double> nearest_;  ///< per point: distance to the nearest reflected point
  vdbops::Plane mirror_;
  double d0_;
};

}  // namespace chopper
