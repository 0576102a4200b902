#include "pipeline.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <tbb/parallel_for.h>

#include "assembly_guide.h"
#include "connectors/connector_placement.h"
#include "connectors/connector_shapes.h"
#include "errors.h"
#include "guidance.h"
#include "io/mesh_writer.h"
#include "io/write_3mf.h"
#include "labels/label_placement.h"
#include "material.h"
#include "model_input.h"
#include "output_folder.h"
#include "plate_files.h"
#include "preview_render.h"
#include "print_estimate.h"
#include "print_placement.h"
#include "resolution.h"
#include "search/beam_search.h"
#include "search/cut_evaluation.h"
#include "search/symmetry.h"
#include "stop_request.h"
#include "stress_image.h"
#include "structure_analysis.h"
#include "vdb_ops/clip_by_planes.h"
#include "vdb_ops/hollow.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/part_level_set.h"
#include "vdb_ops/sdf_sampling.h"
#include "vdb_ops/sdf_to_mesh.h"

namespace chopper {
namespace {

class StageTimer {
 public:
  StageTimer(RunReport& report, Progress& progress, const std::string& name)
      : report_(report), name_(name), start_(std::chrono::steady_clock::now()) {
    progress.stage(name);
  }
  ~StageTimer() {
    report_.timings.emplace_back(
        name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }

 private:
  RunReport& report_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

std::string numbered(const char* stem, size_t i) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s_%02zu.stl", stem, i);
  return buf;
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
  return r;
}

/// The mesh as the files store it, in single precision (STL, 3MF), with its topology. Marching
/// cubes can leave micron slivers, and rounding (after a rotation, too) can flatten one into a
/// zero-area face: those are collapsed when that keeps the mesh closed.
vdbops::MeshTopology settle_to_float(vdbops::TriangleMesh& mesh) {
  for (vdbops::Vec3& v : mesh.vertices) v = vdbops::Vec3(float(v.x), float(v.y), float(v.z));
  vdbops::MeshTopology topo = vdbops::analyze_topology(mesh);
  if (topo.degenerate_faces == 0) return topo;
  const double diag = vdbops::bounds(mesh).diagonal();
  vdbops::TriangleMesh fixed = vdbops::remove_degenerate_faces(mesh, 1e-12 * diag * diag);
  const vdbops::MeshTopology t = vdbops::analyze_topology(fixed);
  if (!t.closed_manifold_oriented()) return topo;
  mesh = std::move(fixed);
  return t;
}

struct RemeshedPart {
  vdbops::TriangleMesh mesh;
  vdbops::MeshTopology topo;  ///< of mesh
  double hollowed_mm3 = 0;    ///< the cavity (grid volumes)
  bool unsnapped = false;     ///< cut faces left as meshed: snapping broke the topology
};

/// A leaf on the fine grid: clipped, hollowed (when @p hollow), connectors grown and carved,
/// remeshed, cut faces snapped flat, slivers collapsed; with the topology census the output
/// check reads.
/// @param model  the model's level set over (at least) the leaf's cell
RemeshedPart remesh_part(const vdbops::SdfGrid& model, const std::vector<vdbops::HalfSpace>& bounds,
                         const vdbops::HollowSpec* hollow,
                         const std::vector<vdbops::ShapeEdit>& connectors, double adaptivity) {
  if (model.empty()) return {};
  vdbops::SdfGrid part = vdbops::clip_by_planes(model, bounds);
  if (part.empty()) return {};
  double hollowed = 0;
  if (hollow) part = vdbops::hollow(part, *hollow, &hollowed);
  if (!connectors.empty()) part = vdbops::apply_shapes(part, connectors);
  vdbops::SdfToMeshParams mp;
  mp.adaptivity = adaptivity;
  RemeshedPart out{vdbops::sdf_to_mesh(part, mp), {}, hollowed};
  if (out.mesh.triangles.empty()) return out;  // a sliver below the output resolution
  // Snapping can land two vertices on one point (two sheets of a thin fold within the
  // tolerance of a plane) and the sliver collapse can pinch a fan; marching cubes' own mesh is
  // closed. So the first of snapped + collapsed, snapped, as meshed that is closed and manifold.
  const double h = model.voxel_size();
  vdbops::TriangleMesh snapped = out.mesh;
  if (vdbops::snap_to_planes(snapped, model, bounds, 0.5 * h) == 0) {
    out.topo = settle_to_float(out.mesh);
    return out;
  }
  vdbops::TriangleMesh collapsed = vdbops::collapse_short_edges(snapped, 1e-4 * h);
  for (vdbops::TriangleMesh* m : {&collapsed, &snapped, &out.mesh}) {
    const vdbops::MeshTopology topo = settle_to_float(*m);
    const bool good = topo.closed_manifold_oriented() && topo.signed_volume > 0;
    if (good || m == &out.mesh) {
      out.unsnapped = m == &out.mesh;
      if (m != &out.mesh) out.mesh = std::move(*m);
      out.topo = topo;
      break;
    }
  }
  return out;
}

/// The shell of a hollowed leaf: `wall` under its surface, wall + label depth under each cut
/// face, and a solid cylinder (the connector's footprint and reach plus the wall) around each
/// of its connectors.
vdbops::HollowSpec hollow_spec(double wall, double label_depth, const Part& leaf,
                               const std::vector<Connector>& connectors,
                               const ConnectorSpec& spec) {
  vdbops::HollowSpec h;
  h.wall = wall;
  h.cap = wall + label_depth;
  h.faces = leaf.bounds;
  for (const Connector& c : connectors)
    if (c.parts[0] == leaf.id || c.parts[1] == leaf.id)
      h.keep.push_back(
          {c.position, c.axis, spec.footprint(c.radius) + wall, spec.reach(c.radius) + wall});
  return h;
}

/// Dowel pins: one print-ready file each, standing on the bed at the printer's corner.
/// @return the pin meshes, one per entry added to report.pins
std::vector<vdbops::TriangleMesh> write_pins(const ConnectorPlan& plan, const ConnectorSpec& spec,
                                             double h, const PrinterBox& printer,
                                             const StagingFolder& out, RunReport& report) {
  std::vector<std::pair<double, vdbops::TriangleMesh>> made;  // one mesh per radius
  std::vector<int> per_cut(report.cuts.size(), 0);
  std::vector<vdbops::TriangleMesh> pins;
  for (const Connector& c : plan.connectors) {
    const int index = per_cut[c.cut]++;
    if (c.type != ConnectorType::dowel) continue;
    auto it =
        std::find_if(made.begin(), made.end(), [&](const auto& m) { return m.first == c.radius; });
    if (it == made.end()) {
      // Pins are small: mesh them at a fifth of their radius at least, whatever the model's voxel.
      vdbops::TriangleMesh m = pin_mesh(spec, c.radius, std::min(h, 0.2 * c.radius));
      const vdbops::Box3 b = vdbops::bounds(m);
      for (auto& v : m.vertices) v -= vdbops::Vec3(b.lo.x, b.lo.y, b.lo.z);
      made.emplace_back(c.radius, std::move(m));
      it = made.end() - 1;
    }
    const vdbops::Box3 b = vdbops::bounds(it->second);
    if (!fits_printer(b.size(), printer, false))
      throw InputError("a dowel pin (" + std::to_string(b.size().z) +
                       " mm long) does not fit the printer");
    PinReport pin;
    pin.file = "parts/" + numbered("pin", report.pins.size());
    pin.radius_mm = c.radius;
    pin.length_mm = 2 * spec.depth(c.radius);
    pin.volume_mm3 = vdbops::signed_volume(it->second);
    pin.cut = c.cut;
    pin.connector = index;
    write_stl(out.path(pin.file), it->second);
    report.pins.push_back(pin);
    pins.push_back(it->second);
  }
  return pins;
}

StructureReport structure_report(const StructureAnalysis& a, const RunOptions& opt) {
  StructureReport r;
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
  return r;
}

LoadedModel load_stage(const RunOptions& opt, RunReport& report) {
  report.version = CHOPPER_VERSION;
  report.printer = opt.printer.size;
  report.units = opt.units;
  report.scale = opt.scale;
  report.threads = opt.threads;
  report.input_path = opt.input;
  LoadOptions lo;
  lo.scale = unit_scale(opt.units) * opt.scale;
  lo.read.max_file_bytes = uint64_t(opt.max_file_bytes);
  LoadedModel model = load_model(opt.input, lo);
  report.input_format = model.format;
  report.topology = model.topology;
  report.input_box = model.box;
  report.input_signed_volume = model.topology.signed_volume;
  report.repaired_faces = model.repaired_faces;
  return model;
}

}  // namespace

RunReport inspect_input(const RunOptions& opt) {
  RunReport report;
  load_stage(opt, report);
  return report;
}

RunReport run_pipeline(const RunOptions& opt, Progress& progress) {
  if (opt.time_limit_s > 0) set_deadline(opt.time_limit_s);
  RunReport report;
  StagingFolder out(opt.output_dir, opt.overwrite);

  LoadedModel model;
  SeamGuidance guidance{opt.avoid, opt.prefer, {}};
  const double mm_per_unit = unit_scale(opt.units) * opt.scale;
  {
    StageTimer t(report, progress, "load");
    model = load_stage(opt, report);
    // Paint is sampled at half a search voxel (estimated here from the model's size).
    const double paint_spacing = 0.5 * model.box.max_side() / opt.search_voxels / mm_per_unit;
    for (const std::string& path : opt.paint) {
      const PaintedPoints p = read_paint(path, paint_spacing);
      guidance.paint.avoid.insert(guidance.paint.avoid.end(), p.avoid.begin(), p.avoid.end());
      guidance.paint.prefer.insert(guidance.paint.prefer.end(), p.prefer.begin(), p.prefer.end());
    }
    guidance.scale(mm_per_unit);
  }

  // Coordinates beyond ~1e12 mm lose sub-millimetre precision in the single-precision grids.
  const double far = std::max(vdbops::norm(model.box.lo), vdbops::norm(model.box.hi));
  if (!(far < 1e12)) {
    char text[48];
    std::snprintf(text, sizeof text, "%.3g", far);
    throw InputError(opt.input + ": coordinates reach " + text +
                     " mm, too large to voxelise (check --units / --scale)");
  }
  const double theta0 = tiling_count(model.box.size(), opt.printer, opt.rotate);
  if (theta0 > 100000)
    throw InputError(opt.input + ": the model (" + std::to_string(int64_t(model.box.max_side())) +
                     " mm) would need over 100,000 printer volumes; check --units / --scale");

  ResolutionParams rp;
  rp.requested_voxel = opt.voxel_size;
  rp.min_printer_side = std::min({opt.printer.size.x, opt.printer.size.y, opt.printer.size.z});
  rp.max_memory_bytes = opt.max_memory_bytes;
  // A hollow part's cavity lies `wall` deep: the level set must hold distances that far in.
  rp.interior_band_mm = std::max(opt.interior_band_mm, opt.hollow_wall);
  const Resolution res = choose_resolution(model.box, vdbops::surface_area(model.mesh), rp);
  // Two resolutions for models far larger than the printer whose parts can be rebuilt from the
  // triangles (closed, oriented input): the model-wide grid serves the search and needs no more
  // than 400 voxels along the model; each part is rebuilt at its own voxel. Everything else is
  // clipped from one grid at the output voxel (where that grid is no finer than the search
  // needs, it is the cheaper path: no second pass over the triangles per part).
  const double coarse_voxel = std::max(res.voxel_size, model.box.max_side() / 400.0);
  const bool part_grids =
      vdbops::PartLevelSets::signable(model.topology) && coarse_voxel > res.voxel_size;
  const double model_voxel = part_grids ? coarse_voxel : res.voxel_size;
  report.voxel_size = res.voxel_size;
  report.model_voxel_size = model_voxel;
  report.part_grids = part_grids;
  report.voxel_size_auto = opt.voxel_size <= 0;
  if (opt.hollow_wall > 0 && opt.hollow_wall < res.voxel_size) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "--hollow %g mm is thinner than the voxel (%.3g mm); give a thicker wall or a "
                  "smaller --voxel-size",
                  opt.hollow_wall, res.voxel_size);
    throw InputError(text);
  }
  report.hollow_wall_mm = opt.hollow_wall;

