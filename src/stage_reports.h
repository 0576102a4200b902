/// @file stage_reports.h
/// @brief What each stage adds to report.json: one function per stage result, so the stages
/// themselves return plain values and know nothing of the report.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "src/connectors/connector_placement.h"
#include "src/input/grid_plan.h"
#include "src/input/level_set_stage.h"
#include "src/input/load_stage.h"
#include "src/kit/kit_viewer.h"
#include "src/kit/report.h"
#include "src/parts/part_stage.h"
#include "src/run_options.h"
#include "src/run_settings.h"
#include "src/search/search_grid_stage.h"
#include "src/search/search_stage.h"
#include "src/search/symmetry.h"
#include "src/structure/structure_stage.h"
#include "src/structure/verify_fem_stage.h"

namespace chopper {

/// The input and the settings that name it (also all that `--info` reports).
void record_input(RunReport& report, const RunOptions& options, const LoadedModel& model);
void record_settings(RunReport& report, const RunOptions& options, const RunSettings& settings);
void record_grids(RunReport& report, const GridPlan& plan, const ModelLevelSet& level_set);
void record_surface(RunReport& report, const SurfaceRefinement& surface);
void record_search_grid(RunReport& report, const SearchGrid& grid, const SearchContext& ctx,
                        const vdbops::Box3& model_box, const PrinterBox& printer);
void record_guidance(RunReport& report, const RunOptions& options, const GuidanceCounts& counts);
void record_symmetry(RunReport& report, const std::optional<SymmetryPlane>& symmetry);
void record_structure(RunReport& report, const RunOptions& options,
                      const StructureAnalysis& analysis);
void record_root(RunReport& report, const BspTree& root, const PrinterBox& printer, bool rotate);
void record_search(RunReport& report, const SearchOutcome& outcome, const SearchContext& ctx);
void record_cut_stress(RunReport& report, const CutStresses& stress);
void record_fem_check(RunReport& report, const FemVerification& check);
void record_viewer(RunReport& report, const ViewerFiles& viewer);
/// The connectors and interfaces of every cut; a warning per interface left without one.
/// @param number  part id → part number
std::vector<std::string> record_connectors(RunReport& report, const ConnectorPlan& plan,
                                           const ConnectorSpec& spec,
                                           const MaterialPreset& material,
                                           const std::map<int, int>& number);

}  // namespace chopper
