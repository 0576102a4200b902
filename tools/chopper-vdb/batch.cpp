#include "batch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "cli_options.h"
#include "exit_codes.h"
#include "src/errors.h"
#include "src/input/mesh_reader.h"
#include "src/input/text_lines.h"
#include "src/kit/report.h"
#include "src/pipeline.h"

namespace fs = std::filesystem;

std::vector<std::string> batch_models(const std::string& list) {
  std::vector<std::string> models;
  std::error_code ec;
  if (fs::is_directory(list, ec)) {
    for (const auto& e : fs::directory_iterator(list, ec))
      if (e.is_regular_file() && chopper::has_mesh_extension(e.path().string()))
        models.push_back(e.path().string());
    std::sort(models.begin(), models.end());
  } else {
    const fs::path base = fs::path(list).parent_path();
    for (const chopper::TextLine& line :
         chopper::meaningful_lines(chopper::read_file_bytes(list, 16u << 20, "batch list"))) {
      const fs::path p(line.text);
      models.push_back(p.is_absolute() ? line.text : (base / p).lexically_normal().string());
    }
  }
  if (models.empty()) throw chopper::InputError(list + ": names no model (.stl, .obj, .ply, .off)");
  return models;
}

namespace {

struct Outcome {
  std::string model, folder;
  int code = kExitOk;
  std::string message;  ///< the error's one line, empty on success
  size_t parts = 0, plates = 0;
  double grams = 0, hours = 0, seconds = 0;
};

/// OUTROOT/<stem>, with _2, _3… for stems met before.
std::string folder_for(const std::string& root, const std::string& model,
                       std::set<std::string>& used) {
  const std::string stem = fs::path(model).stem().string();
  std::string name = stem;
  for (int k = 2; !used.insert(name).second; ++k) name = stem + "_" + std::to_string(k);
  return (fs::path(root) / name).string();
}

void write_summary(const std::string& root, const std::vector<Outcome>& rows) {
  std::string tsv = "model\tfolder\texit_code\tparts\tplates\tgrams\thours\tseconds\tmessage\n";
  char line[512];
  for (const Outcome& o : rows) {
    std::snprintf(line, sizeof line, "\t%d\t%zu\t%zu\t%.1f\t%.1f\t%.1f\t", o.code, o.parts,
                  o.plates, o.grams, o.hours, o.seconds);
    tsv += o.model + "\t" + o.folder + line + o.message + "\n";
  }
  // Written beside and renamed: a reader never sees half a table.
  const std::string path = (fs::path(root) / "batch_summary.tsv").string();
  {
    std::ofstream out(path + ".partial");
    out << tsv;
    if (!out) throw std::runtime_error(path + ": cannot write the batch summary");
  }
  fs::rename(path + ".partial", path);
}

/// The summary as a JSON array, one object per model (the columns of batch_summary.tsv).
std::string summary_json(const std::vector<Outcome>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const Outcome& o : rows)
    out.push_back({{"model", o.model},
                   {"folder", o.folder},
                   {"exit_code", o.code},
                   {"parts", o.parts},
                   {"plates", o.plates},
                   {"grams", o.grams},
                   {"hours", o.hours},
                   {"seconds", o.seconds},
                   {"message", o.message}});
  return out.dump(2);
}

}  // namespace

int batch_main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    const char* const help_args[] = {"chopper-vdb", "--help"};
    std::printf(
        "Usage: chopper-vdb batch LIST -o OUTROOT [options of a single run]\n\n"
        "Runs every model LIST names (a folder of .stl/.obj/.ply/.off, or a text file with one\n"
        "path per line) with the same options (--config FILE works too), writing\n"
        "OUTROOT/<file stem>/ for each and OUTROOT/batch_summary.tsv. A model that fails is\n"
        "reported and the batch goes on. Exit code: 0 when all succeeded, else the first\n"
        "failing model's. --json prints the summary as JSON instead of the table; --quiet\n"
        "drops the progress and the per-model lines; --force replaces each model's folder.\n\n"
        "The options of a single run, all of which apply:\n\n%s",
        parse_command_line(2, help_args).text.c_str());
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::vector<std::string> models = batch_models(argv[1]);
  // The options are parsed once, with the first model standing in for INPUT.
  std::vector<const char*> args{argv[0], models[0].c_str()};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  const CliRequest request = parse_command_line(int(args.size()), args.data());
  if (request.action != CliRequest::Action::run)
    throw chopper::InputError("batch: --info, --help and --print-config work on single runs");
  const std::string root = request.options.output_dir;
  fs::create_directories(root);
  const auto threads = limit_threads(request.options.threads);
  std::vector<Outcome> rows;
  std::set<std::string> used;
  for (size_t k = 0; k < models.size(); ++k) {
    Outcome o;
    o.model = models[k];
    o.folder = folder_for(root, models[k], used);
    if (!request.quiet)
      std::fprintf(stderr, "[%zu/%zu] %s -> %s\n", k + 1, models.size(), o.model.c_str(),
                   o.folder.c_str());
    chopper::RunOptions opt = request.options;
    opt.input = o.model;
    opt.output_dir = o.folder;
    std::vector<std::string> rerun{o.model};
    for (int i = 2; i < argc; ++i) rerun.push_back(argv[i]);
    opt.command_line = rerun_command(rerun);
    const auto t0 = std::chrono::steady_clock::now();
    o.code = run_guarded(
        [&] {
          chopper::Progress progress(request.quiet);
          const chopper::RunReport r = chopper::run_pipeline(opt, progress);
          const chopper::KitTotals t = chopper::kit_totals(r);
          o.parts = r.parts.size();
          o.plates = r.plates.size();
          o.grams = t.grams;
          o.hours = t.hours;
          return kExitOk;
        },
        &o.message);
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(o);
    // A stop request ends the batch: what ran so far is summarised.
    if (o.code >= 128) break;
  }
  write_summary(root, rows);
  int code = kExitOk;
  size_t failed = 0;
  for (const Outcome& o : rows) {
    if (o.code != kExitOk && code == kExitOk) code = o.code;
    failed += o.code != kExitOk;
  }
  if (request.json) {
    std::printf("%s\n", summary_json(rows).c_str());
    return code;
  }
  std::printf("%-40s %5s %6s %8s %7s %8s  %s\n", "model", "exit", "parts", "grams", "hours",
              "seconds", "folder or error");
  for (const Outcome& o : rows)
    std::printf("%-40s %5d %6zu %8.1f %7.1f %8.1f  %s\n", fs::path(o.model).filename().c_str(),
                o.code, o.parts, o.grams, o.hours, o.seconds,
                o.code == kExitOk ? o.folder.c_str() : o.message.c_str());
  std::printf("\n%zu of %zu models done, %zu failed; summary in %s/batch_summary.tsv\n",
              rows.size() - failed, models.size(), failed, root.c_str());
  return code;
}
