/// @file report.h
/// @brief What a run found and made, and its JSON form (OUTDIR/report.json; schema in README).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vdb_ops/close_holes.h"
#include "vdb_ops/geometry.h"
#include "vdb_ops/mesh_topology.h"

namespace chopper {

struct PartReport {
  int id = 0;                                       ///< BSP node id
  int number = 0;                                   ///< the number in its file name and labels
  std::string file;                                 ///< print pose, relative to OUTDIR
  std::string assembled_file;                       ///< model coordinates
  std::string thumbnail;                            ///< PNG of the print pose
  std::vector<std::pair<std::string, int>> labels;  ///< text, cut index
  double area_mm2 = 0;
  double deposited_cm3 = 0, grams = 0, filament_m = 0, hours = 0;  ///< print_estimate.h
  double volume_mm3 = 0;
  double hollowed_mm3 = 0;                 ///< taken out by --hollow (grid volumes)
  double voxel_mm = 0;                     ///< of the grid the part was meshed from
  vdbops::Box3 box;                        ///< model coordinates
  vdbops::Vec3 print_size;                 ///< mm, in the printer
  std::array<vdbops::Vec3, 3> rotation{};  ///< print ← model, rows
  vdbops::Vec3 translation;
  int face_down_cut = -1;  ///< index into cuts, or −1
  size_t triangles = 0;
  size_t meshed_triangles = 0;  ///< before the surface refinement (0: none ran)
  bool on_input = false;        ///< outer surface snapped onto the input's
  bool clipped_input = false;   ///< it is the input's own triangles, clipped to the part
  std::string why_not_clipped;  ///< closed input, but the snapped surface was kept instead
  double trimmed_mm = 0;        ///< missed the printer by this much, trimmed to fit
  size_t grid_bytes = 0;        ///< its own level set (0: clipped from the model's)
  bool closed_manifold = false;
  bool fits = false;
};

struct ConnectorReport {
  std::string type;             ///< prism, dowel or tongue
  vdbops::Vec3 position, axis;  ///< model mm; axis from parts[0] into parts[1]
  /// tongue: radius is half its widest width, depth its height
  double radius_mm = 0, depth_mm = 0, clearance_mm = 0;
  int parts[2] = {-1, -1};  ///< part ids
  int male_part = -1;       ///< prism, tongue: the part carrying the peg or the tongue
  int component = 0;
  double footprint_mm2 = 0, perimeter_mm = 0;  ///< tongue: its footprint on the cut face
};

struct ComponentReport {
  int parts[2] = {-1, -1};
  double area_mm2 = 0;
  int connectors = 0;
  std::string problem;                               ///< why it has none
  double capacity_shear_n = 0, capacity_pull_n = 0;  ///< joint_capacity.h
  bool loaded = false;  ///< the FEM ran: the load and safety factor below are set
  double load_tension_n = 0, load_shear_n = 0, safety_factor = 0;
};

struct CutStressReport {
  bool present = false;
  double tension_mean = 0, tension_p95 = 0, shear_mean = 0, shear_p95 = 0;  ///< MPa
  double safety_factor = 0;
};

struct CutReport {
  int parent = 0, negative_child = 0, positive_child = 0;
  vdbops::Vec3 normal;
  double offset = 0;
  double area_mm2 = 0;
  int components = 0;
  double seam = 0, connector = 0;
  std::vector<ConnectorReport> connectors;
  std::vector<ComponentReport> interfaces;  ///< cross-section components between leaf pairs
  double structure = 0;                     ///< eq. 5 summand (0 without FEM)
  CutStressReport stress;
  bool fixed = false;  ///< given by the user (--cut)
};

struct GuidanceReport {
  size_t avoid_regions = 0, prefer_regions = 0, paint_files = 0, fixed_cuts = 0;
  size_t avoided_samples = 0, preferred_samples = 0;  ///< search-grid surface samples changed
};

struct PlateItemReport {
  std::string file;     ///< the part or pin, relative to OUTDIR
  double x = 0, y = 0;  ///< mm, the print box's low corner on the bed
  bool turned = false;  ///< turned 90° about z from its print pose
};

struct PlateReport {
  std::string file;  ///< plates/plate_NN.3mf
  std::vector<PlateItemReport> items;
};

/// --verify-fem: the voxel FEM against TetGen's quadratic tetrahedra, cut by cut.
struct FemCheckReport {
  bool ran = false;
  std::string error;
  double surface_voxel_mm = 0, seconds = 0, solve_seconds = 0, max_displacement_mm = 0;
  size_t surface_triangles = 0, tets = 0, nodes = 0, dofs = 0, fixed_nodes = 0;
  int unsupported_pieces = 0;
  struct Cut {
    size_t points = 0;
    CutStressReport voxel, tet;
  };
  std::vector<Cut> cuts;  ///< one per cut
};

struct StructureReport {
  bool ran = false;
  FemCheckReport check;
  vdbops::Vec3 up;
  std::string support;
  double voxel_mm = 0, load_p95 = 0, seconds = 0, residual = 0, max_displacement_mm = 0;
  size_t voxels = 0, dofs = 0, fixed_nodes = 0;
  int levels = 0, iterations = 0, unsupported_pieces = 0;
  bool converged = false;
  double weight = 0;
};

struct PinReport {
  std::string file;
  double grams = 0, filament_m = 0, hours = 0;
  double radius_mm = 0, length_mm = 0, volume_mm3 = 0;
  int connector = 0;  ///< index into the cut's connectors of
  int cut = 0;
};

/// One cut of a tree: its node ids and plane (the runner-ups keep theirs to be drawn and rerun).
struct TreeCut {
  int parent = 0, negative_child = 0, positive_child = 0;
  vdbops::Plane plane;
};

struct TreeTerms {
  double part = 0, util = 0, connector = 0, fragility = 0, seam = 0, symmetry = 0, structure = 0,
         total = 0;
  int parts = 0;
  bool grid = false;          ///< a grid partition
  bool guillotine = false;    ///< a guillotine partition (neither: the beam's)
  std::vector<TreeCut> cuts;  ///< BSP order (runner-ups only)
  size_t fixed_cuts = 0;      ///< the first cuts, the user's --cut planes
  std::string thumbnail;      ///< runner_ups/runner_up_N.png (the page shows up to four)
  std::string command;        ///< the command line that reproduces it
};

struct RunReport {
  std::string version;
  // input
  std::string input_path, input_format;
  vdbops::MeshTopology topology;
  vdbops::Box3 input_box;
  double input_signed_volume = 0;
  size_t repaired_faces = 0;
  vdbops::ClosedHoles closing;  ///< the holes patched before cutting (its mesh is not kept)
  // settings
  vdbops::Vec3 printer;
  std::string units;
  double scale = 1;
  double voxel_size = 0;
  bool voxel_size_auto = true;
  double exterior_band_mm = 0, interior_band_mm = 0;
  std::string sdf_method;
  double model_voxel_size = 0;   ///< the model-wide level set's (search, connectors)
  bool part_grids = false;       ///< parts rebuilt from the triangles at their own voxel
  double surface_tolerance = 0;  ///< mm, --surface-tolerance
  std::string surface_source;    ///< where the parts' outer surfaces come from, and why
  int threads = 0;
  // results
  double model_volume_mm3 = 0;
  double model_area_mm2 = 0;
  size_t active_voxels = 0;
  std::vector<std::pair<std::string, double>> timings;  ///< stage, seconds
  std::vector<PartReport> parts;
  // search
  double search_voxel_size = 0;
  double theta0 = 1;
  size_t occupied_grid_cells = 0;  ///< printer-sized grid cells the model occupies
  int beam_width = 0;
  std::string theta_frame = "part";  ///< Θ in each part's frames, or the model's (SearchParams)
  int search_steps = 0;
  /// The tree chosen: "beam", "grid", "guillotine" or "independent".
  std::string chosen = "beam";
  int beam_parts = 0, grid_parts = 0, guillotine_parts = 0;  ///< best of each at goal (0: none)
  /// The independent search (large models): ran, its parts (0: none at goal), sub-problems,
  /// first-stage trees, objective, seconds of its two stages.
  bool independent_ran = false;
  int independent_parts = 0, independent_subproblems = 0, independent_splits = 0;
  int independent_merged = 0;   ///< first-stage trees combined again with unions searched whole
  int independent_islands = 0;  ///< pieces too far apart to share a part (0: one piece)
  double independent_objective = 0, independent_split_s = 0, independent_sub_s = 0;
  std::optional<TreeTerms> grid_objective;  ///< the best grid partition's terms, for comparison
  std::optional<TreeTerms> guillotine_objective;  ///< the best guillotine partition's terms
  bool search_timed_out = false;  ///< --time-limit stopped the search (the result is its best)
  size_t candidates = 0, connector_evaluations = 0;
  int parts_enumerated = 0;  ///< parts whose candidate cuts were enumerated
  int trees_bounded = 0;     ///< beam trees not grown: they could not beat the best grid partition
  /// Search phases in wall seconds: candidates, selection, extension, grid, guillotine
  /// (SearchStats).
  std::vector<std::pair<std::string, double>> search_phase_seconds;
  std::vector<CutReport> cuts;        ///< BSP order; assembly order is the reverse
  TreeTerms objective;                ///< of the chosen tree
  std::vector<TreeTerms> runner_ups;  ///< the rest of the final beam and the grid partitions
  double parts_volume_mm3 = 0;        ///< Σ part volumes (meshes)
  double symmetry_score = 0;          ///< 0 = no mirror plane found
  vdbops::Vec3 symmetry_normal;
  double symmetry_offset = 0;
  // connectors
  std::string material;
  std::string connector_type;
  double connector_radius_mm = 0, connector_clearance_mm = 0, connector_depth_ratio = 0;
  int connector_count = 0, connector_sites = 0, components_without_connector = 0;
  double anneal_energy = 0;
  int interfering_pairs = 0;
  double pegs_volume_mm3 = 0, pockets_volume_mm3 = 0;  ///< exact, of the connector solids
  std::vector<PinReport> pins;
  std::vector<std::string> unlabelled_faces;  ///< faces with no room for a label, and why
  std::vector<std::string> warnings;          ///< every warning the run printed (or would have)
  StructureReport structure;
  GuidanceReport guidance;
  int max_parts = 0;
  double hollow_wall_mm = 0;        ///< --hollow; 0 = solid parts
  std::vector<PlateReport> plates;  ///< with --pack
  double plate_spacing_mm = 0;
  // pictures and viewer
  vdbops::Vec3 view_up{0, 0, 1};  ///< shown upwards: --up, else guessed (kit/up_guess.h)
  std::string view_up_source;     ///< "--up" or "largest stable base"
  bool viewer = false;            ///< assembly.html has its 3D viewer (viewer/)
  size_t viewer_triangles = 0, viewer_bytes = 0;
  std::string command_line;  ///< the run's own, without its output folder (for reruns)
};

/// Material and time of the whole kit (parts and pins).
struct KitTotals {
  double grams = 0, filament_m = 0, hours = 0;
};
KitTotals kit_totals(const RunReport& report);

/// The whole report as JSON text (what report.json holds; `--json` prints it).
std::string report_json(const RunReport& report);

/// @throws std::runtime_error when the file cannot be written.
void write_report(const std::string& path, const RunReport& report);

/// The "input" object of the report alone (what `chopper-vdb --info` prints).
std::string input_report_json(const RunReport& report);

}  // namespace chopper
