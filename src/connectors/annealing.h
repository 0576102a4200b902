/// @file annealing.h
/// @brief Connector placement by simulated annealing (Section 3.3, eq. 10): choose a subset of
/// candidate sites that covers every cross-section component, with connectors spread about r_C
/// apart and no two interfering; coverage counts up to a component's area and each connector
/// costs AnnealParams::connector_cost, so none is kept that covers nothing new. Pure: sites in,
/// chosen indices out; seeded and deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "vdb_ops/geometry.h"

namespace chopper {

struct AnnealSite {
  vdbops::Vec3 position;  ///< on its cut plane
  vdbops::Vec3 a, b;      ///< the segment the connector occupies (pocket bottom to pocket bottom)
  double radius = 0;      ///< half the clearance two connectors' axes need (pocket + wall / 2)
  int component = 0;
};

struct AnnealProblem {
  std::vector<AnnealSite> sites;
  std::vector<double> component_area;   ///< C_i, mm²
  std::vector<double> coverage_radius;  ///< r_C per component, mm
};

struct AnnealParams {
  int init_iterations = 15000;  ///< at zero temperature
  int iterations = 300000;      ///< with linear cooling
  uint64_t seed = 1;
  double w_interference = 1e10;  ///< w_I
  double epsilon = 1e-5;         ///< ε
  /// Added per chosen connector: with coverage counted up to each component's area, no
  /// connector is kept that does not add coverage (fewer pockets to print and clean).
  double connector_cost = 0.01;
};

struct AnnealResult {
  std::vector<int> chosen;  ///< indices into sites, ascending
  double energy = 0;
  int interfering_pairs = 0;
};

/// r_C of eq. 10: 20 × the connector radius, at most half the square root of the area.
double coverage_radius(double connector_radius, double component_area);

/// Eq. 10 for a given subset (the annealer's objective; exposed for tests).
double placement_energy(const AnnealProblem& problem, const std::vector<int>& chosen,
                        const AnnealParams& params = {});

AnnealResult anneal_connectors(const AnnealProblem& problem, const AnnealParams& params = {});

/// Do two connectors' volumes come closer than their clearances allow?
bool sites_interfere(const AnnealSite& x, const AnnealSite& y);

/// The annealer can end in a state where a component with sites has none chosen because each
/// of its sites interferes with a chosen one of another cut. This gives every such component a
/// site: one that interferes with nothing chosen, else one whose conflicting sites can go — each
/// dropped where its component keeps another connector, else moved to another site of its
/// component clear of the rest. Deterministic (sites in index order). @return the new chosen
/// set, ascending
std::vector<int> cover_bare_components(const AnnealProblem& problem, std::vector<int> chosen);

/// Shortest distance between segments [a0, a1] and [b0, b1].
double segment_distance(const vdbops::Vec3& a0, const vdbops::Vec3& a1, const vdbops::Vec3& b0,
                        const vdbops::Vec3& b1);

}  // namespace chopper
