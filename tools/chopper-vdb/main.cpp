// chopper-vdb: cut a model that is too big for a 3D printer into printable parts.
// A thin main: parse the command line into RunOptions, run the pipeline (or the batch, info or
// fit-test subcommands), map errors to exit codes (exit_codes.h).
#include <cstdio>
#include <iostream>

#include "batch.h"
#include "cli_options.h"
#include "commands.h"
#include "exit_codes.h"
#include "src/errors.h"
#include "src/pipeline.h"
#include "src/stop_request.h"

namespace {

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
               "written to %s/: assembly.html%s, parts/, parts.3mf, assembled/, report.json, "
               "preview.png, exploded.png%s%s\n",
               dir.c_str(), r.viewer ? " (3D viewer in viewer/)" : "",
               r.structure.ran ? ", stress.png" : "", r.plates.empty() ? "" : ", plates/");
}

int chop_main(int argc, char** argv);

}  // namespace

int main(int argc, char** argv) {
  chopper::install_stop_handlers();
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "batch") return run_guarded([&] { return batch_main(argc - 1, argv + 1); });
  if (command == "fit-test") return run_guarded([&] { return fit_test_main(argc - 1, argv + 1); });
  if (command == "info") return run_guarded([&] { return info_main(argc - 1, argv + 1); });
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
  const auto threads = limit_threads(opt.threads);
  chopper::Progress progress(request.quiet);
  const chopper::RunReport report = chopper::run_pipeline(opt, progress);
  if (request.json) std::cout << chopper::report_json(report) << '\n';
  if (!request.quiet) print_summary(report, opt.output_dir);
  return kExitOk;
}

}  // namespace
