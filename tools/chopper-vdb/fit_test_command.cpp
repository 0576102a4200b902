#include <iostream>

#include "commands.h"
#include "common_options.h"
#include "exit_codes.h"
#include "src/errors.h"
#include "src/fit_test.h"
#include "src/progress.h"

namespace po = boost::program_options;

int fit_test_main(int argc, char** argv) {
  chopper::FitTestOptions opt;
  CommonOptions common;
  std::string connector, clearances;
  double depth = 0;
  po::options_description visible(
      "Usage: chopper-vdb fit-test -o OUTDIR [options]\n\n"
      "Writes a coupon to calibrate --clearance: a male (peg tab or dowel pin) and a bar of\n"
      "pockets, each labelled with its clearance in mm.\n\nOptions");
  // clang-format off
  visible.add_options()
    ("output,o", po::value(&opt.output_dir), "output folder (must not exist unless --force)")
    ("connector", po::value(&connector)->default_value("prism"), "prism or dowel")
    ("connector-size", po::value(&opt.spec.radius)->default_value(3.75), "mm, connector circumradius")
    ("connector-depth", po::value(&depth)->default_value(0.0), "mm into each part (0 = 2 x size)")
    ("clearances", po::value(&clearances)->default_value("0.1,0.15,0.2,0.25,0.3,0.35,0.4"),
       "mm, comma-separated, one pocket each")
    ("voxel-size", po::value(&opt.voxel_size)->default_value(0.0), "mm (0 = size / 25, at most 0.15)");
  // clang-format on
  visible.add(
      common_options(common, "print fit_test.json to stdout instead of the file list", true));
  po::variables_map vm;
  parse_with_config(argc, argv, visible, {}, vm);
  if (vm.count("help")) {
    std::cout << visible << '\n';
    return kExitOk;
  }
  if (opt.output_dir.empty()) throw chopper::InputError("fit-test: -o OUTDIR is required");
  opt.overwrite = common.force;
  opt.spec.type = chopper::parse_connector_type(connector);
  if (!(opt.spec.radius >= 1 && opt.spec.radius <= 50))
    throw chopper::InputError("--connector-size must be between 1 and 50 mm");
  if (!(depth >= 0 && depth <= 100))
    throw chopper::InputError("--connector-depth must be between 0 and 100 mm");
  if (depth > 0) opt.spec.depth_ratio = depth / opt.spec.radius;
  if (!(opt.voxel_size >= 0 && opt.voxel_size <= 1))
    throw chopper::InputError("--voxel-size must be 0..1 mm");
  opt.clearances = chopper::parse_clearances(clearances);
  const auto threads = limit_threads(common.threads);
  chopper::Progress progress(common.quiet);
  const chopper::FitTestResult r = chopper::write_fit_test(opt, progress);
  if (common.json)
    std::cout << r.json << '\n';
  else if (!common.quiet)
    for (const auto& f : r.files) std::cout << opt.output_dir << '/' << f << '\n';
  return kExitOk;
}
