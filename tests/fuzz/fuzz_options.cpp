// libFuzzer target: the main command line. The input is split at newlines into arguments, so
// the fuzzer explores option names, values (printer sizes, directions, regions, cut planes,
// byte sizes) and their combinations through the real parser and checks.
#include <vector>

#include "fuzz_target.h"
#include "tools/chopper-vdb/cli_options.h"

static void parse(const std::string& bytes) {
  std::vector<std::string> args{"chopper-vdb"};
  size_t at = 0;
  while (at <= bytes.size() && args.size() < 64) {
    const size_t end = std::min(bytes.find('\n', at), bytes.size());
    args.push_back(bytes.substr(at, end - at));
    at = end + 1;
  }
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  parse_command_line(int(argv.size()), argv.data());
}
CHOPPER_FUZZ_TARGET(parse)