  // Each part's grid holds distances 3 voxels beyond a hollow part's wall.
  const double part_interior_band = std::max(
      opt.interior_band_mm, opt.hollow_wall > 0 ? opt.hollow_wall + 3 * res.voxel_size : 0);
  vdbops::SdfGrid sdf;
  std::unique_ptr<vdbops::PartLevelSets> part_level_sets;
  {
    StageTimer t(report, progress, "level set");
    vdbops::MeshToSdfParams mp;
    mp.voxel_size = model_voxel;
    mp.exterior_band_voxels = rp.exterior_band_voxels;
    mp.interior_band_mm = part_grids ? 0 : part_interior_band;
    mp.winding_number_sign = !model.topology.closed();
    mp.progress = [&](double f) { progress.update(f); };
    vdbops::MeshToSdfStats stats;
    sdf = vdbops::mesh_to_sdf(model.mesh, mp, &stats);
    report.sdf_method = stats.method;
    if (part_grids && !sdf.empty())
      part_level_sets = vdbops::PartLevelSets::create(model.mesh, sdf);
  }
  if (sdf.empty())
    throw InputError(opt.input + ": the model encloses no volume at voxel size " +
                     std::to_string(model_voxel) + " mm (too thin or flat)");
  report.exterior_band_mm = sdf.exterior_band();
  report.interior_band_mm = sdf.interior_band();
  report.active_voxels = sdf.active_voxels();
  report.model_volume_mm3 = sdf.volume();
  report.model_area_mm2 = sdf.area();

