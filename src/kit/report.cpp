#include "report.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace chopper {
namespace {

nlohmann::json vec(const vdbops::Vec3& v) {
  return {v.x, v.y, v.z};
}
nlohmann::json box(const vdbops::Box3& b) {
  return {{"min", vec(b.lo)}, {"max", vec(b.hi)}};
}

/// null: the file was closed already, or --keep-holes.
nlohmann::json closing_json(const vdbops::ClosedHoles& c) {
  if (!c.repaired() && c.why_not.empty()) return nullptr;
  return {{"closed", c.why_not.empty()},
          {"why_not", c.why_not},
          {"holes", c.holes},
          {"cracks_zipped", c.zipped},
          {"rim_vertices_welded", c.welded},
          {"flat_faces_dropped", c.dropped},
          {"largest_hole_edges", c.largest_loop},
          {"patch_triangles", c.patch_triangles},
          {"patch_area_mm2", c.patch_area_mm2},
          {"split_vertices", c.split_vertices},
          {"turned_faces", c.flipped_faces}};
}

nlohmann::json input_json(const RunReport& r) {
  const auto& t = r.topology;
  return {{"file", r.input_path},
          {"format", r.input_format},
          {"triangles", t.triangles},
          {"vertices", t.vertices},
          {"bounding_box_mm", box(r.input_box)},
          {"boundary_edges", t.boundary_edges},
          {"nonmanifold_edges", t.nonmanifold_edges},
          {"inconsistent_orientation_edges", t.inconsistent_edges},
          {"nonmanifold_vertices", t.nonmanifold_vertices},
          {"degenerate_faces", t.degenerate_faces},
          {"duplicate_faces", t.duplicate_faces},
          {"shells", t.shells},
          {"closed", t.closed()},
          {"signed_volume_mm3", r.input_signed_volume},
          {"repaired_face_records", r.repaired_faces},
          {"closed_holes", closing_json(r.closing)}};
}

nlohmann::json stress_json(const CutStressReport& s) {
  if (!s.present) return nullptr;
  return {{"tension_mean_mpa", s.tension_mean},
          {"tension_p95_mpa", s.tension_p95},
          {"shear_mean_mpa", s.shear_mean},
          {"shear_p95_mpa", s.shear_p95},
          {"safety_factor", s.safety_factor}};
}

/// tet / voxel, or null where the voxel value is 0.
nlohmann::json ratio(double tet, double voxel) {
  return voxel > 0 ? nlohmann::json(tet / voxel) : nlohmann::json(nullptr);
}

nlohmann::json fem_check_json(const FemCheckReport& c) {
  if (!c.ran) return nullptr;
  nlohmann::json cuts = nlohmann::json::array();
  for (size_t k = 0; k < c.cuts.size(); ++k) {
    const auto& x = c.cuts[k];
    cuts.push_back({{"cut", k},
                    {"points", x.points},
                    {"voxel", stress_json(x.voxel)},
                    {"tetrahedral", stress_json(x.tet)},
                    {"tension_p95_ratio", ratio(x.tet.tension_p95, x.voxel.tension_p95)},
                    {"shear_p95_ratio", ratio(x.tet.shear_p95, x.voxel.shear_p95)}});
  }
  return {{"error", c.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.error)},
          {"surface_voxel_mm", c.surface_voxel_mm},
          {"surface_triangles", c.surface_triangles},
          {"tetrahedra", c.tets},
          {"element", "10-node quadratic tetrahedron"},
          {"nodes", c.nodes},
          {"dofs", c.dofs},
          {"fixed_nodes", c.fixed_nodes},
          {"unsupported_pieces", c.unsupported_pieces},
          {"max_displacement_mm", c.max_displacement_mm},
          {"solve_seconds", c.solve_seconds},
          {"seconds", c.seconds},
          {"cuts", cuts}};
}

}  // namespace

std::string input_report_json(const RunReport& report) {
  return input_json(report).dump(2);
}

KitTotals kit_totals(const RunReport& r) {
  KitTotals t;
  auto add = [&](double g, double m, double h) {
    t.grams += g;
    t.filament_m += m;
    t.hours += h;
  };
  for (const auto& p : r.parts) add(p.grams, p.filament_m, p.hours);
  for (const auto& p : r.pins) add(p.grams, p.filament_m, p.hours);
  return t;
}

