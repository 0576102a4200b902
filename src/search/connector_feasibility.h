/// @file connector_feasibility.h
/// @brief f_connector of one cut (eq. 4): the cross-section of a part on a plane, sampled on the
/// distance field, split into 4-connected components; a site is feasible where the connector's
/// bounding spheres fit inside the solid on both sides and clear the part's other cuts; each
/// component takes the largest of the connector sizes with a feasible site and scores A_G / a_G,
/// a_G the area of its feasible sites' hull grown by that size's radius.
#pragma once

#include <algorithm>
#include <vector>

#include "bsp_tree.h"
#include "search_context.h"

namespace chopper {

struct ConnectorFeasibility {
  /// max(max_G A_G/a_G − T_c, 0), at least SearchParams::glued_penalty when a G of at most
  /// glue_area has no site; kInfeasible if a larger G has none; 0 for no section at all (the
  /// plane separates pieces that do not touch there)
  double value = kInfeasible;
  double area = 0;  ///< mm² of the cross-section
  int components = 0;
  std::vector<double> component_areas;  ///< A_G
  std::vector<vdbops::Vec3> spread;     ///< a few cross-section points (centroid ± extent)
};

/// Where a part's cross-section on a plane can be: the extent, along the plane frame's axes 1
/// and 2 (frame_on_normal), of the part's surface samples within a search voxel of the plane.
struct SectionExtent {
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  void add(double u, double v) {
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  bool empty() const { return u0 > u1; }
};

SectionExtent section_extent(const SearchContext& ctx, const Part& part,
                             const vdbops::Plane& plane);

/// Adds to @p e (in the plane's axes @p u, @p v) where the part's cut faces meet @p plane: each
/// face's line on the plane, clipped to the part's world box and its other faces. A section
/// can end on cut faces with no surface sample near it (a block inside a big solid model).
void add_cut_faces(SectionExtent& e, const Part& part, const vdbops::Plane& plane,
                   const vdbops::Vec3& u, const vdbops::Vec3& v);

/// With the section's extent known (the candidate pass finds it for every offset at once).
ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane, const SectionExtent& extent);
ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane);

}  // namespace chopper
