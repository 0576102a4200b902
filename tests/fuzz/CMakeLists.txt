# libFuzzer targets (configure with -DCHOPPER_FUZZ=ON and clang; tools/fuzz.sh does it). Only
# the readers and the option parser are compiled, with ASan and UBSan, so this build needs no
# OpenVDB. Each target gets a CTest test labelled "fuzz" running CHOPPER_FUZZ_SECONDS (60).
set(CHOPPER_FUZZ_SECONDS 60 CACHE STRING "seconds per target in the fuzz CTest suite")
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_library(chopper_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/src/input/read_mesh.cpp
  ${PROJECT_SOURCE_DIR}/src/input/read_stl.cpp
  ${PROJECT_SOURCE_DIR}/src/input/read_obj.cpp
  ${PROJECT_SOURCE_DIR}/src/input/read_ply.cpp
  ${PROJECT_SOURCE_DIR}/src/input/read_off.cpp
  ${PROJECT_SOURCE_DIR}/src/input/printer.cpp
  ${PROJECT_SOURCE_DIR}/src/input/material.cpp
  ${PROJECT_SOURCE_DIR}/src/input/guidance.cpp
  ${PROJECT_SOURCE_DIR}/src/connectors/connector.cpp
  ${PROJECT_SOURCE_DIR}/tools/chopper-vdb/common_options.cpp
  ${PROJECT_SOURCE_DIR}/tools/chopper-vdb/cli_options.cpp)
target_include_directories(chopper_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(chopper_fuzz_parsers PRIVATE CHOPPER_VERSION="${PROJECT_VERSION}")
target_compile_options(chopper_fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -g -O1)
target_link_libraries(chopper_fuzz_parsers PUBLIC Boost::program_options Eigen3::Eigen TBB::tbb)
foreach(target stl obj ply off options config)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE ${fuzz_flags})
  target_link_options(fuzz_${target} PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_${target} PRIVATE chopper_fuzz_parsers)
  add_test(NAME fuzz:${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:fuzz_${target}> -max_total_time=${CHOPPER_FUZZ_SECONDS}
                   -timeout=30 -rss_limit_mb=2048 -max_len=65536
                   -artifact_prefix=${CMAKE_BINARY_DIR}/crash-${target}-
                   ${CMAKE_BINARY_DIR}/corpus/${target})
  set_tests_properties(fuzz:${target} PROPERTIES LABELS fuzz)
endforeach()
