/// @file bsp_tree.h
/// @brief A partial partition during the search: leaves (parts as index sets into the search
/// grid's samples) and the cuts made so far. Parts are shared between trees of the beam, so
/// extending a tree copies pointers, not samples.
#pragma once

#include <memory>
#include <vector>

#include "obb.h"
#include "objectives.h"
#include "vdb_ops/geometry.h"

namespace chopper {

struct Part {
  int id = 0;
  std::vector<vdbops::HalfSpace> bounds;  ///< the cuts that bound it
  std::vector<uint32_t> interior;         ///< indices into SolidSamples::interior
  std::vector<uint32_t> surface;  ///< indices into SolidSamples::surface (model surface only)
  /// The interior samples within two search voxels of the model surface or a cut face: the
  /// only ones that can be extreme in any direction (the sample beyond is not in the part).
  std::vector<uint32_t> rim;
  double volume = 0;      ///< mm³
  OrientedBox obb;        ///< the box of the frame with the smallest Θ
  OrientedBox world_box;  ///< the box in the model's frame
  double theta = 1;       ///< printer volumes to tile its box
  bool fits = false;
  double last_seam = 0;  ///< ε of the cut that made it (ε̂ of eq. 8)
};

struct Cut {
  int parent = 0, negative_child = 0, positive_child = 0;  ///< part ids; negative: n·x − d ≤ 0
  vdbops::Plane plane;
  double seam = 0;       ///< ε(C), eq. 7
  double connector = 0;  ///< max over its components of max(A/a − T_c, 0), eq. 4
  double structure = 0;  ///< mean structural load over the cross-section (eq. 5's summand)
  double area = 0;       ///< cross-section area, mm²
  int components = 0;
  std::vector<vdbops::Vec3> spread;  ///< cross-section centroid ± extent (for f_symmetry)
};

struct BspTree {
  std::vector<std::shared_ptr<const Part>> leaves;
  std::vector<Cut> cuts;
  int next_id = 1;
  ObjectiveTerms terms;
  double score = 0;
  bool grid = false;        ///< made by grid_partitions (grid_partition.h), not by the beam
  bool guillotine = false;  ///< made by guillotine_partitions (guillotine_partition.h)

  bool at_goal() const {
    for (const auto& p : leaves)
      if (!p->fits) return false;
    return true;
  }
  /// The cuts above part @p part_id, nearest first (indices into cuts). Several cuts can lie
  /// on one plane (a grid partition cuts every column at the same height): a part's face on
  /// that plane belongs to the one above it.
  std::vector<int> cuts_above(int part_id) const {
    std::vector<int> out;
    for (int id = part_id;;) {
      int made = -1;
      for (size_t k = 0; k < cuts.size() && made < 0; ++k)
        if (cuts[k].negative_child == id || cuts[k].positive_child == id) made = int(k);
      if (made < 0) return out;
      out.push_back(made);
      id = cuts[made].parent;
    }
  }
  /// The cut above part @p part_id on @p plane, −1 if none.
  int cut_above(int part_id, const vdbops::Plane& plane) const {
    for (int k : cuts_above(part_id))
      if (cuts[k].plane == plane) return k;
    return -1;
  }
};

}  // namespace chopper
