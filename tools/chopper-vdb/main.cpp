// chopper-vdb: cut a model that is too big for a 3D printer into printable parts.
// A thin main: parse the command line into RunOptions, run the pipeline (or the batch or
// fit-test subcommands), map errors to exit codes (exit_codes.h).
#include <tbb/global_control.h>
#include <cstdio>
#include <iostream>
#include <vector>

#include <boost/program_options.hpp>

#include "batch.h"
#include "cli_options.h"
#include "exit_codes.h"
#include "src/errors.h"
#include "src/fit_test.h"
#include "src/pipeline.h"
#include "src/stop_request.h"

namespace po = boost::program_options;

namespace {

/// `chopper-vdb fit-test -o DIR`: the clearance calibration coupon.
int fit_test_main(int argc, char** argv) {
  chopper::FitTestOptions opt;
  std::string connector, clearances, material;
  double depth = 0;
  po::options_description visible(
      "Usage: chopper-vdb fit-test -o OUTDIR [options]\n\n"
      "Writes a coupon to calibrate --clearance: a male (peg tab or dowel pin) and a bar of\n"
      "pockets, each labelled with its clearance in mm.\n\nOptions");
  // clang-format off
  visible.add_options()
    ("help,h", "show this help")
    ("output,o", po::value(&opt.output_dir), "output folder (must not exist unless --force)")
    ("connector", po::value(&connector)->default_value("prism"), "prism or dowel")
    ("connector-size", po::value(&opt.spec.radius)->default_value(3.75), "mm, connector circumradius")
    ("connector-depth", po::value(&depth)->default_value(0.0), "mm into each part (0 = 2 x size)")
    ("clearances", po::value(&clearances)->default_value("0.1,0.15,0.2,0.25,0.3,0.35,0.4"),
       "mm, comma-separated, one pocket each")
    ("voxel-size", po::value(&opt.voxel_size)->default_value(0.0), "mm (0 = size / 25, at most 0.15)")
    ("force", po::bool_switch(&opt.overwrite), "replace OUTDIR if it exists");
  // clang-format on
  po::variables_map vm;
  for (int i = 1; i < argc; ++i) reject_placeholders(argv[i], "argument " + std::to_string(i));
  po::store(po::command_line_parser(argc, argv).options(visible).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << visible << '\n';
    return kExitOk;
  }
  if (opt.output_dir.empty()) throw chopper::InputError("fit-test: -o OUTDIR is required");
  opt.spec.type = chopper::parse_connector_type(connector);
  if (!(opt.spec.radius >= 1 && opt.spec.radius <= 50))
    throw chopper::InputError("--connector-size must be between 1 and 50 mm");
  if (!(depth >= 0 && depth <= 100))
    throw chopper::InputError("--connector-depth must be between 0 and 100 mm");
  if (depth > 0) opt.spec.depth_ratio = depth / opt.spec.radius;
  if (!(opt.voxel_size >= 0 && opt.voxel_size <= 1))
    throw chopper::InputError("--voxel-size must be 0..1 mm");
  opt.clearances = chopper::parse_clearances(clearances);
  const chopper::FitTestResult r = chopper::write_fit_test(opt);
  for (const auto& f : r.files) std::cout << opt.output_dir << '/' << f << '\n';
  return kExitOk;
}

/// The end-of-run table on stderr: every part with its size and estimate, then the totals.
void print_summary(const chopper::RunReport& r, const std::string& dir) {
  std::fprintf(stderr, "\n%-24s %-22s %8s %7s  %s\n", "file", "print size (mm)", "grams", "hours",
               "labels");
  for (const auto& p : r.parts) {
    std::string labels;
    for (const auto& [text, cut] : p.labels) labels += (labels.empty() ? "" : " ") + text;
    char size[64];
    std::snprintf(size, sizeof size, "%.0f x %.0f x %.0f", p.print_size.x, p.print_size.y,
                  p.print_size.z);
    std::fprintf(stderr, "%-24s %-22s %8.1f %7.1f  %s\n", p.file.c_str(), size, p.grams, p.hours,
                 labels.c_str());
  }
  const chopper::KitTotals t = chopper::kit_totals(r);
  std::fprintf(
      stderr,
      "\n%zu part%s, %zu pin%s, %d connector%s (%s); about %.0f g, %.1f m of 1.75 mm %s, %.1f h\n",
      r.parts.size(), r.parts.size() == 1 ? "" : "s", r.pins.size(), r.pins.size() == 1 ? "" : "s",
      r.connector_count, r.connector_count == 1 ? "" : "s", r.connector_type.c_str(), t.grams,
      t.filament_m, r.material.c_str(), t.hours);
  if (!r.plates.empty())
    std::fprintf(stderr, "%zu build plate%s in plates/\n", r.plates.size(),
                 r.plates.size() == 1 ? "" : "s");
  std::fprintf(stderr,
               "written to %s/: assembly.html, parts/, parts.3mf, assembled/, report.json, "
               "preview.png, exploded.png%s%s\n",
               dir.c_str(), r.structure.ran ? ", stress.png" : "",
               r.plates.empty() ? "" : ", plates/");
}

int chop_main(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  chopper::install_stop_handlers();
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "batch") return run_guarded([&] { return batch_main(argc - 1, argv + 1); });
  if (command == "fit-test") return run_guarded([&] { return fit_test_main(argc - 1, argv + 1); });
  if (command == "info") {
    // `chopper-vdb info INPUT` is `chopper-vdb INPUT --info`.
    std::vector<char*> args{argv[0]};
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    static char info_flag[] = "--info";
    args.push_back(info_flag);
    return run_guarded([&] { return chop_main(int(args.size()), args.data()); });
  }
  return run_guarded([&] { return chop_main(argc, argv); });
}

namespace {

int chop_main(int argc, char** argv) {
  CliRequest request = parse_command_line(argc, argv);
  if (request.action == CliRequest::Action::print) {
    std::cout << request.text;
    return kExitOk;
  }
  const chopper::RunOptions& opt = request.options;
  if (request.action == CliRequest::Action::info) {
    std::cout << chopper::input_report_json(chopper::inspect_input(opt)) << '\n';
    return kExitOk;
  }
  std::unique_ptr<tbb::global_control> threads;
  if (opt.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    size_t(opt.threads));
  chopper::Progress progress(request.quiet);
  const chopper::RunReport report = chopper::run_pipeline(opt, progress);
  if (request.json) std::cout << chopper::report_json(report) << '\n';
  if (!request.quiet) print_summary(report, opt.output_dir);
  return kExitOk;
}

}  // namespace
