/// @file cut_evaluation.h
/// @brief Candidate cuts of one part (Section 3.1), evaluated in batches: for each normal one
/// pass over the part's samples gives every offset's volume split, side boxes (in three frames),
/// seam cost and fragility; connector feasibility, the expensive term, is evaluated lazily in
/// ascending order of the cheap lower bound, which gives the same selection as evaluating all.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "bsp_tree.h"
#include "connector_feasibility.h"
#include "search_context.h"

namespace chopper {

struct CutCandidate {
  size_t index = 0;  ///< position in its part's part_cuts list
  int normal_index = 0, offset_index = 0;
  vdbops::Plane plane;
  PartSummary below, above;  ///< below: n·x − d ≤ 0
  double seam = 0;           ///< ε of the new cut
  double structure = 0;      ///< mean structural load on the new cut (0 without FEM)
  bool fragile = false;
  std::optional<SectionExtent> section;  ///< found by part_cuts (plane_candidate leaves it)
  ObjectiveTerms terms;                  ///< of the extended tree (connector filled in lazily)
  double lower_bound = 0;                ///< score without the connector term
  double score = 0;
  bool evaluated = false;
  std::shared_ptr<const ConnectorFeasibility> feasibility;  ///< once evaluated
};

/// The connector feasibility of a part's candidates, by CutCandidate::index. It depends on the
/// part and the plane alone, so the trees of a beam that cut the same part share it.
using FeasibilityMemo = std::vector<std::shared_ptr<const ConnectorFeasibility>>;

/// The fragility rays of every surface sample along the candidate normals, for
/// SearchContext::fragility_rays.
std::shared_ptr<const FragilityRays> cast_fragility_rays(const SearchContext& ctx);

/// Every plane through @p part from the candidate normals (plus the part's OBB axes): what
/// depends on the part alone (volumes, boxes, seam, fragility), no terms yet.
std::vector<CutCandidate> part_cuts(const SearchContext& ctx, const Part& part);

/// @p candidates of @p part with the cheap terms (and lower bounds) of the trees they would
/// make from @p tree.
std::vector<CutCandidate> with_tree_terms(const SearchContext& ctx, const BspTree& tree,
                                          const Part& part, std::vector<CutCandidate> candidates);

/// part_cuts with the terms of @p tree.
std::vector<CutCandidate> enumerate_cuts(const SearchContext& ctx, const BspTree& tree,
                                         const Part& part);

/// The b best mutually different candidates (RMS plane distance over the part above the
/// diversity threshold), connector term evaluated lazily. Deterministic. @p memo (sized to the
/// part's candidate list) supplies feasibilities found before and keeps the new ones;
/// @p connector_evaluations counts the new ones.
std::vector<CutCandidate> select_cuts(const SearchContext& ctx, const BspTree& tree,
                                      const Part& part, std::vector<CutCandidate> candidates,
                                      size_t* connector_evaluations = nullptr,
                                      FeasibilityMemo* memo = nullptr);

/// Does @p plane leave interior samples of @p part on both sides?
bool plane_splits(const SearchContext& ctx, const Part& part, const vdbops::Plane& plane);

/// A cut on a given plane (a user's fixed cut): its seam and structural terms, never fragile.
CutCandidate plane_candidate(const SearchContext& ctx, const Part& part,
                             const vdbops::Plane& plane);

/// The tree with @p part replaced by its two halves along the candidate's plane (its
/// feasibility reused when select_cuts found it).
BspTree apply_cut(const SearchContext& ctx, const BspTree& tree, const Part& part,
                  const CutCandidate& cut);

/// How far beyond its samples a part's surface may reach: a voxel beyond the outermost interior
/// centre (the next centre is outside), a quarter voxel beyond a surface sample (it lies on the
/// search grid's surface, near the fine one). Surface samples also see features thinner than a
/// search voxel, which have no interior centre at all.
constexpr double kInteriorReach = 1.0, kSurfaceReach = 0.25;  // search voxels

/// A leaf part from sample subsets: volume, Θ and the fit test from the best of its minimum OBB,
/// the world frame and @p extra_frames (the parent's box, the frame on the cut normal: the
/// frames the candidate's estimate used).
std::shared_ptr<Part> make_part(const SearchContext& ctx, int id,
                                std::vector<vdbops::HalfSpace> bounds,
                                std::vector<uint32_t> interior, std::vector<uint32_t> surface,
                                const std::vector<Frame>& extra_frames);

}  // namespace chopper
