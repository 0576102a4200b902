#include "cli_options.h"

#include <cctype>
#include <cstring>
#include <sstream>

#include "src/errors.h"
#include "src/input/guidance.h"
#include "src/input/material.h"
#include "src/input/mesh_reader.h"
#include "src/input/number_list.h"

namespace po = boost::program_options;

namespace {

vdbops::Vec3 parse_direction(const std::string& text, const std::string& option) {
  const auto v = chopper::parse_number_list(text, 3, option, "a direction X,Y,Z, e.g. 0,0,1");
  const vdbops::Vec3 d(v[0], v[1], v[2]);
  if (!(vdbops::norm(d) > 1e-9))
    throw chopper::InputError(option + " '" + text + "': the direction is zero");
  return vdbops::normalized(d);
}

/// The options in @p vm as INI text for --config: every option of @p visible that has a value,
/// except the ones that are commands rather than settings.
std::string options_as_ini(const po::variables_map& vm, const po::options_description& visible) {
  std::ostringstream out;
  out << "# chopper-vdb " << CHOPPER_VERSION << " options (use with --config)\n";
  for (const auto& o : visible.options()) {
    const std::string key = o->long_name();
    if (key == "help" || key == "version" || key == "info" || key == "config" ||
        key == "print-config" || key == "output" || !vm.count(key))
      continue;
    // Defaults are written as comments: they stay defaults (some mean "derive from another
    // option") and the file shows what was chosen.
    const std::string lead = (vm[key].defaulted() ? "# " : "") + key + " = ";
    const boost::any& v = vm[key].value();
    if (const auto* s = boost::any_cast<std::string>(&v))
      out << lead << *s << '\n';
    else if (const auto* d = boost::any_cast<double>(&v))
      out << lead << *d << '\n';
    else if (const auto* i = boost::any_cast<int>(&v))
      out << lead << *i << '\n';
    else if (const auto* z = boost::any_cast<size_t>(&v))
      out << lead << *z << '\n';
    else if (const auto* u = boost::any_cast<uint64_t>(&v))
      out << lead << *u << '\n';
    else if (const auto* b = boost::any_cast<bool>(&v))
      out << lead << (*b ? "true" : "false") << '\n';
    else if (const auto* l = boost::any_cast<std::vector<std::string>>(&v))
      for (const auto& item : *l) out << lead << item << '\n';
  }
  return out.str();
}

}  // namespace

std::string rerun_command(const std::vector<std::string>& args) {
  std::string out = "chopper-vdb";
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" || a == "--output" || a == "-j" || a == "--threads") {
      ++i;  // and its value
      continue;
    }
    auto joined = [&](const char* shortname, const char* longname) {  // -oDIR, --output=DIR
      return (a.size() > 2 && a.rfind(shortname, 0) == 0 && a[2] != '-') ||
             a.rfind(longname, 0) == 0;
    };
    if (joined("-o", "--output=") || joined("-j", "--threads=") || a == "--force" ||
        a == "--json" || a == "--quiet" || a == "-q")
      continue;
    bool plain = !a.empty();
    for (char c : a) plain &= std::isalnum(static_cast<unsigned char>(c)) || strchr("-_.,/:=@+", c);
    std::string quoted = "'";
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += " " + (plain ? a : quoted + "'");
  }
  return out;
}

