// libFuzzer target: the OBJ reader on arbitrary bytes.
#include "fuzz_target.h"
#include "src/input/mesh_reader.h"

static void parse(const std::string& bytes) {
  chopper::parse_obj(bytes, "fuzz.obj");
}
CHOPPER_FUZZ_TARGET(parse)
