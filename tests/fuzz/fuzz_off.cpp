// libFuzzer target: the OFF reader on arbitrary bytes.
#include "fuzz_target.h"
#include "src/input/mesh_reader.h"

static void parse(const std::string& bytes) {
  chopper::parse_off(bytes, "fuzz.off");
}
CHOPPER_FUZZ_TARGET(parse)
