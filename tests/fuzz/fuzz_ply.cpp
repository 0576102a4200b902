// libFuzzer target: the PLY reader on arbitrary bytes.
#include "fuzz_target.h"
#include "src/input/mesh_reader.h"

static void parse(const std::string& bytes) {
  chopper::parse_ply(bytes, "fuzz.ply");
}
CHOPPER_FUZZ_TARGET(parse)
