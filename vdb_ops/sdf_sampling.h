/// @file sdf_sampling.h
/// @brief What the search reads off the search grid: interior voxel centres, surface samples
/// with normals and areas, and point queries on the distance field (value, ray runs, ambient
/// occlusion). All positions world mm.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "sdf_grid.h"

namespace vdbops {

struct Vec3f {
  float x = 0, y = 0, z = 0;
  Vec3f() = default;
  Vec3f(float a, float b, float c) : x(a), y(b), z(c) {}
  explicit Vec3f(const Vec3& v) : x(float(v.x)), y(float(v.y)), z(float(v.z)) {}
  Vec3 d() const { return {x, y, z}; }
};

struct SurfaceSamples {
  std::vector<Vec3f> points;   ///< on the zero level set
  std::vector<Vec3f> normals;  ///< outward unit normals
  std::vector<float> areas;    ///< mm² each; sums to the level set's area
};

struct SolidSamples {
  std::vector<Vec3f> interior;      ///< centres of voxels with φ < 0
  std::vector<float> interior_phi;  ///< φ at each interior centre (mm, < 0)
  double voxel_volume = 0;          ///< mm³ per interior sample
  SurfaceSamples surface;
};

/// Interior voxel centres (tiles expanded) and one surface sample per voxel whose centre is
/// within half a voxel of the surface, projected onto it along the gradient.
SolidSamples sample_solid(const SdfGrid& sdf);

/// A copy of @p sdf at voxel size @p h (mm) whose interior is filled with distances (a grid for
/// fit tests and the search), built through the surface so it stays a clean level set. Distances
/// reach @p interior_band mm inside; deeper, the interior is tiles at −interior_band (the
/// exact distances of a large interior are most of the cost).
SdfGrid resample_filled(const SdfGrid& sdf, double h,
                        double interior_band = std::numeric_limits<double>::infinity());

/// Distance travelled from @p p along unit @p dir while inside the solid, up to @p max_dist.
double inside_run(const SdfGrid& sdf, const Vec3& p, const Vec3& dir, double max_dist);

/// Ambient occlusion in [0, 1] (1 = fully occluded) per surface sample: the fraction of
/// @p rays cosine-distributed hemisphere rays that hit the solid within @p max_dist.
std::vector<float> ambient_occlusion(const SdfGrid& sdf, const SurfaceSamples& surface, int rays,
                                     double max_dist);

}  // namespace vdbops
