#include "pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "src/connectors/connector_placement.h"
#include "src/kit/assembly_guide.h"
#include "src/kit/explode.h"
#include "src/kit/kit_pictures.h"
#include "src/kit/kit_viewer.h"
#include "src/kit/part_files.h"
#include "src/kit/plate_files.h"
#include "src/kit/runner_ups.h"
#include "src/kit/stress_image.h"
#include "src/kit/up_guess.h"
#include "src/parts/part_stage.h"
#include "src/parts/pins.h"
#include "src/search/seam_penalty_stage.h"
#include "src/structure/verify_fem_stage.h"
#include "stage_reports.h"
#include "stop_request.h"

namespace chopper {
namespace {

/// Runs one stage: shows it in the progress bar, adds its wall seconds to the report.
template <class F>
auto stage(const char* name, RunReport& report, Progress& progress, F&& run) {
  progress.stage(name);
  const auto start = std::chrono::steady_clock::now();
  struct Record {
    RunReport& report;
    const char* name;
    std::chrono::steady_clock::time_point start;
    ~Record() {
      report.timings.emplace_back(
          name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  } record{report, name, start};
  return run();
}

void warn(Progress& progress, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) progress.warn(w);
}

/// The viewer's copies are meshed at this adaptivity (a small fraction of the print files'
/// triangles at 0.001), then decimated to their share of the viewer's budget: 0.5 instead of 0.2
/// took the 1 m igea's viewer stage from 12.1 to 7.9 s with no visible difference.
constexpr double kLightAdaptivity = 0.5;

/// The command line the runner-ups' reruns extend (the CLI's own, when it gave one).
std::string rerun_base(const RunOptions& opt) {
  if (!opt.command_line.empty()) return opt.command_line;
  char printer[96];
  std::snprintf(printer, sizeof printer, " --printer %gx%gx%g", opt.printer.size.x,
                opt.printer.size.y, opt.printer.size.z);
  return "chopper-vdb '" + opt.input + "'" + printer;
}

/// Tongues are designed on the input's exact sections and need their parts built at the
/// joint's voxel: only from a closed, oriented input, in solid parts, at an automatic voxel or
/// one at least as fine.
TongueInput tongue_input(const LoadedModel& model, const RunOptions& opt) {
  TongueInput t;
  if (!vdbops::PartLevelSets::signable(model.topology)) return t;
  if (opt.hollow_wall > 0) {
    t.why_not = "no tongue in hollowed parts (--hollow)";
    return t;
  }
  if (opt.voxel_size > t.design.voxel) {
    char text[120];
    std::snprintf(text, sizeof text, "no tongue at --voxel-size %g (it needs %g mm or finer)",
                  opt.voxel_size, t.design.voxel);
    t.why_not = text;
    return t;
  }
  t.mesh = &model.mesh;
  t.orientation = model.topology.signed_volume < 0 ? -1 : 1;
  return t;
}

}  // namespace

RunReport inspect_input(const RunOptions& opt) {
  RunReport report;
  // (With what a run would patch, or why not.)
  record_input(report, opt, load_model(opt.input, run_settings(opt).load));
  return report;
}

RunReport run_pipeline(const RunOptions& opt, Progress& progress) {
  if (opt.time_limit_s > 0) set_deadline(opt.time_limit_s);
  auto fraction = [&](double f) { progress.update(f); };
  RunReport report;
  StagingFolder out(opt.output_dir, opt.overwrite);
  const RunSettings set = run_settings(opt);
  record_settings(report, opt, set);

  const LoadedInput in = stage("load", report, progress, [&] {
    return load_input({opt.input, set.load, opt.avoid, opt.prefer, opt.paint, opt.search_voxels,
                       opt.printer, opt.rotate});
  });
  const LoadedModel& model = in.model;
  warn(progress, in.warnings);
  record_input(report, opt, model);
  const GridPlan grids = plan_grids(model, set.resolution, opt.interior_band_mm, opt.hollow_wall);
  if (!grids.warning.empty()) progress.warn(grids.warning);
  const ModelLevelSet level_set =
      stage("level set", report, progress, [&] { return build_level_set(model, grids, fraction); });
  record_grids(report, grids, level_set);

  // The search: its grid, the context every objective reads, the root it grows from.
  SearchParams sp = set.search;
  sp.theta_in_model_frame = in.theta0 > kModelFrameThetaLimit;
  // A model that fits the printer whole is not cut (unless the user fixes cuts): it has no
  // seam to weigh and no cut to mirror, and its search grid needs no distances deep inside.
  sp.whole_fits = fits_printer(model.box.size(), opt.printer, opt.rotate);
  sp.progress = fraction;
  sp.progress_note = [&](const std::string& text) { progress.note(text); };
  const SearchGrid grid = stage("search grid", report, progress, [&] {
    const double hs =
        search_voxel_size(model.box, grids.resolution.voxel_size, opt.printer, opt.search_voxels);
    return build_search_grid(level_set.sdf, hs, grids.resolution.voxel_size,
                             sp.whole_fits && opt.cuts.empty(), opt.input);
  });
  SearchContext ctx{grid.grid, grid.samples, {}, 1.0, 1.0, sp, std::nullopt, {}, 0.0, 0.0, nullptr};
  record_search_grid(report, grid, ctx, model.box, opt.printer);
  const BspTree root = root_tree(ctx);
  const bool cut = !(root.leaves[0]->fits && opt.cuts.empty());
  SeamPenalty seams = stage("seam penalty", report, progress, [&] {
    return seam_penalty(grid, in.guidance, cut, 0.1 * model.box.diagonal());
  });
  ctx.seam_penalty = std::move(seams.penalty);
  record_guidance(report, opt, seams.guidance);
  warn(progress, seams.warnings);
  if (cut) {
    const auto sym = stage("symmetry", report, progress,
                           [&] { return detect_symmetry(grid.grid, grid.samples); });
    if (sym) ctx.symmetry = sym->plane;
    record_symmetry(report, sym);
  }
  StructureStage structure;
  if (set.fem) {
    structure = stage("structure", report, progress, [&] {
      return run_structure(grid.samples, grid.voxel, set.fem_settings, set.material,
                           opt.fem_max_voxels);
    });
    warn(progress, structure.warnings);
    attach_stress(ctx, structure.analysis, set.material);
    record_structure(report, opt, structure.analysis);
  }
  ctx.params.weights.structure =
      opt.structure_weight >= 0 ? opt.structure_weight : (ctx.stress.empty() ? 0.0 : 0.25);
  normalise_by_root(ctx, root, model.box.diagonal());
  record_root(report, root, opt.printer, opt.rotate);
  const SearchOutcome search = stage("search", report, progress, [&] {
    return run_search(ctx, root,
                      {opt.input, opt.cuts, set.mm_per_unit, report.model_volume_mm3,
                       opt.time_limit_s, cut, opt.search_mode});
  });
  warn(progress, search.warnings);
  record_search(report, search, ctx);
  const BspTree& tree = search.found.best;
  if (!structure.analysis.per_sample.empty()) {
    const CutStresses stress =
        stress_on_cuts(tree, grid.samples, structure.analysis, grid.voxel, set.material);
    record_cut_stress(report, stress);
    if (opt.verify_fem) {
      const FemVerification check = stage("verify fem", report, progress, [&] {
        return verify_fem(level_set.sdf, grid.samples, tree, stress.on_cut, structure.analysis,
                          set.fem_settings, set.material);
      });
      warn(progress, check.warnings);
      record_fem_check(report, check);
    }
    render_stress_image(grid.samples, structure.analysis.per_sample, stress.on_seam, *opt.up,
                        grid.voxel, out.path("stress.png"));
  }

  // Parts are numbered by id order: file names, labels and messages use these numbers.
  std::vector<std::shared_ptr<const Part>> leaves = tree.leaves;
  std::sort(leaves.begin(), leaves.end(),
            [](const auto& a, const auto& b) { return a->id < b->id; });
  std::map<int, int> number;
  for (size_t k = 0; k < leaves.size(); ++k) number[leaves[k]->id] = int(k);
  const TongueInput tongues = tongue_input(model, opt);
  JointLoads loads;  // the cuts' stress under self-weight, when the FEM ran (--up)
  loads.material_shear_mpa = set.material.shear_mpa;
  if (!structure.analysis.per_sample.empty())
    for (const CutReport& c : report.cuts) {
      loads.tension_mpa.push_back(c.stress.tension_mean);
      loads.shear_mpa.push_back(c.stress.shear_mean);
    }
  const ConnectorPlan plan = stage("connectors", report, progress, [&] {
    return plan_connectors({grid.grid, grid.samples, tree, opt.printer, opt.rotate}, set.connector,
                           set.anneal, tongues, loads);
  });
  warn(progress, record_connectors(report, plan, set.connector, set.material, number));
  std::vector<PartLabel> labels;
  if (set.labels)
    labels = stage("labels", report, progress, [&] {
      return place_labels(grid.grid, grid.samples, tree, plan.connectors, set.connector, number,
                          set.label, &report.unlabelled_faces);
    });

  const KitMeshes kit = stage("parts", report, progress, [&] {
    SurfaceRefinement surface =
        surface_refinement(model.mesh, model.topology, level_set.sdf, opt.surface_tolerance);
    record_surface(report, surface);
    // Tongues need their parts rebuilt finer than the model grid: from the input's triangles.
    std::unique_ptr<vdbops::PartLevelSets> joint_grids;
    const bool any_tongue =
        std::any_of(plan.connectors.begin(), plan.connectors.end(),
                    [](const Connector& c) { return c.type == ConnectorType::tongue; });
    if (any_tongue && !level_set.part_level_sets)
      joint_grids = vdbops::PartLevelSets::create(model.mesh, level_set.sdf);
    const vdbops::PartLevelSets* fine =
        level_set.part_level_sets ? level_set.part_level_sets.get() : joint_grids.get();
    BuiltParts built = build_parts(
        leaves,
        {level_set.sdf, level_set.part_level_sets.get(), grids.resolution.voxel_size,
         opt.voxel_size > 0, grids.part_interior_band_mm, fine},
        {plan.connectors, set.connector, labels, set.labels ? opt.label_depth : 0, opt.hollow_wall,
         opt.adaptivity, kLightAdaptivity, opt.printer, opt.rotate, std::move(surface)},
        fraction);
    warn(progress, built.warnings);
    std::vector<Pin> pins = make_pins(plan.connectors, report.cuts.size(), set.connector,
                                      grids.resolution.voxel_size, opt.printer);
    return write_part_files(built.parts, pins, tree, labels, set.material, out, report);
  });
  stage("3mf", report, progress,
        [&] { write_parts_3mf(kit.printables, kit.files, out.path("parts.3mf")); });
  if (opt.pack)
    report.plates = stage("plates", report, progress, [&] {
      return write_plates(kit.printables, kit.files, opt.printer, opt.plate_spacing, out);
    });
  report.plate_spacing_mm = opt.pack ? opt.plate_spacing : 0;
  // Pictures and the viewer show the model upright: --up, else the pose it stands on best.
  report.view_up = opt.up ? vdbops::normalized(*opt.up) : guess_up(kit.assembled).up;
  report.view_up_source = opt.up ? "--up" : "largest stable base";
  stage("preview", report, progress, [&] {
    std::vector<size_t> colours;
    for (const PartReport& p : report.parts) colours.push_back(size_t(p.number));
    render_kit_pictures(kit.assembled, colours, explode_offsets(report, model.box.diagonal(), 1.0),
                        report.view_up, out);
    RenderView view;
    view.up = report.view_up;
    describe_runner_ups(report, kit.light, view, rerun_base(opt), set.mm_per_unit, opt.output_dir,
                        out);
  });
  const std::vector<AssemblyStep> steps = assembly_steps(report);
  const ViewerFiles viewer = stage("viewer", report, progress, [&] {
    return write_kit_viewer(report, kit.light, kit.leaves, report.view_up, steps, out);
  });
  record_viewer(report, viewer);
  if (!viewer.written) progress.warn(viewer.problem);
  stage("assembly guide", report, progress, [&] {
    write_assembly_guide(report, kit.assembled, steps, report.view_up, viewer.written, out);
  });
  progress.finish();
  report.warnings = progress.warnings();
  write_report(out.path("report.json"), report);
  out.commit();
  return report;
}

}  // namespace chopper
