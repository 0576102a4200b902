/// @file connector_feasibility.h
/// @brief f_connector of one cut (eq. 4): the cross-section of a part on a plane, sampled on the
/// distance field, split into 4-connected components; a site is feasible where the connector's
/// bounding spheres fit inside the solid on both sides and clear the part's other cuts; each
/// component takes the largest of the connector sizes with a feasible site and scores A_G / a_G,
/// a_G the area of its feasible sites' hull grown by that size's radius.
#pragma once

#include <vector>

#include "bsp_tree.h"
#include "search_context.h"

namespace chopper {

struct ConnectorFeasibility {
  double value = kInfeasible;  ///< max(max_G A_G/a_G − T_c, 0), kInfeasible if a G has no site
  double area = 0;             ///< mm² of the cross-section
  int components = 0;
  std::vector<double> component_areas;  ///< A_G
  std::vector<vdbops::Vec3> spread;     ///< a few cross-section points (centroid ± extent)
};

ConnectorFeasibility connector_feasibility(const SearchContext& ctx, const Part& part,
                                           const vdbops::Plane& plane);

}  // namespace chopper
