// One libFuzzer entry point per target: @p parse runs on the input; the errors a reader or parser
// is meant to raise for bad input are caught, anything else (another exception, a sanitizer
// report, a crash, a hang) is a finding.
#pragma once

#include <boost/program_options/errors.hpp>
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/errors.h"

#define CHOPPER_FUZZ_TARGET(parse)                                          \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    const std::string bytes(reinterpret_cast<const char*>(data), size);     \
    try {                                                                   \
      parse(bytes);                                                         \
    } catch (const chopper::InputError&) {                                  \
    } catch (const boost::program_options::error&) {                        \
    }                                                                       \
    return 0;                                                               \
  }
