/// @file common_options.h
/// @brief The options every command takes under the same names — --help, --quiet, --threads,
/// --json, --config, and --force where the command writes a folder — and the parsing they share
/// (the command line first, then a --config INI file, so the command line wins).
#pragma once

#include <memory>
#include <string>

#include <tbb/global_control.h>
#include <boost/program_options.hpp>

struct CommonOptions {
  bool quiet = false;  ///< no progress bar, no summary
  bool json = false;   ///< the command's JSON result on stdout
  bool force = false;  ///< replace an existing output folder
  int threads = 0;     ///< 0 = all cores
};

/// The common options bound to @p c. @param json_help  what --json prints for this command
/// @param writes_folder  the command has an output folder: --force is offered
boost::program_options::options_description common_options(CommonOptions& c,
                                                           const std::string& json_help,
                                                           bool writes_folder);

/// Parses the command line into @p vm, then the file named by --config (if @p all has it and it
/// was given) and @p config_text, and notifies. Text holding one of the parser's own %name%
/// placeholders is refused first (see reject_placeholders).
void parse_with_config(int argc, const char* const* argv,
                       const boost::program_options::options_description& all,
                       const boost::program_options::positional_options_description& positional,
                       boost::program_options::variables_map& vm,
                       const std::string* config_text = nullptr);

/// Boost.ProgramOptions (1.74) loops forever formatting an error whose option name, value or line
/// holds one of its own placeholders ("%option%", "%invalid_line%"…): text with any %name% is
/// refused before it reaches the parser.
/// @throws chopper::InputError naming @p where
void reject_placeholders(const std::string& text, const std::string& where);

/// "8G", "512M", "2000000000" → bytes. @throws chopper::InputError naming @p option
double parse_bytes(const std::string& text, const std::string& option);

/// The thread limit of --threads for the life of the returned object (null: all cores).
/// @throws chopper::InputError for a negative count
std::unique_ptr<tbb::global_control> limit_threads(int threads);