  // Search grid: ~search_voxels voxels along the longest side, interior filled.
  const double min_printer = std::min({opt.printer.size.x, opt.printer.size.y, opt.printer.size.z});
  double hs = std::max(res.voxel_size,
                       std::min(model.box.max_side() / opt.search_voxels, min_printer / 16));
  report.search_voxel_size = hs;
  SearchParams sp;
  sp.printer = opt.printer;
  sp.rotate = opt.rotate;
  sp.beam_width = opt.beam_width;
  sp.plane_spacing = opt.plane_spacing;
  sp.diversity = opt.diversity;
  sp.weights = opt.weights;
  sp.theta_in_model_frame = theta0 > kModelFrameThetaLimit;
  const MaterialPreset material = material_preset(opt.material);
  ConnectorSpec spec = opt.connector;
  if (!(spec.radius > 0)) spec.radius = default_connector_radius(min_printer);
  if (spec.clearance < 0) spec.clearance = material.clearance_mm;
  if (opt.connector_depth > 0) spec.depth_ratio = opt.connector_depth / spec.radius;
  spec.min_radius = std::min(spec.min_radius, spec.radius);
  report.material = material.name;
  report.connector_type = connector_type_name(spec.type);
  report.connector_radius_mm = spec.radius;
  report.connector_clearance_mm = spec.clearance;
  report.connector_depth_ratio = spec.depth_ratio;
  // The search tests room for the connector's whole footprint (pocket, clearance and walls),
  // for the sizes the placement tries on a thin section.
  sp.connector_sizes.clear();
  for (double r = spec.radius;; r = spec.smaller(r)) {
    sp.connector_sizes.push_back({spec.footprint(r), spec.reach(r)});
    if (r <= spec.min_radius) break;
  }
  sp.fragility_tau = 1.5 * 2 * spec.pocket_radius(spec.radius, ConnectorType::prism);
  sp.progress = [&](double f) { progress.update(f); };
  report.beam_width = sp.beam_width;
  report.theta_frame = sp.theta_in_model_frame ? "model" : "part";

