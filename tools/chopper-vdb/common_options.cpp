#include "common_options.h"

#include <cctype>
#include <sstream>

#include "src/errors.h"
#include "src/input/mesh_reader.h"

namespace po = boost::program_options;

po::options_description common_options(CommonOptions& c, const std::string& json_help,
                                       bool writes_folder) {
  po::options_description d("Common options");
  // clang-format off
  d.add_options()
    ("help,h", "show this help")
    ("quiet,q", po::bool_switch(&c.quiet), "no progress output and no summary")
    ("threads,j", po::value(&c.threads)->default_value(0), "worker threads (0 = all cores)")
    ("json", po::bool_switch(&c.json), json_help.c_str())
    ("config", po::value<std::string>(),
       "INI file of this command's options (key = value, the long names); the command line "
       "wins");
  if (writes_folder)
    d.add_options()("force", po::bool_switch(&c.force), "replace OUTDIR if it exists");
  // clang-format on
  return d;
}

void reject_placeholders(const std::string& text, const std::string& where) {
  // Any %name% could be one of the parser's substitution keys (%option%, %invalid_line%, ...).
  for (size_t at = text.find('%'); at != std::string::npos; at = text.find('%', at + 1)) {
    size_t end = at + 1;
    while (end < text.size() &&
           (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_'))
      ++end;
    if (end > at + 1 && end < text.size() && text[end] == '%')
      throw chopper::InputError(where + " contains '" + text.substr(at, end - at + 1) +
                                "', which the option parser cannot report on");
  }
}

void parse_with_config(int argc, const char* const* argv, const po::options_description& all,
                       const po::positional_options_description& positional, po::variables_map& vm,
                       const std::string* config_text) {
  for (int i = 1; i < argc; ++i) reject_placeholders(argv[i], "argument " + std::to_string(i));
  po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
  // Config text is stored after the command line, so options given there keep their values.
  auto store_config = [&](const std::string& text, const std::string& file) {
    reject_placeholders(text, file);
    std::istringstream in(text);
    try {
      po::store(po::parse_config_file(in, all), vm);
    } catch (const po::error& e) {
      throw chopper::InputError(file + ": " + e.what());
    }
  };
  if (vm.count("config")) {
    const std::string file = vm["config"].as<std::string>();
    store_config(chopper::read_file_bytes(file, 1 << 20, "config file"), file);
  }
  if (config_text) store_config(*config_text, "config text");
  po::notify(vm);
}

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads < 0) throw chopper::InputError("--threads must be 0 or more");
  if (threads == 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               size_t(threads));
}

double parse_bytes(const std::string& text, const std::string& option) {
  double v = 0;
  size_t used = 0;
  const std::string problem = option + " '" + text + "': not a size (e.g. 8G, 512M)";
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw chopper::InputError(problem);
  }
  const std::string unit = text.substr(used);
  const double mul = unit.empty() || unit == "B"   ? 1
                     : unit == "K" || unit == "KB" ? 1e3
                     : unit == "M" || unit == "MB" ? 1e6
                     : unit == "G" || unit == "GB" ? 1e9
                                                   : -1;
  if (mul < 0 || !(v > 0)) throw chopper::InputError(problem);
  return v * mul;
}
