/// @file search_context.h
/// @brief What every step of the search reads: the search grid with its samples, the seam
/// penalty per surface sample, and the parameters.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "fem/voxel_fem.h"
#include "objectives.h"
#include "src/printer.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct SearchParams {
  PrinterBox printer;
  bool rotate = true;
  double plane_spacing = 5.0;     ///< mm between candidate offsets
  int beam_width = 4;
  double diversity = 0.1;         ///< × printer diagonal: RMS plane distance for "different"
  Weights weights;
  double connector_radius = 5.0;  ///< mm, the connector's bounding radius (+ clearance)
  double connector_depth = 10.0;  ///< mm each side of the cut
  double connector_tc = 10.0;     ///< T_c of eq. 4
  double fragility_tn = 0.95;     ///< T_n of Section 3.2.3
  double fragility_tau = 15.0;    ///< mm, τ (1.5 × connector diameter)
  /// Θ as the paper counts it (printer boxes tiling the part's OBB, rounded up per axis), or
  /// unrounded (fractional_tiling). Rounded, Θ of a part many printers long grows under every
  /// balanced cut (both halves round up) while a printer-sized sliver adds just 1: on a model
  /// of over kRoundedThetaLimit printer boxes the beam shaved slivers off it one at a time (a
  /// 1,000 mm bust for a 250 mm printer: over 300 parts). The pipeline turns rounding off there.
  bool rounded_theta = true;
  int max_steps = 400;            ///< safety stop for degenerate inputs
  int max_parts = 0;              ///< trees with more leaves are dropped (0 = no limit)
  bool stop_at_deadline = false;  ///< stop when past_deadline() (stop_request.h): --time-limit
  std::function<void(double)> progress;
};

/// Models whose box takes more printer boxes than this are searched with unrounded Θ.
constexpr double kRoundedThetaLimit = 32;

struct SearchContext {
  const vdbops::SdfGrid& grid;            ///< search grid, interior filled
  const vdbops::SolidSamples& samples;
  std::vector<float> seam_penalty;        ///< per surface sample; < 0 where seams are preferred
  double d0 = 1;                          ///< diagonal of the model's OBB (eq. 7)
  double theta0 = 1;                      ///< Θ of the whole model
  SearchParams params;
  std::optional<vdbops::Plane> symmetry;  ///< the model's mirror plane, if it has one
  /// Stress per interior sample (empty without FEM) and the weights of eq. 5 that turn a plane's
  /// tension and shear into a unitless load: 1 / (strength × the model's 95th-percentile load).
  std::vector<fem::Stress> stress;
  double alpha_tension = 0, alpha_shear = 0;
};

/// Eq. 5's integrand at one interior sample for a plane of normal @p n.
double structural_load(const SearchContext& ctx, uint32_t sample, const vdbops::Vec3& n);

}  // namespace chopper
