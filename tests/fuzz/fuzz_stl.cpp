// libFuzzer target: the STL reader on arbitrary bytes.
#include "fuzz_target.h"
#include "src/input/mesh_reader.h"

static void parse(const std::string& bytes) {
  chopper::parse_stl(bytes, "fuzz.stl");
}
CHOPPER_FUZZ_TARGET(parse)