  vdbops::SdfGrid search_grid;
  vdbops::SolidSamples samples;
  // A model that fits the printer whole is not cut (unless the user fixes cuts): it has no
  // seam to weigh and no cut to mirror, so neither occlusion nor a mirror plane is looked for,
  // and its search grid needs no distances deep inside (connector room, fragility rays).
  sp.whole_fits = fits_printer(model.box.size(), opt.printer, opt.rotate);
  const bool shallow = sp.whole_fits && opt.cuts.empty();
  {
    StageTimer t(report, progress, "search grid");
    auto resample = [&] {
      search_grid = vdbops::resample_filled(sdf, hs, shallow ? 3 * hs : HUGE_VAL);
      samples = vdbops::sample_solid(search_grid);
    };
    resample();
    if (samples.interior.empty() && hs > res.voxel_size) {
      // Thinner than the search voxel everywhere: search on the fine voxel instead.
      hs = res.voxel_size;
      report.search_voxel_size = hs;
      resample();
    }
    if (samples.interior.empty())
      throw InputError(opt.input + ": the model is thinner than the search voxel " +
                       std::to_string(hs) + " mm; nothing to cut");
    // The search samples this grid millions of times: a flat copy (≤ 64 MB) samples faster.
    search_grid = vdbops::with_dense_copy(search_grid, size_t(16) << 20);
  }
  SearchContext ctx{search_grid, samples, {}, 1.0, 1.0, sp, std::nullopt, {}, 0.0, 0.0, nullptr};
  const BspTree root = root_tree(ctx);
  const bool uncut = root.leaves[0]->fits && opt.cuts.empty();
  {
    StageTimer t(report, progress, "seam penalty");
    // Seam penalty from ambient occlusion: seams should run where the surface is occluded.
    std::vector<float>& penalty = ctx.seam_penalty;
    penalty.assign(samples.surface.points.size(), 1.0f);
    if (!uncut) {
      const std::vector<float> ao =
          vdbops::ambient_occlusion(search_grid, samples.surface, 16, 0.1 * model.box.diagonal());
      for (size_t i = 0; i < ao.size(); ++i) penalty[i] = 1.0f - ao[i];
    }
    const GuidanceCounts g = apply_guidance(guidance, samples.surface, 1.5 * hs, penalty);
    report.guidance = {opt.avoid.size(), opt.prefer.size(), opt.paint.size(),
                       opt.cuts.size(),  g.avoided,         g.preferred};
    report.max_parts = opt.max_parts;
    if (!opt.avoid.empty() && g.avoided == 0)
      progress.warn("--avoid regions touch no surface of the model");
    if (!opt.prefer.empty() && g.preferred == 0)
      progress.warn("--prefer regions touch no surface of the model");
  }
  if (!uncut) {
    StageTimer t(report, progress, "symmetry");
    if (const auto sym = detect_symmetry(search_grid, samples)) {
      ctx.symmetry = sym->plane;
      report.symmetry_normal = sym->plane.normal;
      report.symmetry_offset = sym->plane.offset;
      report.symmetry_score = sym->score;
    }
  }
  StructureAnalysis structure;
  if (opt.up && opt.fem) {
    StageTimer t(report, progress, "structure");
    fem::FemSettings fs;
    fs.material.young_modulus = material.young_mpa;
    fs.material.poisson_ratio = material.poisson;
    fs.material.density = material.density_g_cm3 * 1e-6;  // g/cm³ → kg/mm³
    fs.up = Eigen::Vector3d(opt.up->x, opt.up->y, opt.up->z).normalized();
    fs.support = opt.support;
    structure = analyse_structure(samples, hs, fs, material, opt.fem_max_voxels);
    if (!structure.fem.converged)
      progress.warn("FEM did not converge (relative residual " +
                    std::to_string(structure.fem.residual) + " after " +
                    std::to_string(structure.fem.iterations) +
                    " iterations); stresses are approximate");
    if (structure.fem.unsupported_pieces > 0)
      progress.warn(
          std::to_string(structure.fem.unsupported_pieces) +
          " piece(s) of the model touch no support; each is held at its own lowest points");
    if (structure.load_p95 > 0) {
      ctx.stress = structure.per_sample;
      ctx.alpha_tension = 1.0 / (material.tensile_mpa * structure.load_p95);
      ctx.alpha_shear = 1.0 / (material.shear_mpa * structure.load_p95);
    }
    report.structure = structure_report(structure, opt);
  }
  ctx.params.weights.structure =
      opt.structure_weight >= 0 ? opt.structure_weight : (ctx.stress.empty() ? 0.0 : 0.25);
  report.structure.weight = ctx.params.weights.structure;
  ctx.theta0 = root.leaves[0]->theta;
  ctx.d0 = root.leaves[0]->obb.size().x == 0 ? model.box.diagonal()
                                             : vdbops::norm(root.leaves[0]->obb.size());
  report.theta0 = root.leaves[0]->fits
                      ? 1.0
                      : tiling_count(root.leaves[0]->obb.size(), opt.printer, opt.rotate);
  report.occupied_grid_cells = occupied_cells(samples, model.box, opt.printer);
  if (opt.max_parts > 0) {
    const double bound = std::ceil(report.model_volume_mm3 /
                                   (opt.printer.size.x * opt.printer.size.y * opt.printer.size.z));
    if (bound > opt.max_parts)
      throw InputError(opt.input + ": no partition into at most " + std::to_string(opt.max_parts) +
                       " parts exists: the model's volume alone fills " +
                       std::to_string(int64_t(bound)) + " printer volumes");
    ctx.params.max_parts = opt.max_parts;
  }
  // The user's fixed cuts, in INPUT's units: n·x = D scales to n·x = D × mm_per_unit.
  BspTree start = root;
  for (const vdbops::Plane& p : opt.cuts) {
    const vdbops::Plane mm{p.normal, p.offset * mm_per_unit};
    const size_t before = start.cuts.size();
    start = with_fixed_cuts(ctx, std::move(start), {mm});
    if (start.cuts.size() == before) {
      char text[160];
      std::snprintf(text, sizeof text, "--cut %g,%g,%g,%g: the plane does not cross ", p.normal.x,
                    p.normal.y, p.normal.z, p.offset);
      throw InputError(text + opt.input);
    }
  }
  SearchResult found;
  {
    StageTimer t(report, progress, "search");
    // From here the run finishes what it found: the search itself stops at the deadline.
    suspend_deadline();
    ctx.params.stop_at_deadline = opt.time_limit_s > 0;
    if (!uncut) ctx.fragility_rays = cast_fragility_rays(ctx);
    found = beam_search(ctx, start);
  }
  if (found.timed_out) {
    char text[200];
    if (!found.best.at_goal()) {
      std::snprintf(text, sizeof text,
                    "time limit of %g s reached in the search (step %d) before any partition "
                    "fit the printer; nothing written",
                    opt.time_limit_s, found.stats.steps);
      throw TimeLimitReached(text);
    }
    std::snprintf(text, sizeof text,
                  "time limit of %g s: the search stopped at step %d; writing the best finished "
                  "partition so far",
                  opt.time_limit_s, found.stats.steps);
    progress.warn(text);
    report.search_timed_out = true;
  }
  if (!found.best.at_goal()) {
    if (opt.max_parts > 0)
      throw InputError(opt.input + ": no partition into at most " + std::to_string(opt.max_parts) +
                       (opt.max_parts == 1 ? " part" : " parts") + " found (raise --max-parts)");
    progress.warn("the search stopped before every part fit the printer");
  }
  report.search_steps = found.stats.steps;
  report.chosen = found.best.grid ? "grid" : "beam";
  report.beam_parts = found.beam_parts;
  report.grid_parts = found.grid_parts;
  report.candidates = found.stats.candidates;
  report.parts_enumerated = found.stats.parts_enumerated;
  report.connector_evaluations = found.stats.connector_evaluations;
  report.trees_bounded = found.stats.trees_bounded;
  report.search_phase_seconds = {{"candidates", found.stats.candidate_seconds},
                                 {"selection", found.stats.selection_seconds},
                                 {"extension", found.stats.extension_seconds},
                                 {"grid", found.stats.grid_seconds}};
  report.objective = tree_terms(found.best, ctx);
  for (size_t k = 1; k < found.beam.size(); ++k)
    report.runner_ups.push_back(tree_terms(found.beam[k], ctx));
  for (const Cut& c : found.best.cuts)
    report.cuts.push_back({c.parent,
                           c.negative_child,
                           c.positive_child,
                           c.plane.normal,
                           c.plane.offset,
                           c.area,
                           c.components,
                           c.seam,
                           c.connector,
                           {},
                           {},
                           c.structure,
                           {}});
  for (size_t k = 0; k < start.cuts.size(); ++k) report.cuts[k].fixed = true;
  if (!structure.per_sample.empty()) {
    // Stress on each final cut, and the picture with the seams drawn in.
    std::vector<char> on_seam(samples.interior.size(), 0);
    for (size_t k = 0; k < found.best.cuts.size(); ++k) {
      const Cut& c = found.best.cuts[k];
      std::vector<uint32_t> on_cut;
      for (const auto& leaf : found.best.leaves) {
        if (found.best.cut_above(leaf->id, c.plane) != int(k)) continue;
        for (uint32_t i : leaf->interior)
          if (std::abs(c.plane.signed_distance(samples.interior[i].d())) < hs) on_cut.push_back(i);
      }
      for (uint32_t i : on_cut) on_seam[i] = 1;
      const CutStress cs = cut_stress(structure.per_sample, on_cut, c.plane.normal, material);
      report.cuts[k].stress = {true,          cs.tension_mean, cs.tension_p95,
                               cs.shear_mean, cs.shear_p95,    cs.safety_factor};
    }
    std::vector<double> load(samples.interior.size());
    for (size_t i = 0; i < load.size(); ++i)
      load[i] = fem::utilisation(structure.per_sample[i], material.tensile_mpa, material.shear_mpa);
    render_stress_image(samples, load, on_seam, *opt.up, hs, out.path("stress.png"));
  }

