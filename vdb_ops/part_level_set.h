/// @file part_level_set.h
/// @brief The model's level set around one part, at that part's own voxel, rebuilt from the
/// input triangles near it: the fine grid of the output stage costs the memory and time of one
/// part, not of the whole model, and may be finer than a model-wide grid could afford.
///
/// Signs: within two model voxels of the surface, from the closest triangle's angle-weighted
/// pseudonormal (Bærentzen & Aanæs 2005), exact for a closed, manifold, consistently oriented
/// mesh; farther out, from the model-wide level set, which is right there and also classifies
/// the insides of self-intersecting shells. Meshes that are not closed and oriented (open scans,
/// non-manifold assemblies) have no pseudonormal sign: create() refuses them; their parts are
/// rebuilt instead from the surface their winding-number level set's distances were taken to
/// (create_for_surface: the input's triangles along the crossing and the caps over holes, each
/// wound outward), signed the same way where that surface is a consistently wound sheet and
/// by the input's winding number along its rims and seams and beside other sheets.
#pragma once

#include <memory>
#include <vector>

#include "mesh_topology.h"
#include "sdf_grid.h"
#include "triangle_mesh.h"
#include "winding_number.h"

namespace vdbops {

class PartLevelSets {
 public:
  /// Can parts of a mesh with this topology (analyze_topology of the input) be rebuilt?
  static bool signable(const MeshTopology& topology) {
    return topology.closed_manifold_oriented() && topology.signed_volume != 0;
  }
  /// @param model  the model-wide level set of @p mesh (any voxel size)
  /// @return nullptr when @p mesh, welded, is not closed, manifold, consistently oriented and
  ///         free of degenerate faces
  static std::unique_ptr<PartLevelSets> create(const TriangleMesh& mesh, SdfGrid model);
  /// @param surface  faces wound outward, sharing vertices where they meet (mesh_to_sdf's
  ///                 surface); @param model  the level set made with it
  /// @param input    the mesh that level set was made from: where the surface has no side
  ///                 (rims, seams, overlapping sheets) its winding number signs the part's
  ///                 voxels near the surface, at their own resolution
  /// @return nullptr for an empty surface or grid
  /// @param winding  the input's winding number as mesh_to_sdf made it (null: made here)
  static std::unique_ptr<PartLevelSets> create_for_surface(
      TriangleMesh surface, SdfGrid model, const TriangleMesh& input,
      std::shared_ptr<const WindingNumber> winding = nullptr);
  ~PartLevelSets();

  /// The model's level set at voxel @p h over the box of the convex cell @p keep (clipped to
  /// the model's box), with 3 voxels of band outside and max(3 voxels, @p interior_band_mm)
  /// inside; not yet clipped by the cell's planes (clip_by_planes does that). Empty when the
  /// cell misses the model's box.
  ///
  /// With @p exact given, only the voxels inside those boxes come from the triangles; the
  /// others are @p coarse (a level set of the same model, any voxel; null: the model-wide grid)
  /// sampled trilinearly. A part that needs a fine voxel for one detail (a tongue's groove
  /// walls) pays for the triangles' distances there only.
  SdfGrid around(const std::vector<HalfSpace>& keep, double h, double interior_band_mm,
                 const std::vector<Box3>& exact = {}, const SdfGrid* coarse = nullptr) const;

  /// The box of the convex cell @p keep within the model's box grown by @p grow on every side
  /// (empty when they do not meet).
  Box3 cell_box(const std::vector<HalfSpace>& keep, double grow = 0) const;

 private:
  struct Impl;
  explicit PartLevelSets(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdbops
