#include <iostream>

#include "commands.h"
#include "common_options.h"
#include "exit_codes.h"
#include "src/errors.h"
#include "src/kit/report.h"
#include "src/pipeline.h"

namespace po = boost::program_options;

int info_main(int argc, char** argv) {
  chopper::RunOptions opt;
  CommonOptions common;
  std::string max_file;
  po::options_description visible(
      "Usage: chopper-vdb info INPUT [options]\n\n"
      "Prints what was read from INPUT as JSON: format, counts, defects (open, non-manifold,\n"
      "flipped, degenerate faces, shells), bounding box and volume, in mm.\n\nOptions");
  // clang-format off
  visible.add_options()
    ("units", po::value(&opt.units)->default_value("mm"), "units of INPUT: mm, cm, m, in")
    ("scale", po::value(&opt.scale)->default_value(1.0), "extra scale factor applied to INPUT")
    ("max-file-size", po::value(&max_file), "refuse input files larger than this (default 4G)");
  // clang-format on
  visible.add(common_options(common, "print the JSON (the default: accepted for scripts)", false));
  po::options_description all;
  all.add(visible).add_options()("input", po::value(&opt.input));
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  parse_with_config(argc, argv, all, pos, vm);
  if (vm.count("help")) {
    std::cout << visible << '\n';
    return kExitOk;
  }
  if (opt.input.empty()) throw chopper::InputError("info: no INPUT mesh given (see --help)");
  if (!max_file.empty()) opt.max_file_bytes = parse_bytes(max_file, "--max-file-size");
  const auto threads = limit_threads(common.threads);
  std::cout << chopper::input_report_json(chopper::inspect_input(opt)) << '\n';
  return kExitOk;
}
