/// @file cli_options.h
/// @brief The main command's options: the command line (and a --config INI file) parsed and
/// checked into RunOptions. Apart from main so the fuzz target can drive the same parser.
#pragma once

#include <string>

#include <boost/program_options.hpp>

#include "common_options.h"
#include "src/pipeline.h"

struct CliRequest {
  enum class Action { run, info, print } action = Action::run;
  chopper::RunOptions options;
  bool quiet = false, json = false;
  std::string text;  ///< what to print for Action::print (help, version, --print-config)
};

/// The command line of @p args (not the program name) as a shell would take it, without the
/// options that name the output or do not change it (-o, --force, --json, --quiet, --threads):
/// what a rerun starts from.
std::string rerun_command(const std::vector<std::string>& args);

/// @p config_text, when given, is read like a --config file after the command line.
/// @throws chopper::InputError or boost::program_options::error for bad options.
CliRequest parse_command_line(int argc, const char* const* argv,
                              const std::string* config_text = nullptr);