std::string report_json(const RunReport& r) {
  nlohmann::json j;
  j["chopper_vdb_version"] = r.version;
  j["input"] = input_json(r);
  j["settings"] = {{"printer_mm", vec(r.printer)},
                   {"units", r.units},
                   {"scale", r.scale},
                   {"voxel_size_mm", r.voxel_size},
                   {"voxel_size_auto", r.voxel_size_auto},
                   {"exterior_band_mm", r.exterior_band_mm},
                   {"interior_band_mm", r.interior_band_mm},
                   {"threads", r.threads}};
  j["level_set"] = {{"method", r.sdf_method},
                    {"voxel_size_mm", r.model_voxel_size},
                    {"part_grids", !r.part_grids ? "clipped from this grid"
                                   : r.sdf_method == "winding-number"
                                       ? "per part, from the surface along the crossing"
                                       : "per part, from the triangles"},
                    {"volume_mm3", r.model_volume_mm3},
                    {"area_mm2", r.model_area_mm2},
                    {"active_voxels", r.active_voxels}};
  j["surface"] = {{"tolerance_mm", r.surface_tolerance}, {"outer_surface", r.surface_source}};
  nlohmann::json timings = nlohmann::json::object();
  double total = 0;
  for (const auto& [stage, secs] : r.timings) {
    timings[stage] = secs;
    total += secs;
  }
  timings["total"] = total;
  if (!r.search_phase_seconds.empty()) {
    nlohmann::json phases = nlohmann::json::object();
    for (const auto& [name, seconds] : r.search_phase_seconds) phases[name] = seconds;
    timings["search phases"] = phases;
  }
  j["timings_s"] = timings;
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& p : r.parts) {
    nlohmann::json labels = nlohmann::json::array();
    for (const auto& [text, cut] : p.labels) labels.push_back({{"text", text}, {"cut", cut}});
    parts.push_back(
        {{"id", p.id},
         {"number", p.number},
         {"labels", labels},
         {"area_mm2", p.area_mm2},
         {"estimate",
          {{"deposited_cm3", p.deposited_cm3},
           {"grams", p.grams},
           {"filament_m", p.filament_m},
           {"hours", p.hours}}},
         {"file", p.file},
         {"assembled_file", p.assembled_file},
         {"thumbnail", p.thumbnail},
         {"volume_mm3", p.volume_mm3},
         {"hollowed_mm3", p.hollowed_mm3},
         {"voxel_size_mm", p.voxel_mm},
         {"bounding_box_mm", box(p.box)},
         {"print_size_mm", vec(p.print_size)},
         {"print_from_model",
          {{"rotation_rows", {vec(p.rotation[0]), vec(p.rotation[1]), vec(p.rotation[2])}},
           {"translation_mm", vec(p.translation)}}},
         {"face_down_cut", p.face_down_cut},
         {"fits_printer", p.fits},
         {"triangles", p.triangles},
         {"surface",
          {{"meshed_triangles", p.meshed_triangles},
           {"on_input", p.on_input},
           {"clipped_input", p.clipped_input},
           {"why_not_clipped", p.why_not_clipped},
           {"trimmed_to_fit_mm", p.trimmed_mm},
           {"level_set_mb", double(p.grid_bytes) / 1e6}}},
         {"closed_manifold", p.closed_manifold}});
  }
  j["parts"] = parts;
  const KitTotals t = kit_totals(r);
  j["totals"] = {{"parts", r.parts.size()},    {"pins", r.pins.size()}, {"grams", t.grams},
                 {"filament_m", t.filament_m}, {"hours", t.hours},      {"material", r.material},
                 {"plates", r.plates.size()}};
  j["unlabelled_faces"] = r.unlabelled_faces;
  j["warnings"] = r.warnings;
  j["view"] = {{"up", vec(r.view_up)},
               {"up_source", r.view_up_source},
               {"viewer", r.viewer ? nlohmann::json{{"triangles", r.viewer_triangles},
                                                    {"bytes", r.viewer_bytes},
                                                    {"page", "assembly.html"}}
                                   : nlohmann::json(nullptr)}};
  double hollowed = 0;
  for (const PartReport& p : r.parts) hollowed += p.hollowed_mm3;
  j["hollow"] =
      r.hollow_wall_mm > 0
          ? nlohmann::json{{"wall_mm", r.hollow_wall_mm},
                           {"removed_mm3", hollowed},
                           {"removed_fraction", hollowed / (r.parts_volume_mm3 + hollowed)}}
          : nlohmann::json(nullptr);
  auto terms = [](const TreeTerms& t) {
    return nlohmann::json{
        {"parts", t.parts},           {"f_part", t.part},           {"f_util", t.util},
        {"f_connector", t.connector}, {"f_fragility", t.fragility}, {"f_seam", t.seam},
        {"f_symmetry", t.symmetry},   {"f_structure", t.structure}, {"total", t.total}};
  };
  auto runner_up = [&](const TreeTerms& t) {
    nlohmann::json j = terms(t);
    nlohmann::json cuts = nlohmann::json::array();
    for (const TreeCut& c : t.cuts)
      cuts.push_back({{"parent", c.parent},
                      {"negative_child", c.negative_child},
                      {"positive_child", c.positive_child},
                      {"normal", vec(c.plane.normal)},
                      {"offset_mm", c.plane.offset}});
    j["grid"] = t.grid;
    j["guillotine"] = t.guillotine;
    j["cuts"] = cuts;
    j["thumbnail"] = t.thumbnail.empty() ? nlohmann::json(nullptr) : nlohmann::json(t.thumbnail);
    j["command"] = t.command;
    return j;
  };
  nlohmann::json cuts = nlohmann::json::array();
  for (const auto& c : r.cuts) {
    nlohmann::json conns = nlohmann::json::array(), comps = nlohmann::json::array();
    for (const auto& k : c.connectors) {
      conns.push_back(
          {{"type", k.type},
           {"position_mm", vec(k.position)},
           {"axis", vec(k.axis)},
           {"radius_mm", k.radius_mm},
           {"depth_mm", k.depth_mm},
           {"clearance_mm", k.clearance_mm},
           {"parts", {k.parts[0], k.parts[1]}},
           {"male_part", k.male_part >= 0 ? nlohmann::json(k.male_part) : nlohmann::json(nullptr)},
           {"interface", k.component}});
      if (k.type == "tongue")
        conns.back()["tongue"] = {{"footprint_mm2", k.footprint_mm2},
                                  {"perimeter_mm", k.perimeter_mm},
                                  {"width_mm", 2 * k.radius_mm},
                                  {"height_mm", k.depth_mm}};
    }
    for (const auto& g : c.interfaces)
      comps.push_back(
          {{"parts", {g.parts[0], g.parts[1]}},
           {"area_mm2", g.area_mm2},
           {"connectors", g.connectors},
           {"problem", g.problem.empty() ? nlohmann::json(nullptr) : nlohmann::json(g.problem)},
           {"capacity_n", {{"shear", g.capacity_shear_n}, {"pull_out", g.capacity_pull_n}}},
           {"load_n", g.loaded
                          ? nlohmann::json{{"tension", g.load_tension_n}, {"shear", g.load_shear_n}}
                          : nlohmann::json(nullptr)},
           {"safety_factor", g.loaded && g.safety_factor < 1e9 ? nlohmann::json(g.safety_factor)
                                                               : nlohmann::json(nullptr)}});
    cuts.push_back({{"parent", c.parent},
                    {"negative_child", c.negative_child},
                    {"positive_child", c.positive_child},
                    {"normal", vec(c.normal)},
                    {"offset_mm", c.offset},
                    {"area_mm2", c.area_mm2},
                    {"components", c.components},
                    {"seam", c.seam},
                    {"connector", c.connector},
                    {"structure", c.structure},
                    {"stress", stress_json(c.stress)},
                    {"fixed", c.fixed},
                    {"interfaces", comps},
                    {"connectors", conns}});
  }
  nlohmann::json pins = nlohmann::json::array();
  for (const auto& p : r.pins)
    pins.push_back(
        {{"file", p.file},
         {"estimate", {{"grams", p.grams}, {"filament_m", p.filament_m}, {"hours", p.hours}}},
         {"radius_mm", p.radius_mm},
         {"length_mm", p.length_mm},
         {"volume_mm3", p.volume_mm3},
         {"cut", p.cut},
         {"connector", p.connector}});
  const auto& st = r.structure;
  j["structure"] = st.ran ? nlohmann::json{{"up", vec(st.up)},
                                           {"support", st.support},
                                           {"weight", st.weight},
                                           {"fem_voxel_mm", st.voxel_mm},
                                           {"fem_voxels", st.voxels},
                                           {"dofs", st.dofs},
                                           {"multigrid_levels", st.levels},
                                           {"cg_iterations", st.iterations},
                                           {"relative_residual", st.residual},
                                           {"converged", st.converged},
                                           {"seconds", st.seconds},
                                           {"fixed_nodes", st.fixed_nodes},
                                           {"unsupported_pieces", st.unsupported_pieces},
                                           {"max_displacement_mm", st.max_displacement_mm},
                                           {"load_p95", st.load_p95},
                                           {"image", "stress.png"},
                                           {"verify_fem", fem_check_json(st.check)}}
                          : nlohmann::json(nullptr);
  j["connectors"] = {{"type", r.connector_type},
                     {"material", r.material},
                     {"radius_mm", r.connector_radius_mm},
                     {"depth_ratio", r.connector_depth_ratio},
                     {"clearance_mm", r.connector_clearance_mm},
                     {"count", r.connector_count},
                     {"candidate_sites", r.connector_sites},
                     {"interfaces_without_connector", r.components_without_connector},
                     {"annealing_energy", r.anneal_energy},
                     {"interfering_pairs", r.interfering_pairs},
                     {"pegs_volume_mm3", r.pegs_volume_mm3},
                     {"pockets_volume_mm3", r.pockets_volume_mm3},
                     {"pins", pins}};
  nlohmann::json runner = nlohmann::json::array();
  for (const auto& t : r.runner_ups) runner.push_back(runner_up(t));
  j["search"] = {
      {"search_voxel_size_mm", r.search_voxel_size},
      {"theta0", r.theta0},
      {"occupied_grid_cells", r.occupied_grid_cells},
      {"beam_width", r.beam_width},
      {"theta_frame", r.theta_frame},
      {"steps", r.search_steps},
      {"chosen", r.chosen},
      {"beam_parts", r.beam_parts},
      {"grid_parts", r.grid_parts},
      {"grid_objective", r.grid_objective ? terms(*r.grid_objective) : nlohmann::json(nullptr)},
      {"guillotine_parts", r.guillotine_parts},
      {"guillotine_objective",
       r.guillotine_objective ? terms(*r.guillotine_objective) : nlohmann::json(nullptr)},
      {"independent", r.independent_ran
                          ? nlohmann::json{{"parts", r.independent_parts},
                                           {"subproblems", r.independent_subproblems},
                                           {"first_stage_trees", r.independent_splits},
                                           {"merged_trees", r.independent_merged},
                                           {"islands", r.independent_islands},
                                           {"objective", r.independent_objective},
                                           {"seconds",
                                            {{"first_stage", r.independent_split_s},
                                             {"subproblems", r.independent_sub_s}}}}
                          : nlohmann::json(nullptr)},
      {"timed_out", r.search_timed_out},
      {"candidates", r.candidates},
      {"parts_enumerated", r.parts_enumerated},
      {"connector_evaluations", r.connector_evaluations},
      {"trees_bounded", r.trees_bounded},
      {"objective", terms(r.objective)},
      {"runner_ups", runner},
      {"parts_volume_mm3", r.parts_volume_mm3},
      {"symmetry_plane", r.symmetry_score > 0 ? nlohmann::json{{"normal", vec(r.symmetry_normal)},
                                                               {"offset_mm", r.symmetry_offset},
                                                               {"score", r.symmetry_score}}
                                              : nlohmann::json(nullptr)}};
  const auto& g = r.guidance;
  j["guidance"] = {
      {"avoid_regions", g.avoid_regions},
      {"prefer_regions", g.prefer_regions},
      {"paint_files", g.paint_files},
      {"fixed_cuts", g.fixed_cuts},
      {"avoided_samples", g.avoided_samples},
      {"preferred_samples", g.preferred_samples},
      {"max_parts", r.max_parts > 0 ? nlohmann::json(r.max_parts) : nlohmann::json(nullptr)}};
  nlohmann::json plates = nlohmann::json::array();
  for (const auto& p : r.plates) {
    nlohmann::json items = nlohmann::json::array();
    for (const auto& i : p.items)
      items.push_back({{"file", i.file}, {"x_mm", i.x}, {"y_mm", i.y}, {"turned", i.turned}});
    plates.push_back({{"file", p.file}, {"items", items}});
  }
  j["plates"] = r.plates.empty()
                    ? nlohmann::json(nullptr)
                    : nlohmann::json{{"spacing_mm", r.plate_spacing_mm}, {"plates", plates}};
  j["tree"] = {{"cuts", cuts},
               {"assembly_order", "reverse of cuts: join the children of the last cut first"}};
  return j.dump(2);
}

void write_report(const std::string& path, const RunReport& r) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot create file");
  out << report_json(r) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace chopper