  // Parts are numbered by id order: file names, labels and messages use these numbers.
  std::vector<std::shared_ptr<const Part>> leaves = found.best.leaves;
  std::sort(leaves.begin(), leaves.end(),
            [](const auto& a, const auto& b) { return a->id < b->id; });
  std::map<int, int> number;
  for (size_t k = 0; k < leaves.size(); ++k) number[leaves[k]->id] = int(k);

  ConnectorPlan plan;
  {
    StageTimer t(report, progress, "connectors");
    plan = plan_connectors({search_grid, samples, found.best, opt.printer, opt.rotate}, spec,
                           opt.anneal);
  }
  report.connector_sites = plan.candidate_sites;
  report.anneal_energy = plan.energy;
  report.interfering_pairs = plan.interfering_pairs;
  report.connector_count = int(plan.connectors.size());
  for (const InterfaceComponent& g : plan.components) {
    report.cuts[g.cut].interfaces.push_back(
        {{g.parts[0], g.parts[1]}, g.area, g.connectors, g.problem});
    if (g.connectors == 0) {
      ++report.components_without_connector;
      if (spec.type != ConnectorType::none)
        progress.warn("cut " + std::to_string(g.cut) + ", interface of parts " +
                      std::to_string(number.at(g.parts[0])) + "/" +
                      std::to_string(number.at(g.parts[1])) + ": no connector: " + g.problem);
    }
  }
  // Every cut face gets "this-partner" debossed.
  std::vector<PartLabel> labels;
  if (opt.labels) {
    StageTimer t(report, progress, "labels");
    LabelSettings ls;
    ls.depth = opt.label_depth;
    labels = place_labels(search_grid, samples, found.best, plan.connectors, spec, number, ls,
                          &report.unlabelled_faces);
  }
  for (const Connector& c : plan.connectors) {
    report.cuts[c.cut].connectors.push_back({connector_type_name(c.type),
                                             c.position,
                                             c.axis,
                                             c.radius,
                                             spec.depth(c.radius),
                                             spec.clearance,
                                             {c.parts[0], c.parts[1]},
                                             c.male_part,
                                             c.component});
    if (c.type == ConnectorType::prism) report.pegs_volume_mm3 += peg_volume(spec, c.radius);
    report.pockets_volume_mm3 += pocket_volume(spec, c.radius, c.type);
  }

