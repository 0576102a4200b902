/// @file objectives.h
/// @brief The objective terms of Section 3.2 and their weights. Every term is unitless; a term
/// that makes a tree infeasible is kInfeasible (large but finite, so a search with no feasible
/// cut still ranks its options).
#pragma once

#include <vector>

namespace chopper {

constexpr double kInfeasible = 1e6;

struct Weights {
  double part = 1.0;
  double util = 0.05;
  double connector = 1.0;
  double fragility = 1.0;
  double seam = 0.1;
  double symmetry = 0.25;
  double structure = 0.0;  ///< the FEM term (issue: voxel FEM); off until it lands
};

struct ObjectiveTerms {
  double part = 0, util = 0, connector = 0, fragility = 0, seam = 0, symmetry = 0, structure = 0;
  double total(const Weights& w) const {
    return w.part * part + w.util * util + w.connector * connector + w.fragility * fragility +
           w.seam * seam + w.symmetry * symmetry + w.structure * structure;
  }
};

struct PartSummary {
  double theta = 1;
  double volume = 0;
  double last_seam = 0;
};

/// f_part, eq. 2: Σ Θ(P) / Θ0.
double objective_part(const std::vector<PartSummary>& parts, double theta0);
/// f_util, eq. 3: max over parts of 1 − V_P / (Θ(P) V).
double objective_util(const std::vector<PartSummary>& parts, double printer_volume);
/// f_seam, eq. 8: (Σ ε(C) + Σ (Θ(P) − 1) ε̂(P)) / Θ0.
double objective_seam(const std::vector<double>& cut_seams, const std::vector<PartSummary>& parts,
                      double theta0);
/// f_connector, eq. 4, from each cut's value (already max(A/a − T_c, 0) or kInfeasible).
double objective_connector(const std::vector<double>& cut_values);

}  // namespace chopper