CliRequest parse_command_line(int argc, const char* const* argv, const std::string* config_text) {
  CliRequest request;
  chopper::RunOptions& opt = request.options;
  CommonOptions common;
  std::string printer, max_memory, max_file, connector, up, support, labels, search_mode;
  std::vector<std::string> avoid, prefer, cuts;
  bool no_fem = false, print_config = false;
  bool no_rotate = false, keep_holes = false;
  po::options_description visible(
      "Usage: chopper-vdb INPUT --printer XxYxZ -o OUTDIR [options]\n\n"
      "Cuts INPUT (STL, OBJ, PLY, OFF; broken meshes and scans welcome) into parts that fit the\n"
      "printer and writes them, with report.json, into OUTDIR.\n\nOptions");
  // clang-format off
  visible.add_options()
    ("version", "print the version")
    ("info", "print what was read from INPUT (JSON: counts, defects, box) and exit")
    ("printer,p", po::value(&printer), "print volume in mm, e.g. 250x210x210")
    ("output,o", po::value(&opt.output_dir), "output folder (must not exist unless --force)")
    ("units", po::value(&opt.units)->default_value("mm"), "units of INPUT: mm, cm, m, in")
    ("scale", po::value(&opt.scale)->default_value(1.0), "extra scale factor applied to INPUT")
    ("voxel-size", po::value(&opt.voxel_size)->default_value(0.0),
       "level-set voxel size in mm (0 = automatic: max(0.3, min(longest side / 400, smallest "
       "printer side / 150)))")
    ("surface-tolerance", po::value(&opt.surface_tolerance)->default_value(0.01, "0.01"),
       "mm: a closed input's parts are its own triangles, clipped; a part that cannot be, and "
       "an open input where trusted, is snapped onto the input and simplified within this "
       "distance (0 = the level set's surface as meshed)")
    ("interior-band", po::value(&opt.interior_band_mm)->default_value(0.0),
       "mm of true distance kept inside the surface (0 = 3 voxels)")
    ("adaptivity", po::value(&opt.adaptivity)->default_value(0.001),
       "remesh adaptivity 0..1 (0 = uniform voxels; the default merges flat cut faces and "
       "nearly flat surface; more = fewer triangles, less detail)")
    ("keep-holes", po::bool_switch(&keep_holes),
       "leave an open scan's holes to the level set (a smooth winding-number surface, and the "
       "snapped path) instead of patching small ones and cutting the scan exactly")
    ("no-rotate", po::bool_switch(&no_rotate), "parts must fit the printer in model orientation")
    ("max-memory", po::value(&max_memory), "memory budget for the level set, e.g. 8G (default: half the RAM)")
    ("max-file-size", po::value(&max_file), "refuse input files larger than this (default 4G)")
    ("beam-width,b", po::value(&opt.beam_width)->default_value(4), "beam width of the search")
    ("search-mode", po::value(&search_mode)->default_value("auto"),
       "auto: also search part by part (independent sub-searches) above 32 printer volumes; "
       "always: above 8; never")
    ("plane-spacing", po::value(&opt.plane_spacing)->default_value(5.0), "mm between candidate cut offsets")
    ("diversity", po::value(&opt.diversity)->default_value(0.1, "0.1"),
       "RMS plane distance (x printer diagonal) that makes two cuts different")
    ("search-voxels", po::value(&opt.search_voxels)->default_value(160.0),
       "search-grid voxels along the model's longest side")
    ("connector", po::value(&connector)->default_value("prism"),
       "connector type: prism (pentagonal peg + pocket), dowel (pockets + separate pins), none")
    ("connector-size", po::value(&opt.connector.radius)->default_value(0.0),
       "mm, connector circumradius (0 = printer min side / 40, 2..6); smaller sections get smaller ones")
    ("connector-depth", po::value(&opt.connector_depth)->default_value(0.0),
       "mm the connector reaches into each part (0 = 2 x size)")
    ("clearance", po::value(&opt.connector.clearance)->default_value(-1.0, "from --material"),
       "mm of play, radial and at the pocket bottom (calibrate with `chopper-vdb fit-test`)")
    ("material", po::value(&opt.material)->default_value("pla"),
       "pla (clearance 0.2), petg (0.25), abs (0.25), resin (0.1)")
    ("anneal-init", po::value(&opt.anneal.init_iterations)->default_value(15000),
       "zero-temperature iterations of connector placement")
    ("anneal-iterations", po::value(&opt.anneal.iterations)->default_value(300000),
       "simulated-annealing iterations of connector placement (linear cooling)")
    ("seed", po::value(&opt.anneal.seed)->default_value(1), "random seed of connector placement")
    ("labels", po::value(&labels)->default_value("deboss"),
       "deboss: sink \"N-M\" (this part, its partner) into every cut face; none: no labels")
    ("label-depth", po::value(&opt.label_depth)->default_value(0.6, "0.6"), "mm the labels are sunk")
    ("hollow", po::value(&opt.hollow_wall)->default_value(0.0),
       "WALL_MM: make each part a closed shell with walls this thick, solid under its cut faces "
       "and around its connectors (0 = solid parts)")
    ("avoid", po::value(&avoid)->composing(),
       "seams should not run here: sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1 (INPUT's coordinates) "
       "or a file of such lines; repeatable")
    ("prefer", po::value(&prefer)->composing(), "seams should run here; same forms as --avoid")
    ("paint", po::value(&opt.paint)->composing(),
       "PLY with vertex colours over the model: red = avoid, green = prefer; repeatable")
    ("cut", po::value(&cuts)->composing(),
       "NX,NY,NZ,D: a fixed cut on the plane n.x = D (INPUT's units) through every part it "
       "crosses, or NX,NY,NZ,D@NODE through part NODE (a BSP node id) only; the search "
       "continues from the fixed cuts; repeatable")
    ("max-parts", po::value(&opt.max_parts)->default_value(0),
       "fail (exit 2) if no partition into at most N parts is found (0 = no limit)")
    ("pack", po::bool_switch(&opt.pack), "arrange the parts onto build plates: plates/plate_NN.3mf")
    ("plate-spacing", po::value(&opt.plate_spacing)->default_value(5.0), "mm between parts on a plate")
    ("w-part", po::value(&opt.weights.part)->default_value(1.0), "weight of f_part")
    ("w-util", po::value(&opt.weights.util)->default_value(0.05, "0.05"), "weight of f_util")
    ("w-connector", po::value(&opt.weights.connector)->default_value(1.0), "weight of f_connector")
    ("w-fragility", po::value(&opt.weights.fragility)->default_value(1.0), "weight of f_fragility")
    ("w-seam", po::value(&opt.weights.seam)->default_value(0.1, "0.1"), "weight of f_seam")
    ("w-symmetry", po::value(&opt.weights.symmetry)->default_value(0.25, "0.25"), "weight of f_symmetry")
    ("w-structure", po::value(&opt.structure_weight)->default_value(-1.0, "0.25 with --up"),
       "weight of f_structure (the FEM stress on the cuts)")
    ("up", po::value(&up), "X,Y,Z: the model's upright direction; runs the FEM under gravity along -up")
    ("no-fem", po::bool_switch(&no_fem), "skip the stress analysis even with --up")
    ("support", po::value(&support)->default_value("lowest"),
       "FEM supports: lowest (lowest 5% of surface nodes, >= 20) or plane (all nodes at the lowest level)")
    ("fem-max-voxels", po::value(&opt.fem_max_voxels)->default_value(1000000),
       "FEM voxel budget; beyond it the FEM grid is coarsened 2x per axis")
    ("verify-fem", po::bool_switch(&opt.verify_fem),
       "check the voxel FEM: solve the same problem on TetGen's quadratic tetrahedra of the "
       "model and report both stresses on every cut (with --up)")
    ("time-limit", po::value(&opt.time_limit_s)->default_value(0.0),
       "seconds: stop the search there and write its best finished partition, or exit 3 if it "
       "has none (0 = no limit)")
    ("print-config", po::bool_switch(&print_config),
       "print the effective options as a --config file and exit");
  // clang-format on
  visible.add(common_options(common, "print report.json to stdout as well", true));
  po::options_description all;
  all.add(visible).add_options()("input", po::value(&opt.input));
  po::positional_options_description pos;
  pos.add("input", 1);

  {
    po::variables_map vm;
    parse_with_config(argc, argv, all, pos, vm, config_text);
    opt.command_line = rerun_command(std::vector<std::string>(argv + 1, argv + argc));
    request.quiet = common.quiet;
    request.json = common.json;
    opt.overwrite = common.force;
    opt.threads = common.threads;
    if (vm.count("help")) {
      std::ostringstream text;
      text << visible << '\n';
      request.action = CliRequest::Action::print;
      request.text = text.str();
      return request;
    }
    if (print_config) {
      request.action = CliRequest::Action::print;
      request.text = options_as_ini(vm, visible);
      return request;
    }
    if (vm.count("version")) {
      request.action = CliRequest::Action::print;
      request.text = std::string("chopper-vdb ") + CHOPPER_VERSION + "\n";
      return request;
    }
    if (opt.input.empty()) throw chopper::InputError("no INPUT mesh given (see --help)");
    if (vm.count("info")) {
      request.action = CliRequest::Action::info;
      return request;
    }
    if (printer.empty()) throw chopper::InputError("--printer XxYxZ is required (see --help)");
    if (opt.output_dir.empty()) throw chopper::InputError("-o OUTDIR is required (see --help)");
    opt.printer = chopper::parse_printer(printer);
    opt.rotate = !no_rotate;
    opt.close_holes = !keep_holes;
    opt.connector.type = chopper::parse_connector_type(connector);
    if (!up.empty()) opt.up = parse_direction(up, "--up");
    opt.fem = !no_fem;
    if (search_mode == "auto")
      opt.search_mode = chopper::IndependentMode::automatic;
    else if (search_mode == "always")
      opt.search_mode = chopper::IndependentMode::always;
    else if (search_mode == "never")
      opt.search_mode = chopper::IndependentMode::never;
    else
      throw chopper::InputError("--search-mode '" + search_mode +
                                "': expected auto, always or never");
    if (support == "lowest")
      opt.support = fem::Support::lowest;
    else if (support == "plane")
      opt.support = fem::Support::plane;
    else
      throw chopper::InputError("--support '" + support + "': expected lowest or plane");
    if (opt.verify_fem && (!opt.up || !opt.fem))
      throw chopper::InputError(
          "--verify-fem checks the FEM, which runs with --up (and without --no-fem)");
    if (opt.fem_max_voxels < 1000)
      throw chopper::InputError("--fem-max-voxels must be at least 1000");
    chopper::material_preset(opt.material);  // validates the name before any work
    if (!(opt.connector.radius >= 0) || opt.connector.radius > 50)
      throw chopper::InputError("--connector-size must be between 0 (automatic) and 50 mm");
    if (!(opt.connector_depth >= 0) || opt.connector_depth > 100)
      throw chopper::InputError("--connector-depth must be between 0 (automatic) and 100 mm");
    if (vm["clearance"].defaulted() == false &&
        !(opt.connector.clearance >= 0 && opt.connector.clearance <= 2))
      throw chopper::InputError("--clearance must be between 0 and 2 mm");
    if (opt.anneal.init_iterations < 0 || opt.anneal.iterations < 0)
      throw chopper::InputError("--anneal-init and --anneal-iterations must be >= 0");
    if (!max_memory.empty()) opt.max_memory_bytes = parse_bytes(max_memory, "--max-memory");
    if (!max_file.empty()) opt.max_file_bytes = parse_bytes(max_file, "--max-file-size");
    if (opt.voxel_size < 0 || !std::isfinite(opt.voxel_size))
      throw chopper::InputError("--voxel-size must be positive (or 0 for automatic)");
    if (opt.threads < 0) throw chopper::InputError("--threads must be 0 or more");
    if (!(opt.surface_tolerance >= 0 && opt.surface_tolerance <= 1))
      throw chopper::InputError("--surface-tolerance must be 0 (off) to 1 mm");
    if (!(opt.time_limit_s >= 0 && opt.time_limit_s < 1e7))
      throw chopper::InputError("--time-limit must be 0 (none) or a number of seconds");
    if (opt.beam_width < 1 || opt.beam_width > 64)
      throw chopper::InputError("--beam-width must be between 1 and 64");
    if (!(opt.plane_spacing > 0)) throw chopper::InputError("--plane-spacing must be positive");
    if (!(opt.search_voxels >= 16 && opt.search_voxels <= 1024))
      throw chopper::InputError("--search-voxels must be between 16 and 1024");
    if (!(opt.diversity >= 0)) throw chopper::InputError("--diversity must be >= 0");
    for (double w :
         {opt.weights.part, opt.weights.util, opt.weights.connector, opt.weights.fragility,
          opt.weights.seam, opt.weights.symmetry, std::max(0.0, opt.structure_weight)})
      if (!(w >= 0)) throw chopper::InputError("objective weights (--w-*) must be >= 0");
    if (!(opt.interior_band_mm >= 0)) throw chopper::InputError("--interior-band must be >= 0");
    if (!(opt.adaptivity >= 0 && opt.adaptivity <= 1))
      throw chopper::InputError("--adaptivity must be between 0 and 1");
    if (labels == "deboss")
      opt.labels = true;
    else if (labels == "none")
      opt.labels = false;
    else
      throw chopper::InputError("--labels '" + labels + "': expected deboss or none");
    if (!(opt.label_depth >= 0.2 && opt.label_depth <= 5))
      throw chopper::InputError("--label-depth must be between 0.2 and 5 mm");
    if (!(opt.hollow_wall == 0 || (opt.hollow_wall >= 0.8 && opt.hollow_wall <= 50)))
      throw chopper::InputError("--hollow must be 0 (solid) or a wall of 0.8 to 50 mm");
    for (const auto& a : avoid)
      for (const auto& r : chopper::parse_seam_regions(a, "--avoid")) opt.avoid.push_back(r);
    for (const auto& a : prefer)
      for (const auto& r : chopper::parse_seam_regions(a, "--prefer")) opt.prefer.push_back(r);
    for (const auto& c : cuts) {
      // NX,NY,NZ,D or NX,NY,NZ,D@NODE: the plane, and the BSP node it cuts (the runner-ups'
      // command lines replay their trees this way).
      const size_t at = c.find('@');
      const auto v = chopper::parse_number_list(c.substr(0, at), 4, "--cut", "NX,NY,NZ,D");
      const vdbops::Vec3 n(v[0], v[1], v[2]);
      if (!(vdbops::norm(n) > 1e-9))
        throw chopper::InputError("--cut '" + c + "': the normal is zero");
      int node = -1;
      if (at != std::string::npos) {
        const auto id = chopper::parse_number_list(c.substr(at + 1), 1, "--cut", "NX,NY,NZ,D@NODE");
        if (!(id[0] >= 0 && id[0] < 1e6 && id[0] == std::floor(id[0])))
          throw chopper::InputError("--cut '" + c + "': NODE must be a part id (0, 1, 2, ...)");
        node = int(id[0]);
      }
      opt.cuts.push_back({{vdbops::normalized(n), v[3] / vdbops::norm(n)}, node});
    }
    if (opt.max_parts < 0) throw chopper::InputError("--max-parts must be 0 (no limit) or more");
    if (!(opt.plate_spacing >= 0 && opt.plate_spacing <= 100))
      throw chopper::InputError("--plate-spacing must be between 0 and 100 mm");
    return request;
  }
}
