/// @file search_context.h
/// @brief What every step of the search reads: the search grid with its samples, the seam
/// penalty per surface sample, and the parameters.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "fem/voxel_fem.h"
#include "fragility_rays.h"
#include "objectives.h"
#include "src/input/printer.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

/// The room one connector needs: its bounding radius in the cut plane and its reach into
/// either side (pocket, clearance and walls included).
struct ConnectorRoom {
  double footprint = 0, reach = 0;  ///< mm
};

struct SearchParams {
  PrinterBox printer;
  bool rotate = true;
  double plane_spacing = 5.0;  ///< mm between candidate offsets
  int beam_width = 4;
  double diversity = 0.1;  ///< × printer diagonal: RMS plane distance for "different"
  Weights weights;
  /// The connectors a cross-section may take, largest first: a component too thin for one
  /// takes the next (as the placement does); infeasible only when even the last has no room.
  std::vector<ConnectorRoom> connector_sizes{{5.0, 10.0}};
  double connector_tc = 10.0;  ///< T_c of eq. 4
  /// A cross-section component this small (mm²) with no room for a connector is glued, not a
  /// reason to drop the tree: its cut scores glued_penalty (f_connector) instead of
  /// kInfeasible. Slivers like it are where a plane grazes a bump; the placement leaves them
  /// bare and the assembly guide says to glue them.
  double glue_area = 50.0;
  double glued_penalty = 0.5;   ///< as a section whose connectors cover 1/(T_c + 0.5) of it
  double fragility_tn = 0.95;   ///< T_n of Section 3.2.3
  double fragility_tau = 15.0;  ///< mm, τ (1.5 × connector diameter)
  /// Θ counted as the paper does (the best of each part's own frames: its minimum OBB, the
  /// world's, its parent's, its cut's), or in the model's frame only: rounded up per axis
  /// there, 1 for a part that fits in any frame. With each part free to turn its own printer
  /// grid, a model of many printer boxes is cut into pieces whose grids drift out of step —
  /// every balanced cut rounds both halves up, so the beam shaves printer-thick slivers (a
  /// 1,000 mm bust for a 250 mm printer: over 300 parts). One frame for every part keeps the
  /// cuts on a common grid of printer boxes whose offsets the search still chooses. The
  /// pipeline uses it above kModelFrameThetaLimit printer boxes.
  bool theta_in_model_frame = false;
  /// The model is known to fit whole (its mesh's own box fits the printer): the root is at goal.
  /// The samples' box can overshoot the surface by up to a search voxel, and a sphere a hair
  /// smaller than the printer would be cut in two.
  bool whole_fits = false;
  int max_steps = 400;        ///< safety stop for degenerate inputs
  int max_parts = 0;          ///< trees with more leaves are dropped (0 = no limit)
  bool bound_by_grid = true;  ///< stop growing trees that cannot beat the best grid tree
  /// The guillotine partitions (guillotine_partition.h) are made for a start of more printer
  /// volumes than this: their dynamic programme takes seconds on a fine lattice, and below
  /// the independent search's threshold the beam and the grid leave it little to gain.
  double guillotine_theta = 32;
  bool stop_at_deadline = false;  ///< stop when past_deadline() (stop_request.h): --time-limit
  std::function<void(double)> progress;
  /// A few words beside the bar: the independent search's parts done and estimated.
  std::function<void(const std::string&)> progress_note;
};

/// Models whose box takes more printer boxes than this count Θ in the model's frame.
constexpr double kModelFrameThetaLimit = 32;

struct SearchContext {
  const vdbops::SdfGrid& grid;  ///< search grid, interior filled
  const vdbops::SolidSamples& samples;
  std::vector<float> seam_penalty;  ///< per surface sample; < 0 where seams are preferred
  double d0 = 1;                    ///< diagonal of the model's OBB (eq. 7)
  double theta0 = 1;                ///< Θ of the whole model
  SearchParams params;
  std::optional<vdbops::Plane> symmetry;  ///< the model's mirror plane, if it has one
  /// Stress per interior sample (empty without FEM) and the weights of eq. 5 that turn a plane's
  /// tension and shear into a unitless load: 1 / (strength × the model's 95th-percentile load).
  std::vector<fem::Stress> stress;
  double alpha_tension = 0, alpha_shear = 0;
  /// The fragility rays along the candidate normals (cast_fragility_rays); without them each
  /// candidate pass casts its own, with the same result.
  std::shared_ptr<const FragilityRays> fragility_rays;
};

/// Eq. 5's integrand at one interior sample for a plane of normal @p n.
double structural_load(const SearchContext& ctx, uint32_t sample, const vdbops::Vec3& n);

}  // namespace chopper
