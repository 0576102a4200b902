#include "stage_reports.h"

#include <cmath>
#include <cstdio>

#include "src/connectors/connector_shapes.h"
#include "src/connectors/joint_capacity.h"
#include "src/connectors/tongue.h"

namespace chopper {
namespace {

TreeTerms tree_terms(const BspTree& t, const SearchContext& ctx) {
  TreeTerms r;
  r.part = t.terms.part;
  r.util = t.terms.util;
  r.connector = t.terms.connector;
  r.fragility = t.terms.fragility;
  r.seam = t.terms.seam;
  r.symmetry = t.terms.symmetry;
  r.structure = t.terms.structure;
  r.total = t.terms.total(ctx.params.weights);
  r.parts = int(t.leaves.size());
  r.grid = t.grid;
  r.guillotine = t.guillotine;
  return r;
}

/// Printer-sized cells of a regular grid over the model's box that hold some of the solid: the
/// naive partition a user would otherwise cut by hand.
size_t occupied_cells(const vdbops::SolidSamples& samples, const vdbops::Box3& box,
                      const PrinterBox& printer) {
  std::vector<uint64_t> keys;
  keys.reserve(samples.interior.size());
  for (const auto& p : samples.interior) {
    const vdbops::Vec3 q = p.d() - box.lo;
    keys.push_back(fem::lattice_key(int(std::max(0.0, q.x / printer.size.x)),
                                    int(std::max(0.0, q.y / printer.size.y)),
                                    int(std::max(0.0, q.z / printer.size.z))));
  }
  std::sort(keys.begin(), keys.end());
  return size_t(std::unique(keys.begin(), keys.end()) - keys.begin());
}

}  // namespace

void record_input(RunReport& report, const RunOptions& opt, const LoadedModel& model) {
  report.version = CHOPPER_VERSION;
  report.printer = opt.printer.size;
  report.units = opt.units;
  report.scale = opt.scale;
  report.threads = opt.threads;
  report.input_path = opt.input;
  report.input_format = model.format;
  report.topology = model.file_topology;
  report.input_box = model.box;
  report.input_signed_volume = model.file_topology.signed_volume;
  report.closing = model.closing;
  report.repaired_faces = model.repaired_faces;
}

void record_settings(RunReport& report, const RunOptions& opt, const RunSettings& s) {
  report.voxel_size_auto = opt.voxel_size <= 0;
  report.hollow_wall_mm = opt.hollow_wall;
  report.material = s.material.name;
  report.connector_type = connector_type_name(s.connector.type);
  report.connector_radius_mm = s.connector.radius;
  report.connector_clearance_mm = s.connector.clearance;
  report.connector_depth_ratio = s.connector.depth_ratio;
  report.beam_width = s.search.beam_width;
  report.max_parts = opt.max_parts;
}

void record_surface(RunReport& report, const SurfaceRefinement& surface) {
  report.surface_tolerance = surface.tolerance;
  if (!surface.input) {
    report.surface_source = "the level set (" + surface.why_not_snapped + ")";
  } else if (!surface.trust) {
    report.surface_source =
        "the input's own triangles clipped to each part, cut faces triangulated from the "
        "input's outline, connectors and labels from the level set; a part that cannot be "
        "clipped (parts[].surface.why_not_clipped) snapped onto the input's triangles";
  } else {
    char share[64];
    std::snprintf(share, sizeof share, "%.1f %%",
                  100.0 * double(surface.trust->trusted) / double(surface.trust->side.size()));
    report.surface_source = "the input's triangles where the level set runs along them (" +
                            std::string(share) +
                            " of them; snapped), the level set elsewhere (the input is open or "
                            "broken: holes, inner sheets; cut faces, connectors and labels from "
                            "the level set)";
  }
}

void record_grids(RunReport& report, const GridPlan& plan, const ModelLevelSet& level_set) {
  report.voxel_size = plan.resolution.voxel_size;
  report.model_voxel_size = plan.model_voxel;
  report.part_grids = plan.part_grids;
  const vdbops::SdfGrid& sdf = level_set.sdf;
  report.sdf_method = level_set.method;
  report.exterior_band_mm = sdf.exterior_band();
  report.interior_band_mm = sdf.interior_band();
  report.active_voxels = sdf.active_voxels();
  report.model_volume_mm3 = sdf.volume();
  report.model_area_mm2 = sdf.area();
}

void record_search_grid(RunReport& report, const SearchGrid& grid, const SearchContext& ctx,
                        const vdbops::Box3& model_box, const PrinterBox& printer) {
  report.search_voxel_size = grid.voxel;
  report.theta_frame = ctx.params.theta_in_model_frame ? "model" : "part";
  report.occupied_grid_cells = occupied_cells(grid.samples, model_box, printer);
}

void record_guidance(RunReport& report, const RunOptions& opt, const GuidanceCounts& g) {
  report.guidance = {opt.avoid.size(), opt.prefer.size(), opt.paint.size(),
                     opt.cuts.size(),  g.avoided,         g.preferred};
}

void record_symmetry(RunReport& report, const std::optional<SymmetryPlane>& sym) {
  if (!sym) return;
  report.symmetry_normal = sym->plane.normal;
  report.symmetry_offset = sym->plane.offset;
  report.symmetry_score = sym->score;
}

void record_structure(RunReport& report, const RunOptions& opt, const StructureAnalysis& a) {
  StructureReport& r = report.structure;
  r.ran = true;
  r.up = vdbops::normalized(*opt.up);
  r.support = opt.support == fem::Support::plane ? "plane" : "lowest";
  r.voxel_mm = a.fem_voxel;
  r.voxels = a.fem_voxels;
  r.dofs = a.fem.dofs;
  r.levels = a.fem.levels;
  r.iterations = a.fem.iterations;
  r.residual = a.fem.residual;
  r.converged = a.fem.converged;
  r.seconds = a.fem.seconds;
  r.fixed_nodes = a.fem.fixed_nodes;
  r.unsupported_pieces = a.fem.unsupported_pieces;
  r.max_displacement_mm = a.fem.max_displacement;
  r.load_p95 = a.load_p95;
}

void record_root(RunReport& report, const BspTree& root, const PrinterBox& printer, bool rotate) {
  const Part& whole = *root.leaves[0];
  report.theta0 = whole.fits ? 1.0 : tiling_count(whole.obb.size(), printer, rotate);
}

void record_search(RunReport& report, const SearchOutcome& outcome, const SearchContext& ctx) {
  const SearchResult& found = outcome.found;
  report.structure.weight = ctx.params.weights.structure;
  report.search_timed_out = found.timed_out;
  report.search_steps = found.stats.steps;
  const IndependentSummary& ind = outcome.independent;
  report.chosen = ind.chosen              ? "independent"
                  : found.best.grid       ? "grid"
                  : found.best.guillotine ? "guillotine"
                                          : "beam";
  report.beam_parts = found.beam_parts;
  report.grid_parts = found.grid_parts;
  report.guillotine_parts = found.guillotine_parts;
  report.independent_ran = ind.ran;
  report.independent_parts = ind.parts;
  report.independent_subproblems = ind.subproblems;
  report.independent_splits = ind.splits;
  report.independent_merged = ind.merged;
  report.independent_islands = ind.islands;
  report.independent_objective = ind.score;
  report.independent_split_s = ind.split_seconds;
  report.independent_sub_s = ind.sub_seconds;
  for (const BspTree& t : found.beam)
    if (t.grid && t.at_goal()) {  // the beam is sorted: the first is the best
      report.grid_objective = tree_terms(t, ctx);
      break;
    }
  for (const BspTree& t : found.beam)
    if (t.guillotine && t.at_goal()) {
      report.guillotine_objective = tree_terms(t, ctx);
      break;
    }
  report.candidates = found.stats.candidates;
  report.parts_enumerated = found.stats.parts_enumerated;
  report.connector_evaluations = found.stats.connector_evaluations;
  report.trees_bounded = found.stats.trees_bounded;
  report.search_phase_seconds = {{"candidates", found.stats.candidate_seconds},
                                 {"selection", found.stats.selection_seconds},
                                 {"extension", found.stats.extension_seconds},
                                 {"grid", found.stats.grid_seconds},
                                 {"guillotine", found.stats.guillotine_seconds}};
  report.objective = tree_terms(found.best, ctx);
  for (size_t k = 1; k < found.beam.size(); ++k) {
    TreeTerms t = tree_terms(found.beam[k], ctx);
    for (const Cut& c : found.beam[k].cuts)
      t.cuts.push_back({c.parent, c.negative_child, c.positive_child, c.plane});
    t.fixed_cuts = outcome.fixed_cuts;
    report.runner_ups.push_back(std::move(t));
  }
  for (size_t k = 0; k < found.best.cuts.size(); ++k) {
    const Cut& c = found.best.cuts[k];
    CutReport r;
    r.parent = c.parent;
    r.negative_child = c.negative_child;
    r.positive_child = c.positive_child;
    r.normal = c.plane.normal;
    r.offset = c.plane.offset;
    r.area_mm2 = c.area;
    r.components = c.components;
    r.seam = c.seam;
    r.connector = c.connector;
    r.structure = c.structure;
    r.fixed = k < outcome.fixed_cuts;
    report.cuts.push_back(r);
  }
}

void record_viewer(RunReport& report, const ViewerFiles& viewer) {
  report.viewer = viewer.written;
  report.viewer_triangles = viewer.triangles;
  report.viewer_bytes = viewer.bytes;
}

namespace {

CutStressReport stress_report(const CutStress& cs) {
  return {true, cs.tension_mean, cs.tension_p95, cs.shear_mean, cs.shear_p95, cs.safety_factor};
}

}  // namespace

void record_cut_stress(RunReport& report, const CutStresses& stress) {
  for (size_t k = 0; k < stress.per_cut.size(); ++k)
    report.cuts[k].stress = stress_report(stress.per_cut[k]);
}

void record_fem_check(RunReport& report, const FemVerification& v) {
  FemCheckReport& r = report.structure.check;
  r.ran = v.ran;
  r.error = v.error;
  r.surface_voxel_mm = v.surface_voxel;
  r.surface_triangles = v.surface_triangles;
  r.tets = v.stats.tets;
  r.nodes = v.stats.nodes;
  r.dofs = v.stats.dofs;
  r.fixed_nodes = v.stats.fixed_nodes;
  r.unsupported_pieces = v.stats.unsupported_pieces;
  r.max_displacement_mm = v.stats.max_displacement;
  r.solve_seconds = v.stats.seconds;
  r.seconds = v.seconds;
  for (const CutCheck& c : v.cuts)
    r.cuts.push_back({c.points, stress_report(c.voxel), stress_report(c.tet)});
}

std::vector<std::string> record_connectors(RunReport& report, const ConnectorPlan& plan,
                                           const ConnectorSpec& spec,
                                           const MaterialPreset& material,
                                           const std::map<int, int>& number) {
  std::vector<std::string> warnings;
  report.connector_sites = plan.candidate_sites;
  report.anneal_energy = plan.energy;
  report.interfering_pairs = plan.interfering_pairs;
  report.connector_count = int(plan.connectors.size());
  std::vector<const Connector*> one_of(plan.components.size(), nullptr);
  for (const Connector& c : plan.connectors) one_of[size_t(c.component)] = &c;
  for (size_t k = 0; k < plan.components.size(); ++k) {
    const InterfaceComponent& g = plan.components[k];
    ComponentReport r{{g.parts[0], g.parts[1]}, g.area, g.connectors, g.problem};
    const Connector* c = one_of[k];
    const JointCapacity cap =
        c && c->tongue ? tongue_capacity(c->tongue->footprint_mm2(), c->tongue->perimeter_mm(),
                                         c->tongue->height_mm(), material.shear_mpa)
                       : joint_capacity(g.connectors, g.radius, c ? c->type : spec.type, spec,
                                        material.shear_mpa);
    r.capacity_shear_n = cap.shear_n;
    r.capacity_pull_n = cap.pull_n;
    const CutStressReport& stress = report.cuts[g.cut].stress;
    if (stress.present) {
      const JointLoad load = joint_load(cap, stress.tension_mean, stress.shear_mean, g.area);
      r.loaded = true;
      r.load_tension_n = load.tension_n;
      r.load_shear_n = load.shear_n;
      r.safety_factor = load.safety_factor;
      if (g.connectors > 0 && load.safety_factor < kJointSafetyTarget) {
        char text[240];
        std::snprintf(text, sizeof text,
                      "cut %d, interface of parts %d/%d: its %d connector(s) hold %.0f N shear "
                      "and %.0f N pull-out against %.0f N and %.0f N of self-weight: safety "
                      "factor %.1f, below %.0f",
                      g.cut, number.at(g.parts[0]), number.at(g.parts[1]), g.connectors,
                      cap.shear_n, cap.pull_n, load.shear_n, load.tension_n, load.safety_factor,
                      kJointSafetyTarget);
        warnings.push_back(text);
      }
    }
    report.cuts[g.cut].interfaces.push_back(r);
    if (g.connectors == 0) {
      ++report.components_without_connector;
      if (spec.type != ConnectorType::none)
        warnings.push_back("cut " + std::to_string(g.cut) + ", interface of parts " +
                           std::to_string(number.at(g.parts[0])) + "/" +
                           std::to_string(number.at(g.parts[1])) + ": no connector: " + g.problem);
    }
  }
  for (const Connector& c : plan.connectors) {
    ConnectorReport k{connector_type_name(c.type),
                      c.position,
                      c.axis,
                      c.radius,
                      spec.depth(c.radius),
                      spec.clearance,
                      {c.parts[0], c.parts[1]},
                      c.male_part,
                      c.component};
    if (c.tongue) {
      k.depth_mm = c.tongue->height_mm();
      k.footprint_mm2 = c.tongue->footprint_mm2();
      k.perimeter_mm = c.tongue->perimeter_mm();
      report.pegs_volume_mm3 += c.tongue->tongue_volume_mm3();
      report.pockets_volume_mm3 += c.tongue->groove_volume_mm3();
    } else {
      if (c.type == ConnectorType::prism) report.pegs_volume_mm3 += peg_volume(spec, c.radius);
      report.pockets_volume_mm3 += pocket_volume(spec, c.radius, c.type);
    }
    report.cuts[c.cut].connectors.push_back(k);
  }
  return warnings;
}

}  // namespace chopper
