/// @file mesh_to_sdf.h
/// @brief Triangle soup → narrow-band signed distance level set, robust to broken input.
///
/// Closed meshes (every edge has two faces) go straight through OpenVDB's meshToVolume, whose
/// inside/outside does not depend on face orientation. Anything else gets its sign from the
/// generalised winding number: an unsigned distance band is signed per voxel by |w| ≥ 0.5,
/// regions away from the surface are classified per 8³ block from a lattice of winding-number
/// samples (so holes wider than the band close along w = 0.5 instead of leaking), and the
/// result is rebuilt into a clean level set with the requested bands.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "sdf_grid.h"
#include "triangle_mesh.h"
#include "winding_number.h"

namespace vdbops {

struct MeshToSdfParams {
  double voxel_size = 1.0;           ///< mm
  double exterior_band_voxels = 3;   ///< distance kept outside, voxel units
  double interior_band_mm = 0;       ///< distance kept inside (at least 3 voxels), mm
  bool winding_number_sign = false;  ///< true for meshes that are not closed
  /// Called with the fraction done (0..1) during the long phases; may be empty.
  std::function<void(double)> progress;
};

struct MeshToSdfStats {
  std::string method;  ///< "meshToLevelSet" or "winding-number"
  size_t winding_queries = 0;
  double seconds = 0;          ///< total
  double sign_seconds = 0;     ///< unsigned band + winding-number signing
  double rebuild_seconds = 0;  ///< redistancing into the final bands
  /// What the winding-number path redistanced to: "triangles" (the mesh's along the crossing,
  /// and caps), "triangles + remesh" (and the crossing's remesh where those left a crossing
  /// without distances) or "remesh" (the crossing's remesh everywhere: the fallback).
  std::string redistanced_to;
};

/// @param surface  when given, on the winding-number path: the surface the distances were
///                 taken to (the triangles along the crossing and the caps, as redistanced_to
///                 says), every face wound outward — what PartLevelSets::create_for_surface
///                 rebuilds parts from. Left empty on the meshToLevelSet path.
/// @param winding  when given, on the winding-number path: the winding number the signs came
///                 from (the mesh oriented and split as create_for_surface needs it), so that
///                 it is built once.
/// @throws std::invalid_argument for a non-positive voxel size or an empty mesh.
SdfGrid mesh_to_sdf(const TriangleMesh& mesh, const MeshToSdfParams& params,
                    MeshToSdfStats* stats = nullptr, TriangleMesh* surface = nullptr,
                    std::shared_ptr<const WindingNumber>* winding = nullptr);

}  // namespace vdbops