  std::vector<vdbops::TriangleMesh> assembled, printables;  // model and print poses
  std::vector<const Part*> part_leaf;  // the leaf of each part (a sliver can mesh empty)
  {
    StageTimer t(report, progress, "parts");
    out.make_dir("parts");
    out.make_dir("assembled");
    // Leaves are independent: remeshed, checked and placed in parallel, written in order.
    struct Finished {
      vdbops::TriangleMesh mesh, printable;
      vdbops::MeshTopology topo;
      Placement place;
      double hollowed = 0, voxel = 0;
      bool unsnapped = false;
    };
    std::vector<Finished> done(leaves.size());
    std::atomic<size_t> finished{0};
    tbb::parallel_for(size_t(0), leaves.size(), [&](size_t k) {
      const Part& leaf = *leaves[k];
      Finished& f = done[k];
      std::vector<vdbops::ShapeEdit> edits = connector_edits(plan.connectors, spec, leaf.id);
      for (const PartLabel& l : labels)
        if (l.part == leaf.id) edits.push_back(label_edit(l.text, l.at));
      std::optional<vdbops::HollowSpec> shell;
      if (opt.hollow_wall > 0)
        shell = hollow_spec(opt.hollow_wall, opt.labels ? opt.label_depth : 0, leaf,
                            plan.connectors, spec);
      f.voxel = part_level_sets ? res.voxel_size : sdf.voxel_size();
      if (part_level_sets && opt.voxel_size <= 0) {
        // Small parts get a finer voxel: 150 across, as a printer-sized part has.
        const vdbops::Box3 cell = part_level_sets->cell_box(leaf.bounds);
        if (!cell.empty()) f.voxel = std::max(0.3, std::min(f.voxel, cell.max_side() / 150));
      }
      const vdbops::SdfGrid near =
          part_level_sets ? part_level_sets->around(leaf.bounds, f.voxel, part_interior_band) : sdf;
      RemeshedPart r =
          remesh_part(near, leaf.bounds, shell ? &*shell : nullptr, edits, opt.adaptivity);
      f.mesh = std::move(r.mesh);
      f.topo = r.topo;
      f.hollowed = r.hollowed_mm3;
      f.unsnapped = r.unsnapped;
      progress.update(double(++finished) / double(leaves.size()));
      if (f.mesh.triangles.empty()) return;
      if (!f.topo.closed_manifold_oriented() || f.topo.signed_volume <= 0) return;
      // (A face with pegs, or with anything else beyond its plane, never goes on the bed.)
      const std::vector<double> areas = cut_face_areas(f.mesh, leaf.bounds, 1e-3 * f.voxel);
      f.place = place_for_print(f.mesh, leaf.bounds, areas, opt.printer, opt.rotate,
                                &leaf.obb.frame.axis);
      f.printable = transformed(f.mesh, f.place);
      const vdbops::MeshTopology placed = settle_to_float(f.printable);
      if (!placed.closed_manifold_oriented()) f.topo = placed;  // reported below
    });
    for (size_t k = 0; k < leaves.size(); ++k) {
      const Part& leaf = *leaves[k];
      Finished& f = done[k];
      if (f.mesh.triangles.empty()) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "part %zu (%.0f mm³ on the search grid) is thinner than the %.2g mm output "
                      "voxel everywhere: not written",
                      k, leaf.volume, f.voxel);
        progress.warn(text);
        continue;
      }
      const vdbops::MeshTopology& topo = f.topo;
      if (!topo.closed_manifold_oriented() || topo.signed_volume <= 0)
        throw std::runtime_error("internal error: part " + std::to_string(k) +
                                 " is not closed, manifold and outward-oriented (" +
                                 std::to_string(topo.boundary_edges) + " boundary, " +
                                 std::to_string(topo.nonmanifold_edges) + " non-manifold edges, " +
                                 std::to_string(topo.nonmanifold_vertices) + " pinched vertices, " +
                                 std::to_string(topo.inconsistent_edges) + " flipped edges, " +
                                 std::to_string(topo.degenerate_faces) + " degenerate faces)");
      if (f.unsnapped)
        progress.warn("part " + std::to_string(k) +
                      ": cut faces left as meshed (within half a voxel of their planes): "
                      "snapping them flat would have made the mesh non-manifold");
      PartReport pr;
      pr.id = leaf.id;
      pr.number = int(k);
      // File numbers are the label numbers (a sliver that meshed empty leaves a gap).
      const std::string name = numbered("part", k);
      for (const PartLabel& l : labels)
        if (l.part == leaf.id) pr.labels.push_back({l.text, l.cut});
      pr.file = "parts/" + name;
      pr.assembled_file = "assembled/" + name;
      write_stl(out.path(pr.file), f.printable);
      RenderView thumb;
      thumb.width = thumb.height = 360;
      thumb.first_colour = k;
      pr.thumbnail = "parts/" + numbered("part", k).replace(7, 4, ".png");
      render_preview({f.printable}, out.path(pr.thumbnail), thumb);
      printables.push_back(std::move(f.printable));
      write_stl(out.path(pr.assembled_file), f.mesh);
      pr.volume_mm3 = topo.signed_volume;
      pr.hollowed_mm3 = f.hollowed;
      pr.voxel_mm = f.voxel;
      pr.box = vdbops::bounds(f.mesh);
      pr.print_size = f.place.print_size;
      pr.rotation = f.place.rows;
      pr.translation = f.place.translation;
      pr.face_down_cut = f.place.face_down < 0
                             ? -1
                             : found.best.cut_above(leaf.id, leaf.bounds[f.place.face_down].plane);
      pr.fits = f.place.fits;
      pr.triangles = f.mesh.triangles.size();
      pr.area_mm2 = vdbops::surface_area(f.mesh);
      const PrintEstimate est =
          estimate_print(pr.volume_mm3, pr.area_mm2, f.place.print_size.z, material.density_g_cm3);
      pr.deposited_cm3 = est.deposited_cm3;
      pr.grams = est.grams;
      pr.filament_m = est.filament_m;
      pr.hours = est.hours;
      pr.closed_manifold = true;
      report.parts_volume_mm3 += pr.volume_mm3;
      report.parts.push_back(pr);
      assembled.push_back(std::move(f.mesh));
      part_leaf.push_back(&leaf);
    }
    for (vdbops::TriangleMesh& pin :
         write_pins(plan, spec, res.voxel_size, opt.printer, out, report))
      printables.push_back(std::move(pin));
    for (PinReport& p : report.pins) {
      const PrintEstimate est = estimate_print(p.volume_mm3, 2 * M_PI * p.radius_mm * p.length_mm,
                                               p.length_mm, material.density_g_cm3);
      p.grams = est.grams;
      p.filament_m = est.filament_m;
      p.hours = est.hours;
    }
  }
  // The file of each printable (parts, then pins), as the report names them.
  std::vector<std::string> files;
  for (const PartReport& p : report.parts) files.push_back(p.file);
  for (const PinReport& p : report.pins) files.push_back(p.file);
  {
    StageTimer t(report, progress, "3mf");
    // parts.3mf: the print-ready parts (and pins) in a row, 10 mm apart, each a named object.
    std::vector<NamedMesh> objects;
    double x = 0;
    for (size_t k = 0; k < printables.size(); ++k) {
      const vdbops::Box3 b = vdbops::bounds(printables[k]);
      objects.push_back({object_name(files[k]), &printables[k], vdbops::Vec3(x - b.lo.x, 0, 0)});
      x += b.size().x + 10;
    }
    write_3mf(out.path("parts.3mf"), objects);
  }
  if (opt.pack) {
    StageTimer t(report, progress, "plates");
    report.plates = write_plates(printables, files, opt.printer, opt.plate_spacing, out);
    report.plate_spacing_mm = opt.plate_spacing;
  }
  {
    StageTimer t(report, progress, "preview");
    // Every picture colours a part by its number, as its thumbnail does.
    RenderView front;
    for (const PartReport& p : report.parts) front.colours.push_back(size_t(p.number));
    if (opt.up) front.up = *opt.up;
    render_preview(assembled, out.path("preview.png"), front);
    // Exploded: each part pushed away from every one of its cut faces.
    const double push = 0.15 * model.box.diagonal();
    std::vector<vdbops::TriangleMesh> exploded;
    for (size_t m = 0; m < assembled.size(); ++m) {
      vdbops::Vec3 shift;
      for (const auto& b : part_leaf[m]->bounds) shift -= b.outward() * push;  // away from the face
      vdbops::TriangleMesh moved = assembled[m];
      for (auto& v : moved.vertices) v += shift;
      exploded.push_back(std::move(moved));
    }
    RenderView side = front;
    side.elevation_deg = 12;  // from nearly level: the gaps between the parts show
    render_preview(exploded, out.path("exploded.png"), side);
  }
  {
    StageTimer t(report, progress, "assembly guide");
    write_assembly_guide(report, assembled, opt.up.value_or(vdbops::Vec3(0, 0, 1)), out);
  }
  progress.finish();
  report.warnings = progress.warnings();
  write_report(out.path("report.json"), report);
  out.commit();
  return report;
}

}  // namespace chopper
