/// @file part_stage.h
/// @brief Stage "parts": every leaf of the chosen tree on its fine grid — clipped by its cells'
/// planes, hollowed (--hollow), connectors grown and carved, labels sunk — remeshed closed and
/// manifold with exactly planar cut faces, checked, and placed on the printer's bed. Leaves are
/// independent and built in parallel.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "print_placement.h"
#include "src/connectors/connector.h"
#include "src/labels/label_placement.h"
#include "src/search/bsp_tree.h"
#include "vdb_ops/closest_point.h"
#include "vdb_ops/mesh_topology.h"
#include "vdb_ops/part_level_set.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/surface_sides.h"

namespace chopper {

struct PartSources {
  const vdbops::SdfGrid& model;             ///< the model-wide level set
  const vdbops::PartLevelSets* part_grids;  ///< null: every part is clipped from @p model
  double voxel = 0;                         ///< the output voxel
  bool voxel_given = false;                 ///< --voxel-size: no finer voxel for small parts
  double interior_band_mm = 0;              ///< of each part's own grid
  /// Where a part whose joint (a tongue or its groove) needs a finer voxel than it would get is
  /// rebuilt at that voxel: part_grids, or the input's own when part_grids is null (null: none).
  const vdbops::PartLevelSets* joint_grids = nullptr;
};

/// How the remeshed surface is refined (none of it when both are off).
struct SurfaceRefinement {
  /// The input's triangles: the outer surface is put onto them where they can be trusted.
  /// Null: the level set's surface stays.
  std::shared_ptr<const vdbops::TriangleIndex> input;
  /// Null for a closed, oriented input (all of it trusted, input_orientation). Else where the
  /// open input is trusted (vdbops::surface_sides): only there is it snapped to, and no
  /// corners, creases or coverage (a scan's noise would be all corners).
  std::shared_ptr<const vdbops::SurfaceTrust> trust;
  std::vector<vdbops::Vec3> input_corners;                 ///< vdbops::sharp_corners of the input
  std::vector<std::array<vdbops::Vec3, 2>> input_creases;  ///< vdbops::sharp_creases of the input
  double input_orientation = 1;                            ///< −1: the input winds inward
  /// The closed input welded and wound outward (null when open): a part's outer surface is
  /// first tried as its triangles clipped to the cell (vdbops::exact_outer_surface).
  std::shared_ptr<const vdbops::TriangleMesh> closed_input;
  double tolerance = 0;         ///< mm: snapping's refinement and the decimation; 0 = neither
  std::string why_not_snapped;  ///< when input is null
};

/// The refinement for an input mesh of this topology (mm) at @p tolerance (0: none);
/// @p level_set, the input's, tells where an open or broken input can be trusted.
SurfaceRefinement surface_refinement(const vdbops::TriangleMesh& input,
                                     const vdbops::MeshTopology& topology,
                                     const vdbops::SdfGrid& level_set, double tolerance);

/// What refinement did to one part.
struct SurfaceSteps {
  size_t meshed_triangles = 0;  ///< as marching cubes left them (0: not refined)
  size_t triangles = 0;         ///< written
  size_t split_edges = 0;       ///< by the snapping's refinement
  bool snapped = false;         ///< the outer surface lies on the input's
  bool clipped = false;         ///< it is the input's own triangles, clipped (then snapped too)
  std::string why_not_clipped;  ///< when the input is closed but clipping was not kept
};

struct PartRecipe {
  const std::vector<Connector>& connectors;
  ConnectorSpec spec;
  const std::vector<PartLabel>& labels;
  double label_depth = 0;  ///< 0 without labels
  double hollow_wall = 0;  ///< 0 = solid
  double adaptivity = 0.001;
  /// > 0: also a light copy of each part for the viewer: the clipped mesh itself, else the
  /// part's grid meshed at this adaptivity (pegs, pockets and labels included).
  double light_adaptivity = 0;
  PrinterBox printer;
  bool rotate = true;
  SurfaceRefinement surface;
};

struct BuiltPart {
  const Part* leaf = nullptr;
  vdbops::TriangleMesh mesh;       ///< model coordinates; empty: thinner than the voxel
  vdbops::TriangleMesh printable;  ///< on the bed
  vdbops::TriangleMesh light;      ///< model coordinates, PartRecipe::light_adaptivity
  vdbops::MeshTopology topo;
  Placement place;
  double hollowed_mm3 = 0, voxel = 0;
  bool unsnapped = false;  ///< cut faces left as meshed: snapping broke the topology
  SurfaceSteps surface;
  double trimmed_mm = 0;  ///< > 0: missed the printer by this much and was trimmed to fit
  size_t grid_bytes = 0;  ///< the level set it was built from (memory is bounded per part)
};

struct BuiltParts {
  std::vector<BuiltPart> parts;  ///< one per leaf, in the order given
  std::vector<std::string> warnings;
};

/// @param leaves  the parts, numbered by their position (messages use these numbers)
/// @param progress  fraction of the leaves done
/// @throws std::runtime_error when a part is not closed, manifold and outward-oriented
BuiltParts build_parts(const std::vector<std::shared_ptr<const Part>>& leaves,
                       const PartSources& sources, const PartRecipe& recipe,
                       const std::function<void(double)>& progress);

}  // namespace chopper
