// libFuzzer target: a --config INI file's text through the real option parser and checks.
#include "fuzz_target.h"
#include "tools/chopper-vdb/cli_options.h"

static void parse(const std::string& bytes) {
  const char* argv[] = {"chopper-vdb", "model.stl"};
  parse_command_line(2, argv, &bytes);
}
CHOPPER_FUZZ_TARGET(parse)
